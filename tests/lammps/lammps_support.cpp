// The helpers shared by the tests of sempp-lammps's styles (lammps_support.hpp).
#include "lammps_support.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "atom.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "register.h"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"

namespace sempp::lammps_test {

const std::string& scratch_dir() {
  static const std::string dir = [] {
    std::string path;
    if (rank() == 0) {
      path = (std::filesystem::temp_directory_path() / "sempp-lammps-test-XXXXXX").string();
      if (::mkdtemp(path.data()) == nullptr) {
        std::perror(("mkdtemp " + path).c_str());
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
    }
    int length = static_cast<int>(path.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
    path.resize(static_cast<std::size_t>(length));
    MPI_Bcast(path.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
    return path;
  }();
  return dir;
}

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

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

LAMMPS_NS::LAMMPS* open_lammps(MPI_Comm comm) {
  const char* args[] = {"sempp-lammps", "-log", "none", "-screen", "none"};
  auto* lmp = new LAMMPS_NS::LAMMPS(5, const_cast<char**>(args), comm);
  sempp::lammps::register_styles(lmp);
  return lmp;
}

std::vector<std::string> read_commands(const std::string& data, const std::string& scenario, int dim,
                                       const std::string& boundary) {
  return {"units si", "dimension " + std::to_string(dim), "atom_style molecular", "boundary " + boundary,
          "fix props all property/atom d_phi i_phistate d_radius d_ramp_from d_ramp_to d_ramp_start d_ramp_duration "
          "ghost yes",
          "read_data " + data + " fix props NULL Properties", "pair_style sem " + scenario, "pair_coeff * *",
          "mass * 1.0"};
}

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

std::vector<double> run_lammps(const Fixture& fx, int steps, bool positions, const std::vector<std::string>& extra) {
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
  const std::string& dir = scratch_dir();
  if (rank() == 0) io::write_file_atomic(dir + "/" + name, text);
  MPI_Barrier(MPI_COMM_WORLD);
  Fixture fx = build(dir, name, phi_states);
  fx.data = dir + "/" + name + ".data";
  if (rank() == 0) write_data(fx);
  MPI_Barrier(MPI_COMM_WORLD);
  return fx;
}

Fixture signaling_fixture(const std::string& name, const std::string& text, bool equilibrate) {
  Fixture fx;
  fx.dir = scratch_dir();
  fx.scenario = fx.dir + "/" + name;
  fx.data = fx.scenario + ".data";
  if (rank() == 0) io::write_file_atomic(fx.scenario, text);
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

std::unique_ptr<Simulation> from_dump(const Fixture& fx, const std::string& file, std::optional<std::uint64_t> timestep) {
  return io::simulation_from_lammps(io::load_scenario(fx.scenario).scenario,
                                    io::read_lammps_dump(io::read_file(file), file, timestep), file);
}

FixRun run_fixes(MPI_Comm comm, const Fixture& fx, int dim, const std::string& boundary, double skin,
                 const std::vector<std::string>& fixes, const std::string& id, int steps, int dump_every,
                 const std::string& dump, const std::string& columns) {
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

}  // namespace sempp::lammps_test
