// sempp-lammps against the native engine, on 1 and 2 MPI ranks (ctest: lammps_pair_forces_np1/2).
// The same configuration (two adhering cells with a nucleus; for the forces also elements
// polymerizing, depolymerizing and swollen) is written as a LAMMPS data file.
//  - pair_style sem: every element's force within 1e-12 of the sum of its pair-force magnitudes;
//  - fix sem/bd: 2000 thermal Brownian steps follow the native trajectory (same noise keys) to
//    round-off, which also makes the 1- and 2-rank trajectories equal;
//  - fix sem/ramp, sempp from-lammps, fix sem/cycle (a growing colony), fix sem/plate (the creep
//    test), fix sem/membrane, fix sem/juxtacrine, fix sem/walls, fix sem/migration, fix
//    sem/remodeling, fix sem/growth and fix sem/nucleus: see each test.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <vector>

#include "atom.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "fix.h"
#include "group.h"
#include "sempp/rheology/plates.hpp"
#include "../support/scenario_run.hpp"
#include "fix_sem_juxtacrine.h"
#include "register.h"
#include "sempp/core/error.hpp"
#include "sempp/potentials/pair_resolve.hpp"
#include "sempp/io/checkpoint.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/processes/anatomy.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/cell/anatomy.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

namespace {

const char* kScenario = R"([system]
dimension = 3
[cell_types.cell]
elements = 150
[[cells]]
center = ["-9 um", 0.0, 0.0]
[[cells]]
center = ["9 um", 0.0, 0.0]
[[stages]]
duration = 0.01
dt = 1e-3
)";
// The same with thermal noise, for the dynamics.
const std::string kThermal = "[system]\ntemperature = 298.0\n" + std::string(kScenario).substr(std::strlen("[system]\n"));

struct Fixture {
  std::string dir, scenario, data;
  std::unique_ptr<Simulation> sim;
};

// The native system: the scenario's two balls, then phi states set by hand and a nucleus.
Fixture build(const std::string& dir, const std::string& name, bool phi_states) {
  Fixture fx;
  fx.dir = dir;
  fx.scenario = dir + "/" + name;
  fx.sim = std::make_unique<Simulation>(io::load_scenario(fx.scenario).scenario);
  Engine& e = fx.sim->engine();
  ElementStore& s = e.elements;
  const double r_eq = fx.sim->scaled()[0].r_eq;
  for (Slot i = 0; phi_states && i < s.slots(); ++i) {
    if (i % 7 == 0) s.phi[i] = 0.4, s.phi_state[i] = PhiState::Polymerizing;
    if (i % 11 == 0) s.phi[i] = 0.7, s.phi_state[i] = PhiState::Depolymerizing;
    if (i % 13 == 0) s.phi[i] = 1.1;  // swollen
  }
  ElementInit nucleus;
  nucleus.position = {-9e-6, 0.0, 0.0};
  nucleus.cell = 0;
  nucleus.kind = ElementKind::Nucleus;
  nucleus.radius = 2.0 * r_eq;
  nucleus.drag = 50.0 * fx.sim->scaled()[0].eta;
  e.add_element(nucleus);
  return fx;
}

void write_data(const Fixture& fx) {
  io::write_file_atomic(fx.data, io::lammps_data(fx.sim->engine(), "sempp test configuration", 1e-5));
}

// A quiet LAMMPS instance with sempp's styles.
LAMMPS_NS::LAMMPS* open_lammps(MPI_Comm comm) {
  const char* args[] = {"sempp-lammps", "-log", "none", "-screen", "none"};
  auto* lmp = new LAMMPS_NS::LAMMPS(5, const_cast<char**>(args), comm);
  sempp::lammps::register_styles(lmp);
  return lmp;
}

// The commands that read `data` (a sempp lammps-data file) with its property columns and set
// pair_style sem for `scenario`.
std::vector<std::string> read_commands(const std::string& data, const std::string& scenario, int dim = 3,
                                       const std::string& boundary = "f f f") {
  return {"units si", "dimension " + std::to_string(dim), "atom_style molecular", "boundary " + boundary,
          "fix props all property/atom d_phi i_phistate d_radius d_ramp_from d_ramp_to d_ramp_start d_ramp_duration "
          "ghost yes",
          "read_data " + data + " fix props NULL Properties", "pair_style sem " + scenario, "pair_coeff * *",
          "mass * 1.0"};
}

// `columns` per-atom values v[i][0 .. columns) by atom id on rank 0, summed over ranks (each atom is
// local on exactly one); ids up to the largest left (removed atoms leave gaps).
std::vector<double> by_atom_id(LAMMPS_NS::LAMMPS* lmp, double** v, int columns) {
  int largest = 0, n = 0;
  for (int i = 0; i < lmp->atom->nlocal; ++i) largest = std::max(largest, static_cast<int>(lmp->atom->tag[i]));
  MPI_Allreduce(&largest, &n, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  std::vector<double> mine(static_cast<std::size_t>(columns) * n, 0.0), all(mine.size());
  for (int i = 0; i < lmp->atom->nlocal; ++i)
    for (int a = 0; a < columns; ++a) mine[static_cast<std::size_t>(columns) * (lmp->atom->tag[i] - 1) + a] = v[i][a];
  MPI_Reduce(mine.data(), all.data(), columns * n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  return all;
}

// Runs the data file through sempp-lammps: `steps` steps of fix sem/bd (0: forces only), with
// `extra` commands before the run. Returns the per-atom forces or positions by atom id on rank 0.
std::vector<double> run_lammps(const Fixture& fx, int steps, bool positions, const std::vector<std::string>& extra = {}) {
  auto* lmp = open_lammps(MPI_COMM_WORLD);
  std::vector<std::string> script = read_commands(fx.data, fx.scenario);  // boundary f: the data file pads the box
  script.insert(script.end(), {"neighbor 5e-7 bin", "neigh_modify every 1 delay 0 check yes"});
  if (steps > 0) script.insert(script.end(), {"fix bd all sem/bd " + fx.scenario, "timestep 1e-3"});
  script.insert(script.end(), extra.begin(), extra.end());
  script.push_back("run " + std::to_string(steps));
  for (const std::string& line : script) lmp->input->one(line);
  std::vector<double> all = by_atom_id(lmp, positions ? lmp->atom->x : lmp->atom->f, 3);
  delete lmp;
  return all;
}

Fixture prepare(const std::string& name, const std::string& text, bool phi_states) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string dir = "lammps_test";
  if (rank == 0) {
    std::filesystem::create_directories(dir);
    io::write_file_atomic(dir + "/" + name, text);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  Fixture fx = build(dir, name, phi_states);
  fx.data = dir + "/" + name + ".data";
  if (rank == 0) write_data(fx);
  MPI_Barrier(MPI_COMM_WORLD);
  return fx;
}

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

}  // namespace

TEST(PairSem, ForcesEqualTheNativeEngine) {
  Fixture fx = prepare("forces.toml", kScenario, true);
  const std::vector<double> f = run_lammps(fx, 0, false);
  const int n = static_cast<int>(f.size() / 3);
  if (rank() != 0) return;

  Engine& e = fx.sim->engine();
  e.compute_forces();
  const ElementStore& s = e.elements;
  ASSERT_EQ(static_cast<std::size_t>(n), s.live());
  std::size_t checked = 0;
  for (Slot i = 0; i < s.slots(); ++i) {
    double magnitude = 0.0;  // sum over pairs of |F_ij|, by the oracle
    for (Slot j = 0; j < s.slots(); ++j) {
      if (j == i) continue;
      const Vec3 d = s.position[i] - s.position[j];
      const ResolvedPair p = resolve_pair(s, e.config().pairs, i, j);
      if (norm2(d) < std::pow(pair_cutoff(p), 2)) magnitude += std::abs(pair_force_over_r(p, norm2(d))) * norm(d);
    }
    const std::size_t a = 3 * static_cast<std::size_t>(s.id[i]);
    const Vec3 fl{f[a], f[a + 1], f[a + 2]};
    ASSERT_GT(magnitude, 0.0);
    EXPECT_LE(norm(fl - e.forces()[i]), 1e-12 * magnitude) << "element " << s.id[i];
    ++checked;
  }
  EXPECT_EQ(checked, 301u);
}

TEST(FixSemBd, ThermalTrajectoryFollowsTheNativeEngine) {
  Fixture fx = prepare("thermal.toml", kThermal, false);
  const int steps = 2000;
  const std::vector<double> x = run_lammps(fx, steps, true);
  if (rank() != 0) return;
  Engine& e = fx.sim->engine();
  const ElementStore& s = e.elements;
  std::vector<Vec3> start(s.slots());
  for (Slot i = 0; i < s.slots(); ++i) start[s.id[i]] = s.position[i];
  e.run(steps);
  const double r_eq = fx.sim->scaled()[0].r_eq;
  double worst = 0.0, moved = 0.0;
  for (Slot i = 0; i < s.slots(); ++i) {
    const std::size_t a = 3 * static_cast<std::size_t>(s.id[i]);
    worst = std::max(worst, norm(Vec3{x[a], x[a + 1], x[a + 2]} - s.position[i]));
    moved = std::max(moved, norm(s.position[i] - start[s.id[i]]));
  }
  EXPECT_GT(moved, 0.05 * r_eq);       // the elements did move (thermal noise, relaxation)
  EXPECT_LT(worst, 1e-9 * r_eq) << "largest deviation from the native trajectory: " << worst / r_eq << " r_eq";
  std::printf("fix sem/bd, %d steps: largest deviation from the native engine %.3g r_eq (largest move %.3g r_eq)\n",
              steps, worst / r_eq, moved / r_eq);
}

// fix sem/ramp: phi ramps (insertion from 0, swelling above 1, a ramp begun before the export,
// removals that end mid-run) advance as the native engine's, removed atoms disappear at the same
// step, and the thermal trajectory of the rest follows the native one to round-off.
TEST(FixSemRamp, RampsAndRemovalsFollowTheNativeEngine) {
  Fixture fx = prepare("ramps.toml", kThermal, false);
  Engine& e = fx.sim->engine();
  ElementStore& s = e.elements;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (s.kind[i] == ElementKind::Nucleus) continue;
    if (i % 7 == 0) s.phi[i] = 0.0, s.start_ramp(i, PhiState::Polymerizing, 1.0, e.time(), 0.05);
    else if (i % 11 == 0) s.start_ramp(i, PhiState::Depolymerizing, 0.0, e.time() - 0.01, 0.04);  // removed at step 30
    else if (i % 13 == 0) s.start_ramp(i, PhiState::Polymerizing, 1.1, e.time(), 0.15);             // swelling
  }
  if (rank() == 0) write_data(fx);
  MPI_Barrier(MPI_COMM_WORLD);
  const int steps = 100;
  const std::string dump = fx.dir + "/ramps.dump";
  run_lammps(fx, steps, true, {"fix ramp all sem/ramp", "dump d all custom " + std::to_string(steps) + " " + dump +
                               " id mol type x y z d_phi i_phistate d_radius", "dump_modify d format float %.17g"});
  if (rank() != 0) return;
  const std::size_t before = s.live();
  e.run(steps);
  const io::LammpsSnapshot last = io::read_lammps_dump(io::read_file(dump), dump, steps);
  ASSERT_LT(s.live(), before);  // the removals happened
  ASSERT_EQ(last.atoms.size(), s.live());
  std::map<ElementId, Slot> native;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i)) native[s.id[i]] = i;
  const double r_eq = fx.sim->scaled()[0].r_eq;
  double worst = 0.0;
  std::size_t ramping = 0;
  for (const io::LammpsAtom& a : last.atoms) {
    const auto it = native.find(a.id - 1);
    ASSERT_NE(it, native.end()) << "atom " << a.id << " survives in LAMMPS only";
    const Slot i = it->second;
    worst = std::max(worst, norm(a.x - s.position[i]));
    EXPECT_EQ(a.phi, s.phi[i]) << "element " << s.id[i];
    EXPECT_EQ(a.phi_state, static_cast<int>(s.phi_state[i])) << "element " << s.id[i];
    ramping += s.phi_state[i] != PhiState::Steady;
  }
  EXPECT_GT(ramping, 10u);  // the swelling ramps are still running at step 100
  EXPECT_LT(worst, 1e-9 * r_eq);
  std::printf("fix sem/ramp, %d steps: %zu of %zu elements left, largest deviation %.3g r_eq\n", steps, s.live(), before,
              worst / r_eq);
}

// sempp from-lammps: a dump of sempp-lammps (full precision) becomes the same native elements.
std::vector<std::string> dump_commands(const std::string& file, int every) {
  return {"dump d all custom " + std::to_string(every) + " " + file + " id mol type x y z d_phi i_phistate d_radius",
          "dump_modify d format float %.17g"};
}

std::unique_ptr<Simulation> from_dump(const Fixture& fx, const std::string& file, std::optional<std::uint64_t> timestep) {
  return io::simulation_from_lammps(io::load_scenario(fx.scenario).scenario,
                                    io::read_lammps_dump(io::read_file(file), file, timestep), file);
}

TEST(FromLammps, DumpAtTheStartGivesTheSameElements) {
  Fixture fx = prepare("roundtrip.toml", kScenario, true);
  const std::string dump = fx.dir + "/roundtrip.dump";
  run_lammps(fx, 0, false, dump_commands(dump, 1));
  if (rank() != 0) return;
  const auto back = from_dump(fx, dump, 0);
  const ElementStore &a = fx.sim->engine().elements, &b = back->engine().elements;
  ASSERT_EQ(a.slots(), b.slots());
  ASSERT_EQ(back->engine().cells.size(), fx.sim->engine().cells.size());
  std::size_t ramping = 0;
  for (Slot i = 0; i < a.slots(); ++i) {  // both in id order
    ASSERT_EQ(a.id[i], b.id[i]);
    EXPECT_EQ(a.position[i], b.position[i]) << "element " << a.id[i];  // %.17g round-trips doubles
    EXPECT_EQ(a.cell[i], b.cell[i]);
    EXPECT_EQ(a.type[i], b.type[i]);
    EXPECT_EQ(a.kind[i], b.kind[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
    EXPECT_DOUBLE_EQ(a.drag[i], b.drag[i]);
    EXPECT_EQ(a.phi[i], b.phi[i]);
    EXPECT_EQ(a.phi_state[i], b.phi_state[i]);
    ramping += b.phi_state[i] != PhiState::Steady;
    if (b.phi_state[i] == PhiState::Polymerizing) {
      EXPECT_EQ(b.ramp_to[i], std::max(1.0, b.phi[i]));
    }
    if (b.phi_state[i] == PhiState::Depolymerizing) {
      EXPECT_EQ(b.ramp_to[i], b.phi[i] > 1.0 ? 1.0 : 0.0);
    }
  }
  EXPECT_GT(ramping, 40u);
  EXPECT_EQ(b.next_id(), a.next_id());
  for (CellId c = 0; c < fx.sim->engine().cells.size(); ++c)
    EXPECT_EQ(back->engine().cells[c].elements, fx.sim->engine().cells[c].elements);
}

TEST(FromLammps, ThermalRunContinuesNatively) {
  Fixture fx = prepare("continue.toml", kThermal, false);
  const std::string dump = fx.dir + "/continue.dump";
  const int steps = 200;
  run_lammps(fx, steps, true, dump_commands(dump, 100));
  if (rank() != 0) return;
  const auto back = from_dump(fx, dump, {});  // the last snapshot: step 200
  Engine& e = fx.sim->engine();
  e.run(steps);
  const double r_eq = fx.sim->scaled()[0].r_eq;
  const ElementStore &a = e.elements, &b = back->engine().elements;
  ASSERT_EQ(a.slots(), b.slots());
  std::vector<Vec3> native(a.slots());  // by id: the engine reorders its slots as it runs
  for (Slot i = 0; i < a.slots(); ++i) native.at(a.id[i]) = a.position[i];
  double worst = 0.0;
  for (Slot i = 0; i < b.slots(); ++i) worst = std::max(worst, norm(native.at(b.id[i]) - b.position[i]));
  EXPECT_LT(worst, 1e-9 * r_eq);
  // The converted state starts a scenario as its [initial] checkpoint, and the run goes on.
  io::Checkpoint c;
  c.state = back->save_state();
  const std::string ckpt = fx.dir + "/continue.ckpt";
  io::write_file_atomic(ckpt, io::encode_checkpoint(c));
  Scenario next = io::load_scenario(fx.scenario).scenario;
  next.cells.clear();
  next.initial_checkpoint = "continue.ckpt";
  Simulation cont(next, io::decode_checkpoint(io::read_file(ckpt), ckpt).state);
  EXPECT_EQ(cont.engine().elements.live(), a.live());
  EXPECT_EQ(cont.engine().cells.alive_count(), 2u);
  cont.engine().run(10);
  EXPECT_EQ(cont.engine().elements.live(), a.live());
}

TEST(FromLammps, BadDumpsNameTheFileLineAndWhatWasExpected) {
  if (rank() != 0) return;
  const std::string head = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n";
  const std::string atoms = "ITEM: ATOMS type mol id x y z extra\n1 1 2 0.5 0.5 0.5 9\n1 2 1 0.1 0.2 0.3 9\n";
  // Columns in any order, others ignored, no properties: steady SCEs; atoms sorted by id.
  const io::LammpsSnapshot ok = io::read_lammps_dump(head + atoms, "ok.dump");
  ASSERT_EQ(ok.atoms.size(), 2u);
  EXPECT_EQ(ok.timestep, 7u);
  EXPECT_EQ(ok.atoms[0].id, 1u);
  EXPECT_EQ(ok.atoms[0].mol, 2u);
  EXPECT_EQ(ok.atoms[0].x, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(ok.atoms[1].phi, 1.0);
  auto message = [](const std::string& text, std::optional<std::uint64_t> ts = {}) {
    try {
      io::read_lammps_dump(text, "bad.dump", ts);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("hello\n"), "bad.dump:1: expected \"ITEM: TIMESTEP\" (a LAMMPS text dump)");
  EXPECT_EQ(message(head + "ITEM: ATOMS id type x y z\n"),
            "bad.dump:9: the dump has no column \"mol\" (dump custom ... id mol type x y z d_phi i_phistate d_radius)");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z\n1 1 1 0 0 zero\n"), "bad.dump:10: z: expected a number, got \"zero\"");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z\n1 1 1 0 0 0\n"), "bad.dump:10: the file ends where an atom was expected");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z\n1 1 1 0 0 0\n1 1 1 1 1 1\n"), "bad.dump: atom id 1 appears twice at timestep 7");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z d_phi i_phistate d_radius\n1 1 1 0 0 0 1 3 0\n2 1 1 1 1 1 1 0 0\n"),
            "bad.dump:10: expected finite d_phi >= 0, i_phistate 0, 1 or 2 and finite d_radius >= 0");
  EXPECT_EQ(message(head + atoms, 8), "bad.dump: no snapshot at timestep 8");
  EXPECT_EQ(message(""), "bad.dump: no snapshot (ITEM: TIMESTEP ...)");
}

// fix sem/cycle: a colony grows and divides under LAMMPS. Checked: atoms are conserved (every atom
// is an initial one or one the fix inserted, ids unique), every cell has one or two nuclei, 1 and N
// ranks give the same atoms (ids, cells, phi states; positions to round-off amplified by the
// dynamics: measured 1e-14 r_eq after 250 steps, 8e-12 at 1000, 5e-9 at 2000, 1e-6 at 3000), and
// the cycle itself (phase durations keyed by cell id, daughters' ids) is the native process's: the
// same divisions and the same cells in each phase at the end.
const char* kColony = R"([system]
dimension = 3
temperature = 298.0
seed = 11
[cell_types.cell]
elements = 60
[[cells]]
center = ["-5 um", 0.0, 0.0]
[[cells]]
center = ["5 um", 0.0, 0.0]
[[stages]]
duration = 3.0
dt = 1e-3
processes = ["cell_cycle"]
[processes.cell_cycle]
mean = [0.3, 0.6, 0.3, 0.2]
sd = [0.05, 0.05, 0.02, 0.02]
)";

// A run of the data file under fix sem/bd and fix sem/ramp plus `fixes` (in that order), `dim`-D
// with `boundary`, neighbour skin `skin` (m), dumping every `dump_every` steps at full precision
// (`columns` beyond the properties); returns the dump's text and fix `id`'s global vector.
struct FixRun {
  std::string dump;
  std::vector<double> vector;
};
FixRun run_fixes(MPI_Comm comm, const Fixture& fx, int dim, const std::string& boundary, double skin,
                 const std::vector<std::string>& fixes, const std::string& id, int steps, int dump_every,
                 const std::string& dump, const std::string& columns = "") {
  auto* lmp = open_lammps(comm);
  std::vector<std::string> script = read_commands(fx.data, fx.scenario, dim, boundary);
  char neighbor[64];
  std::snprintf(neighbor, sizeof neighbor, "neighbor %g bin", skin);
  script.insert(script.end(), {neighbor, "neigh_modify every 1 delay 0 check yes", "timestep 1e-3",
                               "fix bd all sem/bd " + fx.scenario, "fix ramp all sem/ramp"});
  script.insert(script.end(), fixes.begin(), fixes.end());
  script.insert(script.end(), {"dump d all custom " + std::to_string(dump_every) + " " + dump +
                                   " id mol type x y z d_phi i_phistate d_radius" + columns,
                               "dump_modify d format float %.17g", "run " + std::to_string(steps)});
  for (const std::string& line : script) lmp->input->one(line);
  FixRun out;
  if (const int k = lmp->modify->find_fix(id.c_str()); k >= 0) {
    LAMMPS_NS::Fix* fix = lmp->modify->fix[k];
    for (int v = 0; fix->vector_flag && v < fix->size_vector; ++v) out.vector.push_back(fix->compute_vector(v));
    if (fix->scalar_flag) out.vector.push_back(fix->compute_scalar());
  }
  delete lmp;
  out.dump = io::read_file(dump);
  return out;
}

struct ColonyRun {
  std::vector<io::LammpsAtom> atoms;  // at the end, by id
  std::vector<double> vector;         // fix sem/cycle's: divisions, inserted, cells, cells per phase
};

ColonyRun run_colony(MPI_Comm comm, const Fixture& fx, int steps, const std::string& dump) {
  const FixRun r = run_fixes(comm, fx, 3, "f f f", 3e-7, {"fix cycle all sem/cycle " + fx.scenario}, "cycle", steps,
                             steps, dump);
  return {io::read_lammps_dump(r.dump, dump, static_cast<std::uint64_t>(steps)).atoms, r.vector};
}

TEST(FixSemCycle, ColonyConservesAtomsOnAnyRankCountAndRunsTheNativeCycle) {
  Fixture fx;
  fx.dir = "lammps_test";
  fx.scenario = fx.dir + "/colony.toml";
  fx.data = fx.scenario + ".data";
  if (rank() == 0) {
    std::filesystem::create_directories(fx.dir);
    io::write_file_atomic(fx.scenario, kColony);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  fx.sim = std::make_unique<Simulation>(io::load_scenario(fx.scenario).scenario);
  Engine& e = fx.sim->engine();
  const double r_eq = fx.sim->scaled()[0].r_eq;
  for (CellId c = 0; c < 2; ++c) {  // a nucleus at each cell's centre
    ElementInit nucleus;
    nucleus.position = {c == 0 ? -5e-6 : 5e-6, 0.0, 0.0};
    nucleus.cell = c;
    nucleus.kind = ElementKind::Nucleus;
    nucleus.radius = 1.5 * r_eq;
    nucleus.drag = fx.sim->scenario().types[0].nucleus_drag * fx.sim->scaled()[0].eta;
    e.add_element(nucleus);
  }
  const std::size_t initial = e.elements.live();
  if (rank() == 0) io::write_file_atomic(fx.data, io::lammps_data(e, "colony", 3e-5));
  MPI_Barrier(MPI_COMM_WORLD);
  const int steps = 3000;
  const ColonyRun many = run_colony(MPI_COMM_WORLD, fx, steps, fx.dir + "/colony_np.dump");
  MPI_Comm alone;  // rank 0 by itself
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const ColonyRun one = run_colony(alone, fx, steps, fx.dir + "/colony_1.dump");
  MPI_Comm_free(&alone);

  // Conservation: the initial atoms plus the inserted ones, ids unique; one cell per division.
  const auto divisions = static_cast<std::size_t>(many.vector.at(0)), inserted = static_cast<std::size_t>(many.vector.at(1));
  EXPECT_GE(divisions, 2u);
  EXPECT_EQ(many.atoms.size(), initial + inserted);
  std::map<std::uint64_t, std::vector<const io::LammpsAtom*>> cells;
  for (std::size_t k = 0; k < many.atoms.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(many.atoms[k - 1].id, many.atoms[k].id);
    }
    cells[many.atoms[k].mol].push_back(&many.atoms[k]);
  }
  EXPECT_EQ(cells.size(), 2 + divisions);
  std::size_t smallest = SIZE_MAX, largest = 0;
  for (const auto& [mol, members] : cells) {
    const auto nuclei = std::count_if(members.begin(), members.end(), [](const io::LammpsAtom* a) { return a->radius > 0.0; });
    EXPECT_GE(nuclei, 1) << "cell " << mol - 1;
    EXPECT_LE(nuclei, 2) << "cell " << mol - 1;
    smallest = std::min(smallest, members.size() - nuclei), largest = std::max(largest, members.size() - nuclei);
  }
  EXPECT_GE(smallest, 15u);   // no daughter is a sliver of its mother (60-120 SCEs before division)
  EXPECT_LE(largest, 125u);

  // The same atoms on 1 and on N ranks.
  ASSERT_EQ(one.atoms.size(), many.atoms.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < one.atoms.size(); ++k) {
    ASSERT_EQ(one.atoms[k].id, many.atoms[k].id);
    EXPECT_EQ(one.atoms[k].mol, many.atoms[k].mol) << "atom " << one.atoms[k].id;
    EXPECT_EQ(one.atoms[k].phi_state, many.atoms[k].phi_state) << "atom " << one.atoms[k].id;
    worst = std::max(worst, norm(one.atoms[k].x - many.atoms[k].x));
  }
  EXPECT_LT(worst, 1e-4 * r_eq);  // a missing or misplaced force would be of order r_eq
  EXPECT_EQ(one.vector, many.vector);

  // The native process from the same state: the same cycle.
  struct Quiet : RunObserver {} quiet;
  fx.sim->run(quiet);
  const Observation o = fx.sim->observe();
  auto value = [&](const std::string& name) { return test_support::value_of(o, name); };
  EXPECT_EQ(value("divisions"), many.vector.at(0));
  const auto& phases = std::get<std::vector<std::string>>(fx.sim->scenario().processes.at("cell_cycle").at("phases"));
  for (std::size_t k = 0; k < phases.size(); ++k)
    EXPECT_EQ(value("phase_" + phases[k]), many.vector.at(3 + k)) << "phase " << phases[k];
  std::printf("fix sem/cycle, %d steps: %zu divisions, %zu atoms inserted, %zu cells of %zu-%zu SCEs; 1 vs N ranks "
              "%.3g r_eq; native: %.0f divisions, %zu elements\n",
              steps, divisions, inserted, cells.size(), smallest, largest, worst / r_eq, value("divisions"),
              fx.sim->engine().elements.live());
}

// fix sem/plate: the creep protocol (scenarios/creep.toml, shortened as in tests/cli/test_creep.py)
// prepared natively (growth between the plates, relaxation), then tagged, loaded and unloaded under
// LAMMPS (layers as LAMMPS regions, bottom held, top a rigid plate with the plate rule's load),
// continuing the native step count so the noise keys are the native run's: the layers, the load
// and the heights at the end of loading and of recovery equal the native run's to round-off.
TEST(FixSemPlate, CreepUnderLammpsFollowsTheNativeCreepRun) {
  const std::vector<std::string> shorter = {
      "cell_types.cell.elements=300", "processes.creep.layer=2e-6", "processes.creep.stress=15",
      "stages.grow.duration=20",      "stages.relax.duration=10",   "stages.tag.duration=1",
      "stages.load.duration=3",       "stages.recover.duration=2",  "stages.tag.dt=1e-3",
      "stages.load.dt=1e-3",          "stages.recover.dt=1e-3",     "output.frames=false"};
  const std::string dir = "lammps_test", scenario = dir + "/creep.toml", data = dir + "/creep.data";
  // The native run; at the end of the preparation, its state as a LAMMPS data file and its layers.
  std::uint64_t prep_steps = 0;
  std::size_t top = 0, bottom = 0;
  double native_load = 0.0, load_end = 0.0, recover_end = 0.0, h0 = 0.0;
  if (rank() == 0) {
    std::filesystem::create_directories(dir);
    // The shortened scenario as a file: LAMMPS's styles read the same laws (r_eq follows N, Eq. 6).
    io::write_file_atomic(scenario, io::to_toml_text(
                                        io::load_scenario(std::string(SEMPP_SOURCE_DIR) + "/scenarios/creep.toml", shorter).resolved));
    Simulation native(io::load_scenario(scenario).scenario);
    using test_support::value_of;
    test_support::run_each_step(native, [&](const Simulation& s) {
      if (s.stage_step() != s.stage_steps(s.stage())) return;
      if (s.stage() == 1) {  // the end of "relax"
        io::write_file_atomic(data, io::lammps_data(s.engine(), "creep", 1e-5));
        prep_steps = s.engine().step_index();
        const rheology::Layers layers = rheology::select_layers(s.engine().elements, 2, 2e-6);
        top = layers.top.size(), bottom = layers.bottom.size();
      }
      if (s.stage() == 3) {
        const Observation o = s.observe();
        native_load = value_of(o, "load"), load_end = value_of(o, "height"), h0 = load_end / (1.0 + value_of(o, "strain"));
      }
      if (s.stage() == 4) recover_end = value_of(s.observe(), "height");
    });
  }
  MPI_Bcast(&prep_steps, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);

  auto* lmp = open_lammps(MPI_COMM_WORLD);
  auto height = [&] {  // mean z of the top minus the bottom group
    double local[4] = {0.0, 0.0, 0.0, 0.0}, all[4];
    const int t = lmp->group->find("top"), b = lmp->group->find("bottom");
    for (int i = 0; i < lmp->atom->nlocal; ++i) {
      if (lmp->atom->mask[i] & lmp->group->bitmask[t]) local[0] += lmp->atom->x[i][2], local[1] += 1.0;
      if (lmp->atom->mask[i] & lmp->group->bitmask[b]) local[2] += lmp->atom->x[i][2], local[3] += 1.0;
    }
    MPI_Allreduce(local, all, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return all[0] / all[1] - all[2] / all[3];
  };
  std::vector<std::string> script = read_commands(data, scenario);
  script.insert(script.end(), {
           "neighbor 5.4e-7 bin", "neigh_modify every 1 delay 0 check yes", "reset_timestep " + std::to_string(prep_steps),
           "variable layer equal 2e-6",
           "region bottom block INF INF INF INF INF $(bound(all,zmin)+v_layer)",
           "region top block INF INF INF INF $(bound(all,zmax)-v_layer) INF", "group bottom region bottom",
           "group top region top", "group free subtract all bottom top", "timestep 1e-3",
           "fix bd free sem/bd " + scenario, "fix plate top sem/plate " + scenario, "run 1000", "unfix plate",
           "fix plate top sem/plate " + scenario + " stress 15"});
  for (const std::string& line : script) lmp->input->one(line);
  const double lammps_h0 = height();
  lmp->input->one("run 3000");
  auto* plate = lmp->modify->fix[lmp->modify->find_fix("plate")];
  const double lammps_load = plate->compute_vector(0), lammps_top = plate->compute_vector(2);
  const double lammps_bottom = static_cast<double>(lmp->group->count(lmp->group->find("bottom")));
  const double lammps_load_end = height();
  lmp->input->one("unfix plate");
  lmp->input->one("fix plate top sem/plate " + scenario);
  lmp->input->one("run 2000");
  const double lammps_recover_end = height();
  delete lmp;
  if (rank() != 0) return;
  EXPECT_EQ(lammps_top, static_cast<double>(top));
  EXPECT_EQ(lammps_bottom, static_cast<double>(bottom));
  EXPECT_NEAR(lammps_load, native_load, 1e-12 * native_load);
  const double strain = (load_end - h0) / h0, lammps_strain = (lammps_load_end - lammps_h0) / lammps_h0;
  EXPECT_GT(strain, 0.005);  // it crept
  EXPECT_NEAR(lammps_h0, h0, 1e-9 * h0);
  EXPECT_NEAR(lammps_load_end, load_end, 1e-9 * h0);
  EXPECT_NEAR(lammps_recover_end, recover_end, 1e-9 * h0);
  std::printf("fix sem/plate: %zu top, %zu bottom atoms, load %.4g N each; strain at the end of loading %.5f (native "
              "%.5f), after recovery %.5f (native %.5f); heights within %.2g m\n",
              top, bottom, lammps_load, lammps_strain, strain, (lammps_recover_end - lammps_h0) / lammps_h0,
              (recover_end - h0) / h0, std::max(std::abs(lammps_load_end - load_end), std::abs(lammps_recover_end - recover_end)));
}

// fix sem/membrane: the flags and normals of the native detection (Sec. 2.2.4) in 3D (with a
// nucleus) and in 2D, at the run's start and, after thermal steps, at the last step divisible by
// the interval; on 1 and 2 ranks (ghost atoms across the subdomains).
const char* kMembrane2d = R"([system]
dimension = 2
temperature = 298.0
[cell_types.cell]
elements = 60
[[cells]]
center = ["-9 um", 0.0]
[[cells]]
center = ["9 um", 0.0]
[[stages]]
duration = 0.01
dt = 1e-3
[processes.membrane]
interval = 0.005
)";

// The fix's per-atom array (membrane, nx, ny, nz) by atom id on rank 0 after `steps` thermal steps.
std::vector<double> membrane_by_lammps(const Fixture& fx, int dim, int steps, double ghost_cutoff) {
  auto* lmp = open_lammps(MPI_COMM_WORLD);
  std::vector<std::string> script = read_commands(fx.data, fx.scenario, dim, dim == 2 ? "f f p" : "f f f");
  script.insert(script.end(), {"neighbor 5e-7 bin", "neigh_modify every 1 delay 0 check yes",
                               "comm_modify cutoff " + std::to_string(ghost_cutoff), "fix bd all sem/bd " + fx.scenario,
                               "timestep 1e-3", "fix membrane all sem/membrane " + fx.scenario,
                               "run " + std::to_string(steps)});
  for (const std::string& line : script) lmp->input->one(line);
  std::vector<double> all = by_atom_id(lmp, lmp->modify->fix[lmp->modify->find_fix("membrane")]->array_atom, 4);
  delete lmp;
  return all;
}

void expect_native_membrane(const std::string& name, const std::string& text, int dim) {
  for (const int steps : {0, 12}) {
    Fixture fx = prepare(name, text, false);
    const double r_eq = fx.sim->scaled()[0].r_eq;
    const std::vector<double> m = membrane_by_lammps(fx, dim, steps, 6.0 * r_eq);
    if (rank() != 0) continue;
    Engine& e = fx.sim->engine();
    e.run(steps == 0 ? 0 : 10);  // interval 0.005 s = 5 steps: the last detection at step 10
    const Scenario& sc = fx.sim->scenario();
    cell::detect_membrane(e.elements, e.current_neighbor_list(), e.config().box,
                          membrane_params(sc.processes.at("membrane"), sc, fx.sim->scaled()));
    const ElementStore& s = e.elements;
    std::size_t membrane = 0, sces = 0;
    double worst = 0.0;
    for (Slot i = 0; i < s.slots(); ++i) {
      const std::size_t a = 4 * static_cast<std::size_t>(s.id[i]);
      const bool native = (s.flags[i] & flag::kMembrane) != 0;
      const bool is_sce = s.kind[i] == ElementKind::Sce;
      EXPECT_EQ(m[a] == 1.0, native && is_sce) << name << " step " << steps << " element " << s.id[i];
      if (!is_sce) continue;
      ++sces, membrane += native ? 1 : 0;
      // Normals of membrane elements: an interior element's 2D normal bisects its largest gap, which
      // can nearly tie with another, so positions apart by round-off may pick the other one.
      if (native) worst = std::max(worst, norm(Vec3{m[a + 1], m[a + 2], m[a + 3]} - s.normal[i]));
    }
    EXPECT_GT(membrane, sces / 5) << name;  // a real surface: neither none nor every element
    EXPECT_LT(membrane, sces) << name;
    EXPECT_LT(worst, 1e-9) << name << " step " << steps;
    std::printf("fix sem/membrane %dD, step %d: %zu of %zu SCEs membrane as natively, normals within %.2g\n", dim,
                steps, membrane, sces, worst);
  }
}

TEST(FixSemMembrane, FlagsAndNormalsEqualTheNativeDetection) {
  expect_native_membrane("membrane3d.toml", kThermal + "[processes.membrane]\ninterval = 0.005\n", 3);
  expect_native_membrane("membrane2d.toml", kMembrane2d, 2);
}

// fix sem/juxtacrine: the native signaling of (1) 64 one-element cells held on the periodic lattice
// of juxtacrine_single.toml with 5 % noise, (2) 16 cells of 10 elements equilibrated natively and
// held, their membrane from fix sem/membrane, membrane-fraction weights, no noise, (3) the same cells
// moving (fix sem/bd; weights recomputed as they move): every cell's a, f, b after the run equal the
// native process's, on 1 and 2 ranks.
const char* kSignalLattice = R"([system]
dimension = 2
boundary = ["periodic", "periodic"]
box_lo = ["-10 um", "-8.660254037844386 um"]
box_hi = ["150 um", "129.9038105676658 um"]
seed = 3
[cell_types.cell]
radius = "10 um"
elements = 1
[[lattices]]
type = "cell"
kind = "hexagonal"
count = [8, 8]
spacing = "20 um"
shape = "element"
[[stages]]
name = "signal"
duration = "300 min"
dt = "0.1 min"
mechanics = false
processes = ["juxtacrine"]
[processes.juxtacrine]
initial_noise = 0.05
dt = "0.1 min"
)";

const char* kSignalTissue = R"([system]
dimension = 2
boundary = ["periodic", "periodic"]
box_lo = ["-9.525 um", "-8.248891971046778 um"]
box_hi = ["66.675 um", "57.742243797327446 um"]
temperature = 298.0
seed = 2
[cell_types.cell]
radius = "10 um"
elements = 10
[[lattices]]
type = "cell"
kind = "hexagonal"
count = [4, 4]
spacing = "19.05 um"
shape = "ball"
element_jitter = 1.0
[[stages]]
name = "equilibrate"
duration = 1.0
dt = 1e-3
processes = ["membrane"]
[processes.membrane]
interval = 0.5
[processes.juxtacrine]
normalisation = "membrane"
dt = "0.1 min"
)";
const char* kSignalStage = R"(
[[stages]]
name = "signal"
duration = "200 min"
dt = "0.1 min"
mechanics = false
processes = ["juxtacrine"]
)";

// The species of every cell after `steps` steps under LAMMPS, on rank 0: held steps of 0.1 min, or
// with `moving` thermal Brownian steps of 1 ms counted from `start` (the native step count).
std::vector<signaling::Species> juxtacrine_by_lammps(const Fixture& fx, int steps, bool membrane, bool moving = false,
                                                     long start = 0) {
  auto* lmp = open_lammps(MPI_COMM_WORLD);
  std::vector<std::string> script = read_commands(fx.data, fx.scenario, 2, "p p p");
  script.insert(script.end(), {"neighbor 5e-7 bin", "neigh_modify every 1 delay 0 check yes"});
  if (moving)
    script.insert(script.end(), {"fix bd all sem/bd " + fx.scenario, "timestep 1e-3",
                                 "reset_timestep " + std::to_string(start)});
  else
    script.push_back("timestep 6.0");
  if (membrane) script.push_back("fix membrane all sem/membrane " + fx.scenario);
  script.push_back("fix signal all sem/juxtacrine " + fx.scenario);
  script.push_back("run " + std::to_string(steps));
  for (const std::string& line : script) lmp->input->one(line);
  const auto* fix = dynamic_cast<sempp::lammps::FixSemJuxtacrine*>(lmp->modify->fix[lmp->modify->find_fix("signal")]);
  std::vector<signaling::Species> out = fix ? fix->species() : std::vector<signaling::Species>{};
  delete lmp;
  return out;
}

// Writes `text` as the scenario and its initial state (with `equilibrate`, its final state after a
// native run) as the data file.
Fixture signaling_fixture(const std::string& name, const std::string& text, bool equilibrate) {
  Fixture fx;
  fx.dir = "lammps_test";
  fx.scenario = fx.dir + "/" + name;
  fx.data = fx.scenario + ".data";
  if (rank() == 0) {
    std::filesystem::create_directories(fx.dir);
    io::write_file_atomic(fx.scenario, text);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  fx.sim = std::make_unique<Simulation>(io::load_scenario(fx.scenario).scenario);
  if (equilibrate) {
    struct None : RunObserver {} none;
    fx.sim->run(none);
  }
  if (rank() == 0) write_data(fx);
  MPI_Barrier(MPI_COMM_WORLD);
  return fx;
}

void expect_species_equal(const std::vector<signaling::Species>& lammps, const std::vector<signaling::Species>& native,
                          const char* what) {
  ASSERT_EQ(lammps.size(), native.size()) << what;
  double worst = 0.0, spread = 0.0;
  for (std::size_t c = 0; c < native.size(); ++c)
    for (std::size_t k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(lammps[c][k] - native[c][k]) / native[c][k]);
      spread = std::max(spread, std::abs(native[c][k] - native[0][k]) / native[0][k]);
    }
  EXPECT_GT(spread, 0.01) << what;  // the cells differ: a pattern is forming
  EXPECT_LT(worst, 1e-9) << what;
  std::printf("fix sem/juxtacrine, %s: %zu cells, largest relative difference from the native run %.2g (cells differ "
              "by up to %.0f %%)\n", what, native.size(), worst, 100.0 * spread);
}

std::vector<signaling::Species> native_species(const Simulation& sim) {
  std::vector<signaling::Species> x;
  for (const Cell& c : sim.engine().cells.rows) x.push_back(c.signal);
  return x;
}

TEST(FixSemJuxtacrine, HeldTissueSignalsAsTheNativeProcess) {
  {  // one-element lattice: the process's own run of the scenario
    Fixture fx = signaling_fixture("signal_lattice.toml", kSignalLattice, false);
    const auto lammps = juxtacrine_by_lammps(fx, 3000, false);
    struct None : RunObserver {} none;
    fx.sim->run(none);
    if (rank() == 0) expect_species_equal(lammps, native_species(*fx.sim), "64 one-element cells, 300 min");
  }
  {  // many-element cells: equilibrated natively, then held; the native run goes on in a signal stage
    Fixture fx = signaling_fixture("signal_tissue.toml", kSignalTissue, true);
    const auto lammps = juxtacrine_by_lammps(fx, 2000, true);
    const std::string full = fx.scenario + ".full.toml";  // the same scenario with its signal stage
    if (rank() == 0) io::write_file_atomic(full, std::string(kSignalTissue) + kSignalStage);
    MPI_Barrier(MPI_COMM_WORLD);
    Simulation both(io::load_scenario(full).scenario);
    struct None : RunObserver {} none;
    both.run(none);
    if (rank() == 0) expect_species_equal(lammps, native_species(both), "16 cells of 10 elements, 200 min");
  }
  {  // the same cells moving (thermal steps, membrane every 0.5 s), signaling 600x faster: 2 s = 20 min
    const std::string text = std::string(kSignalTissue) + "time_scale = 600.0\n";
    Fixture fx = signaling_fixture("signal_moving.toml", text, true);
    const auto lammps = juxtacrine_by_lammps(fx, 2000, true, true, 1000);  // after the 1000 steps of equilibration
    const std::string full = fx.scenario + ".full.toml";
    if (rank() == 0)
      io::write_file_atomic(full, text + "[[stages]]\nname = \"signal\"\nduration = 2.0\ndt = 1e-3\n"
                                         "processes = [\"membrane\", \"juxtacrine\"]\n");
    MPI_Barrier(MPI_COMM_WORLD);
    Simulation both(io::load_scenario(full).scenario);
    struct None : RunObserver {} none;
    both.run(none);
    if (rank() == 0) expect_species_equal(lammps, native_species(both), "16 moving cells of 10 elements, 20 min");
  }
}

// fix sem/walls: two cells with a nucleus between a substrate below and a plane above, each within
// its cutoff of some elements: pair plus wall forces equal the native engine's (walls on SCEs only).
TEST(FixSemWalls, WallForcesEqualTheNativeEngine) {
  Simulation probe(io::resolve_scenario(io::parse_toml(kScenario, "probe.toml"), "probe.toml").scenario);
  const ElementStore& p = probe.engine().elements;
  double low = 1.0, high = -1.0;
  for (Slot i = 0; i < p.slots(); ++i) low = std::min(low, p.position[i].z), high = std::max(high, p.position[i].z);
  const double r_eq = probe.scaled()[0].r_eq;
  char walls[512];
  std::snprintf(walls, sizeof walls,
                "[walls.substrate]\naxis = \"z\"\nposition = %.17g\nside = \"above\"\n"
                "[walls.lid]\naxis = \"z\"\nposition = %.17g\nside = \"below\"\nform = \"paper\"\n",
                low - 0.4 * r_eq, high + 0.6 * r_eq);
  Fixture fx = prepare("walls.toml", std::string(kScenario) + walls, true);
  const std::vector<double> f = run_lammps(fx, 0, false, {"fix walls all sem/walls " + fx.scenario});
  if (rank() != 0) return;
  Engine& e = fx.sim->engine();
  ASSERT_EQ(e.walls().size(), 2u);
  e.compute_forces();
  const std::vector<Vec3> with = e.forces();
  const std::vector<Wall> kept = e.walls();
  e.walls().clear();
  e.compute_forces();
  const ElementStore& s = e.elements;
  double largest = 0.0, wall_part = 0.0, worst = 0.0;
  for (Slot i = 0; i < s.slots(); ++i) largest = std::max(largest, norm(with[i]));
  for (Slot i = 0; i < s.slots(); ++i) {
    const std::size_t a = 3 * static_cast<std::size_t>(s.id[i]);
    worst = std::max(worst, norm(Vec3{f[a], f[a + 1], f[a + 2]} - with[i]));
    wall_part = std::max(wall_part, norm(with[i] - e.forces()[i]));
  }
  e.walls() = kept;
  EXPECT_GT(wall_part, 0.01 * largest);  // the walls do push
  EXPECT_LT(worst, 1e-12 * largest);
  std::printf("fix sem/walls: forces within %.2g of the largest (walls' part up to %.2g of it)\n", worst / largest,
              wall_part / largest);
}

// fix sem/migration: a cell relaxed natively with its polarity (2D: from the shape, as
// scenarios/migration_2d.toml; 3D: imposed in the plane with rotational noise, on a substrate, as
// migration_3d.toml) migrates 10 s under LAMMPS (20 events). On 1 and N ranks: the same events,
// atoms and phi states, positions equal to round-off; every event in flight has its copy and its
// removal, the element count is kept; the centroid moves as the events predict.
const char* kMigration2d = R"([system]
dimension = 2
temperature = 298.0
seed = 3
[cell_types.cell]
elements = 100
[[cells]]
center = [0.0, 0.0]
[[stages]]
duration = 2.0
dt = 1e-3
processes = ["polarity"]
[processes.polarity]
interval = 0.1
[processes.migration]
ramp = 1.0
interval = 0.5
)";
const char* kMigration3d = R"([system]
dimension = 3
temperature = 298.0
seed = 5
[cell_types.cell]
elements = 200
[walls.substrate]
axis = "z"
position = "-10.5 um"
side = "above"
epsilon = 0.28
sigma = 0.58
[[cells]]
center = [0.0, 0.0, 0.0]
[[stages]]
duration = 3.0
dt = 1e-3
[processes.polarity]
mode = "imposed"
direction = [1.0, 1.0, 0.0]
rotational_diffusion = 1e-3
in_plane = true
[processes.migration]
ramp = 1.0
interval = 0.25
)";

// The native continuation: migration for the 10 s LAMMPS runs.
const char* kMigrateStage = R"(
[[stages]]
name = "migrate"
duration = 10.0
dt = 1e-3
processes = ["polarity", "migration"]
)";

struct MigrationRun {
  std::vector<io::LammpsAtom> start, end;  // by id
  std::vector<double> vector;              // fix sem/migration's
};

MigrationRun run_migration(MPI_Comm comm, const Fixture& fx, int dim, int steps, const std::string& dump) {
  std::vector<std::string> fixes{"fix migrate all sem/migration " + fx.scenario};
  if (dim == 3) fixes.push_back("fix walls all sem/walls " + fx.scenario);
  const FixRun r = run_fixes(comm, fx, dim, dim == 2 ? "s s p" : "s s s", 5e-7, fixes, "migrate", steps, steps, dump);
  return {io::read_lammps_dump(r.dump, dump, 0).atoms,
          io::read_lammps_dump(r.dump, dump, static_cast<std::uint64_t>(steps)).atoms, r.vector};
}

Vec3 sce_centroid(const std::vector<io::LammpsAtom>& atoms) {
  Vec3 sum{};
  double n = 0.0;
  for (const auto& a : atoms)
    if (a.radius <= 0.0) sum += a.x, n += 1.0;
  return (1.0 / n) * sum;
}

void expect_migration(const std::string& name, const char* text, int dim) {
  Fixture fx = signaling_fixture(name, text, true);  // relaxed natively
  const double r_eq = fx.sim->scaled()[0].r_eq;
  const int steps = 10000;
  const MigrationRun many = run_migration(MPI_COMM_WORLD, fx, dim, steps, fx.dir + "/" + name + "_np.dump");
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const MigrationRun one = run_migration(alone, fx, dim, steps, fx.dir + "/" + name + "_1.dump");
  MPI_Comm_free(&alone);

  // Event k at t = k interval < 10 s copied a front SCE and began removing a rear one; those of the
  // last T_p = 1 s are in flight at the end (the run's last step is at t = 9.999 s).
  const double interval = dim == 2 ? 0.5 : 0.25;
  const auto events = static_cast<std::size_t>(std::llround(10.0 / interval)) - 1;
  const auto in_flight = static_cast<std::size_t>(std::llround(1.0 / interval));
  EXPECT_EQ(many.vector.at(0), static_cast<double>(events)) << name;
  EXPECT_EQ(many.vector.at(1), 1.0) << name;
  const std::size_t initial = many.start.size();
  std::size_t polymerizing = 0, depolymerizing = 0;
  for (const auto& a : many.end) polymerizing += a.phi_state == 1, depolymerizing += a.phi_state == 2;
  EXPECT_EQ(polymerizing, in_flight) << name;
  EXPECT_EQ(depolymerizing, in_flight) << name;
  EXPECT_EQ(many.end.size(), initial + depolymerizing) << name;  // the element count is kept
  EXPECT_EQ(many.end.back().id, many.start.back().id + events) << name;  // one new id per event

  // The centroid of the SCEs moves as the events predict, sum (y_front - y_rear) / N: the measured
  // share of the prediction (in 3D the substrate holds the cell back: natively about 0.85 after
  // 10 s) and the predicted displacement are the native process's from the same relaxed state,
  // which picks other elements (slot order) with the same rules: to within 0.1 and 25 %.
  const Vec3 moved = sce_centroid(many.end) - sce_centroid(many.start);
  const double predicted = many.vector.at(4);
  Simulation native(io::resolve_scenario(io::parse_toml(std::string(text) + kMigrateStage, name), name).scenario);
  struct Quiet : RunObserver {} quiet;
  native.run(quiet);
  const Observation o = native.observe();
  const double native_net = test_support::cell_column(o, "net_displacement").at(0);
  const double native_predicted = test_support::cell_column(o, "predicted_displacement").at(0);
  EXPECT_GT(predicted, 0.3 * r_eq) << name;
  EXPECT_NEAR(norm(moved) / predicted, native_net / native_predicted, 0.1) << name;
  EXPECT_NEAR(predicted, native_predicted, 0.25 * native_predicted) << name;
  if (dim == 3) {
    EXPECT_GT(dot(moved, Vec3{1.0, 1.0, 0.0}) / (std::sqrt(2.0) * norm(moved)), 0.9) << name;  // the imposed direction
    for (const auto& a : many.end) EXPECT_GT(a.x.z, -10.5e-6) << name << " atom " << a.id;  // above the substrate
  }

  // The same run on 1 and N ranks.
  ASSERT_EQ(one.end.size(), many.end.size()) << name;
  double worst = 0.0;
  for (std::size_t k = 0; k < one.end.size(); ++k) {
    ASSERT_EQ(one.end[k].id, many.end[k].id) << name;
    EXPECT_EQ(one.end[k].phi_state, many.end[k].phi_state) << name << " atom " << one.end[k].id;
    worst = std::max(worst, norm(one.end[k].x - many.end[k].x));
  }
  EXPECT_LT(worst, 1e-4 * r_eq) << name;  // round-off grown by copies starting on their parents; a wrong
                                           // pick or force would be of order r_eq
  EXPECT_EQ(one.vector.at(0), many.vector.at(0)) << name;
  std::printf("fix sem/migration, %s: %.0f events in %d steps, centroid moved %.3g r_eq (predicted %.3g; native %.3g, "
              "predicted %.3g), path %.3g; 1 vs N ranks %.3g r_eq\n", name.c_str(), many.vector.at(0), steps,
              norm(moved) / r_eq, predicted / r_eq, native_net / r_eq, native_predicted / r_eq, many.vector.at(3) / r_eq,
              worst / r_eq);
}

TEST(FixSemMigration, SameEventsOnAnyRankCountAndTheCentroidMovesAsPredicted) {
  expect_migration("migration_2d.toml", kMigration2d, 2);
  expect_migration("migration_3d.toml", kMigration3d, 3);
}

// fix sem/remodeling: the circling pair (scenarios/circling_b.toml's cells, relaxed natively), the
// quiescent cell remodeling its membrane by the total density under LAMMPS with fix sem/membrane.
// The densities of the first event equal cell::count_density on the same configuration; the element
// removed is one of the lowest density among the steady membrane SCEs; on 1 and N ranks the same
// run; every event in flight has its copy and its removal.
const char* kRemodeling = R"([system]
dimension = 2
temperature = 298.0
seed = 7
[cell_types.migrating]
elements = 100
inter_strength = 0.4
[cell_types.quiescent]
elements = 100
inter_strength = 0.4
[[cells]]
type = "quiescent"
center = [0.0, 0.0]
[[cells]]
type = "migrating"
center = ["19 um", 0.0]
[[stages]]
duration = 2.0
dt = 1e-3
[processes.membrane]
interval = 0.25
[processes.remodeling]
types = ["quiescent"]
metric = "d"
where = "membrane"
ramp = 1.0
interval = 0.5
)";

// Every column of a dump's snapshot at `timestep`, by atom id.
std::map<std::uint64_t, std::map<std::string, double>> dump_rows(const std::string& text, std::uint64_t timestep) {
  std::istringstream in(text);
  std::string line;
  std::map<std::uint64_t, std::map<std::string, double>> out;
  while (std::getline(in, line)) {
    if (line != "ITEM: TIMESTEP") continue;
    std::getline(in, line);
    const bool wanted = std::stoull(line) == timestep;
    std::getline(in, line), std::getline(in, line);
    const auto n = std::stoul(line);
    for (int k = 0; k < 5; ++k) std::getline(in, line);  // box bounds (4 lines), then the columns
    std::istringstream header(line.substr(std::strlen("ITEM: ATOMS ")));
    std::vector<std::string> names;
    for (std::string w; header >> w;) names.push_back(w);
    for (std::size_t a = 0; a < n; ++a) {
      std::getline(in, line);
      if (!wanted) continue;
      std::istringstream row(line);
      std::map<std::string, double> values;
      for (const std::string& name : names) row >> values[name];
      out[static_cast<std::uint64_t>(values["id"])] = values;
    }
    if (wanted) return out;
  }
  ADD_FAILURE() << "no snapshot at step " << timestep;
  return out;
}

std::string run_remodeling(MPI_Comm comm, const Fixture& fx, int steps, const std::string& dump) {
  return run_fixes(comm, fx, 2, "s s p", 5e-7,
                   {"fix membrane all sem/membrane " + fx.scenario, "fix remodel all sem/remodeling " + fx.scenario},
                   "remodel", steps, 500, dump, " f_membrane[1] f_remodel[1] f_remodel[2]")
      .dump;
}

TEST(FixSemRemodeling, DensitiesAndPicksFollowTheNativeRulesOnAnyRankCount) {
  Fixture fx = signaling_fixture("remodeling.toml", kRemodeling, true);  // relaxed natively
  const int steps = 5000;
  const std::string many = run_remodeling(MPI_COMM_WORLD, fx, steps, fx.dir + "/remodeling_np.dump");
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const std::string one = run_remodeling(alone, fx, steps, fx.dir + "/remodeling_1.dump");
  MPI_Comm_free(&alone);
  const double r_eq = fx.sim->scaled()[0].r_eq;
  const CellId quiescent = 0;

  // The first event (t = 0.5 s, step 501) counted the densities on the positions of step 500; the
  // dump of step 1000 shows them (the next event is at step 1001).
  const auto before = dump_rows(many, 500), after = dump_rows(many, 1000);
  const std::string at500 = fx.dir + "/remodeling_500.dump";
  {
    std::ofstream out(at500);
    std::istringstream in(many);
    std::string line;  // the snapshot of step 500 alone, for the native reader
    bool keep = false;
    while (std::getline(in, line)) {
      if (line == "ITEM: TIMESTEP") {
        std::string ts;
        std::getline(in, ts);
        keep = ts == "500";
        if (keep) out << line << "\n" << ts << "\n";
        continue;
      }
      if (keep) out << line << "\n";
    }
  }
  const auto native = from_dump(fx, at500, 500);
  Engine& e = native->engine();
  const auto radius = radius_per_type(native->scenario(), native->scaled(), 1.5, "processes.density.radius");
  cell::count_density(e.elements, e.current_neighbor_list(), e.config().box, radius);
  const ElementStore& s = e.elements;
  std::size_t compared = 0;
  double lowest = 1e300;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i) || s.cell[i] != quiescent || s.kind[i] != ElementKind::Sce) continue;
    const auto& row = after.at(s.id[i] + 1);
    EXPECT_EQ(row.at("f_remodel[1]"), s.density_int[i]) << "atom " << s.id[i] + 1;
    EXPECT_EQ(row.at("f_remodel[2]"), s.density_ext[i]) << "atom " << s.id[i] + 1;
    ++compared;
    const auto& was = before.at(s.id[i] + 1);
    if (was.at("f_membrane[1]") > 0.5 && was.at("i_phistate") == 0.0)
      lowest = std::min(lowest, static_cast<double>(s.density_int[i] + s.density_ext[i]));
  }
  EXPECT_GE(compared, 100u);
  std::size_t removing = 0, copies = 0;
  for (const auto& [id, row] : after) {
    if (row.at("i_phistate") == 2.0) {
      ++removing;
      EXPECT_EQ(row.at("f_remodel[1]") + row.at("f_remodel[2]"), lowest) << "removed atom " << id;
    }
    copies += row.at("i_phistate") == 1.0;
  }
  EXPECT_EQ(removing, 1u);
  EXPECT_EQ(copies, 1u);
  EXPECT_GT(lowest, 0.0);

  // The end: the events of the last T_p in flight (4.0 and 4.5 s); the same on 1 and N ranks.
  const auto end_many = dump_rows(many, steps), end_one = dump_rows(one, steps);
  std::size_t polymerizing = 0, depolymerizing = 0;
  for (const auto& [id, row] : end_many)
    polymerizing += row.at("i_phistate") == 1.0, depolymerizing += row.at("i_phistate") == 2.0;
  EXPECT_EQ(polymerizing, 2u);
  EXPECT_EQ(depolymerizing, 2u);
  EXPECT_EQ(end_many.size(), before.size() + depolymerizing);
  ASSERT_EQ(end_one.size(), end_many.size());
  double worst = 0.0;
  for (const auto& [id, row] : end_many) {
    const auto& other = end_one.at(id);
    EXPECT_EQ(other.at("i_phistate"), row.at("i_phistate")) << "atom " << id;
    worst = std::max(worst, std::hypot(other.at("x") - row.at("x"), other.at("y") - row.at("y")));
  }
  EXPECT_LT(worst, 1e-4 * r_eq);
  std::printf("fix sem/remodeling: densities of %zu SCEs equal the native counts; removed at d = %.0f (the lowest); "
              "1 vs N ranks %.3g r_eq after %d steps\n", compared, lowest, worst / r_eq, steps);
}

// fix sem/growth: two 2D cells grown from one element each (as scenarios/quickstart.toml) under
// LAMMPS: every cell reaches its N, ids unique, the same on 1 and N ranks; each cell one connected
// cluster of the native grown cell's size.
const char* kGrowth = R"([system]
dimension = 2
temperature = 298.0
seed = 4
[cell_types.cell]
elements = 60
[[cells]]
center = ["-7 um", 0.0]
shape = "grow"
[[cells]]
center = ["7 um", 0.0]
shape = "grow"
[[stages]]
name = "grow"
duration = 6.0
dt = 1e-3
processes = ["growth"]
)";

struct GrowthRun {
  std::vector<io::LammpsAtom> atoms;  // at the end, by id
  std::vector<double> vector;         // fix sem/growth's
};

GrowthRun run_growth(MPI_Comm comm, const Fixture& fx, int steps, const std::string& dump) {
  // Shrink-wrapped, at least the padded box of the data file (two atoms alone make no box).
  const FixRun r = run_fixes(comm, fx, 2, "m m p", 5e-7, {"fix grow all sem/growth " + fx.scenario}, "grow", steps,
                             steps, dump);
  return {io::read_lammps_dump(r.dump, dump, static_cast<std::uint64_t>(steps)).atoms, r.vector};
}

// Radius of gyration of positions (m), and whether they form one cluster linked within `link`.
std::pair<double, bool> rg_and_connected(const std::vector<Vec3>& x, double link) {
  Vec3 c{};
  for (const Vec3& p : x) c += p;
  c = (1.0 / static_cast<double>(x.size())) * c;
  double rg2 = 0.0;
  for (const Vec3& p : x) rg2 += norm2(p - c);
  std::vector<bool> seen(x.size(), false);
  std::vector<std::size_t> todo{0};
  seen[0] = true;
  std::size_t reached = 1;
  while (!todo.empty()) {
    const std::size_t a = todo.back();
    todo.pop_back();
    for (std::size_t b = 0; b < x.size(); ++b)
      if (!seen[b] && norm(x[b] - x[a]) < link) seen[b] = true, ++reached, todo.push_back(b);
  }
  return {std::sqrt(rg2 / static_cast<double>(x.size())), reached == x.size()};
}

TEST(FixSemGrowth, CellsGrowToTheirSizeOnAnyRankCountAsNatively) {
  Fixture fx = signaling_fixture("growth.toml", kGrowth, false);  // the initial state: one element per cell
  const int steps = 6000;
  const GrowthRun many = run_growth(MPI_COMM_WORLD, fx, steps, fx.dir + "/growth_np.dump");
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const GrowthRun one = run_growth(alone, fx, steps, fx.dir + "/growth_1.dump");
  MPI_Comm_free(&alone);
  const double r_eq = fx.sim->scaled()[0].r_eq;

  // Events at 0.1 .. 5.9 s (T / N = 0.1 s): 59 copies per cell, 60 elements each.
  EXPECT_EQ(many.vector.at(0), 118.0);
  EXPECT_EQ(many.vector.at(1), 0.0);
  ASSERT_EQ(many.atoms.size(), 120u);
  for (std::size_t k = 0; k < many.atoms.size(); ++k) EXPECT_EQ(many.atoms[k].id, k + 1);
  struct Quiet : RunObserver {} quiet;
  fx.sim->run(quiet);  // the native growth from the same state
  const ElementStore& s = fx.sim->engine().elements;
  for (std::uint64_t mol = 1; mol <= 2; ++mol) {
    std::vector<Vec3> lammps, native;
    for (const auto& a : many.atoms)
      if (a.mol == mol) lammps.push_back(a.x);
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.cell[i] == mol - 1) native.push_back(s.position[i]);
    EXPECT_EQ(lammps.size(), 60u) << "cell " << mol - 1;
    EXPECT_EQ(native.size(), 60u) << "cell " << mol - 1;
    const auto [rg, connected] = rg_and_connected(lammps, 1.5 * r_eq);
    const auto [native_rg, native_connected] = rg_and_connected(native, 1.5 * r_eq);
    EXPECT_TRUE(connected) << "cell " << mol - 1;
    EXPECT_TRUE(native_connected) << "cell " << mol - 1;
    EXPECT_NEAR(rg, native_rg, 0.1 * native_rg) << "cell " << mol - 1;
    std::printf("fix sem/growth: cell %llu grew to %zu elements, Rg %.3g r_eq (native %.3g)\n",
                static_cast<unsigned long long>(mol - 1), lammps.size(), rg / r_eq, native_rg / r_eq);
  }

  // The same on 1 and N ranks.
  ASSERT_EQ(one.atoms.size(), many.atoms.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < one.atoms.size(); ++k) {
    EXPECT_EQ(one.atoms[k].mol, many.atoms[k].mol);
    worst = std::max(worst, norm(one.atoms[k].x - many.atoms[k].x));
  }
  EXPECT_LT(worst, 1e-4 * r_eq);
  EXPECT_EQ(one.vector, many.vector);
  std::printf("fix sem/growth: 1 vs N ranks %.3g r_eq after %d steps\n", worst / r_eq, steps);
}

// fix sem/nucleus: two 3D cells get their nuclei under LAMMPS as the native process makes them at
// its stage's start: the same SCEs removed, the same nuclei (ids, radii, centres), and after the
// first step every element where the native run has it, on 1 and N ranks.
const std::string kNucleus = std::string(kThermal).substr(0, std::string(kThermal).find("[[stages]]")) +
                             "[[stages]]\nduration = 0.002\ndt = 1e-3\nprocesses = [\"nucleus\"]\n"
                             "[processes.nucleus]\nvolume_fraction = 0.15\nramp = 0.5\n";

TEST(FixSemNucleus, SameNucleiAndRemovalsAsTheNativeProcess) {
  Fixture fx = signaling_fixture("nucleus.toml", kNucleus, false);  // the initial state
  const int steps = 2;
  auto run = [&](MPI_Comm comm, const std::string& dump) {
    const FixRun r = run_fixes(comm, fx, 3, "f f f", 5e-7, {"fix nucleus all sem/nucleus " + fx.scenario}, "nucleus",
                               steps, steps, dump);
    return std::pair{r.vector.at(0), io::read_lammps_dump(r.dump, dump, steps).atoms};
  };
  const auto [made, many] = run(MPI_COMM_WORLD, fx.dir + "/nucleus_np.dump");
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const auto [made_one, one] = run(alone, fx.dir + "/nucleus_1.dump");
  MPI_Comm_free(&alone);
  const std::size_t initial = fx.sim->engine().elements.live();
  struct Quiet : RunObserver {} quiet;
  fx.sim->run(quiet);  // the native process: nuclei at the stage's start, then the same steps
  const ElementStore& s = fx.sim->engine().elements;
  const double r_eq = fx.sim->scaled()[0].r_eq;

  EXPECT_EQ(made, 2.0);
  EXPECT_EQ(made_one, 2.0);
  EXPECT_EQ(s.live(), initial - 2 * 23 + 2);  // round(0.15 x 150) = 23 SCEs per cell make room
  for (const auto* atoms : {&many, &one}) {
    ASSERT_EQ(atoms->size(), s.live());
    double worst = 0.0, radius_error = 0.0;
    std::size_t nuclei = 0;
    for (const auto& a : *atoms) {
      const auto it = std::find_if(s.id.begin(), s.id.end(), [&](std::uint64_t id) { return id + 1 == a.id; });
      ASSERT_NE(it, s.id.end()) << "atom " << a.id << " is not alive natively";
      const auto i = static_cast<Slot>(it - s.id.begin());
      ASSERT_TRUE(s.alive(i)) << "atom " << a.id;
      EXPECT_EQ(a.mol, s.cell[i] + 1);
      worst = std::max(worst, norm(a.x - s.position[i]));
      if (a.radius > 0.0) {
        ++nuclei;
        EXPECT_EQ(s.kind[i], ElementKind::Nucleus);
        EXPECT_GT(a.id, initial);  // new ids, after every initial one
        radius_error = std::max(radius_error, std::abs(a.radius - s.radius[i]) / s.radius[i]);
      }
    }
    EXPECT_EQ(nuclei, 2u);
    EXPECT_LT(radius_error, 1e-12);
    EXPECT_LT(worst, 1e-9 * r_eq);
    std::printf("fix sem/nucleus: %zu nuclei, %zu elements as natively; radii within %.2g, positions within %.3g "
                "r_eq after %d steps\n", nuclei, atoms->size(), radius_error, worst / r_eq, steps);
  }
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) ::testing::GTEST_FLAG(output) = "";
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
