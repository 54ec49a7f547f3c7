// sempp-lammps against the native engine, on 1 and 2 MPI ranks (ctest: lammps_pair_forces_np1/2).
// The same configuration (two adhering cells with a nucleus; for the forces also elements
// polymerizing, depolymerizing and swollen) is written as a LAMMPS data file.
//  - pair_style sem: every element's force within 1e-12 of the sum of its pair-force magnitudes;
//  - fix sem/bd: 2000 thermal Brownian steps follow the native trajectory (same noise keys) to
//    round-off, which also makes the 1- and 2-rank trajectories equal.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "atom.h"
#include "input.h"
#include "lammps.h"
#include "register.h"
#include "sempp/forces/pair_resolve.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"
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

// Runs the data file through sempp-lammps: `steps` steps of fix sem/bd (0: forces only). Returns
// the per-atom `what` ("f" or "x") by atom id on rank 0.
std::vector<double> run_lammps(const Fixture& fx, int steps, bool positions) {
  const char* args[] = {"sempp-lammps", "-log", "none", "-screen", "none"};
  auto* lmp = new LAMMPS_NS::LAMMPS(5, const_cast<char**>(args), MPI_COMM_WORLD);
  sempp::lammps::register_styles(lmp);
  std::vector<std::string> script = {"units si", "atom_style molecular", "boundary f f f",
                                     "fix props all property/atom d_phi i_phistate d_radius ghost yes",
                                     "read_data " + fx.data + " fix props NULL Properties",
                                     "pair_style sem " + fx.scenario, "pair_coeff * *", "mass * 1.0",
                                     "neighbor 5e-7 bin", "neigh_modify every 1 delay 0 check yes"};  // boundary f: the data file pads the box
  if (steps > 0) script.insert(script.end(), {"fix bd all sem/bd " + fx.scenario, "timestep 1e-3"});
  script.push_back("run " + std::to_string(steps));
  for (const std::string& line : script) lmp->input->one(line);
  // Values by atom id, summed over ranks (each atom is local on exactly one).
  const int n = static_cast<int>(lmp->atom->natoms);
  std::vector<double> mine(3 * static_cast<std::size_t>(n), 0.0), all(mine.size());
  double** v = positions ? lmp->atom->x : lmp->atom->f;
  for (int i = 0; i < lmp->atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) mine[3 * static_cast<std::size_t>(lmp->atom->tag[i] - 1) + a] = v[i][a];
  MPI_Reduce(mine.data(), all.data(), 3 * n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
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
