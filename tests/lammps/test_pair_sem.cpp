// pair_style sem against the native engine: the same configuration (two adhering cells with
// elements polymerizing, depolymerizing and swollen, and a nucleus) written as a LAMMPS data file;
// every element's force must agree within 1e-12 of the sum of the magnitudes of its pair forces.
// Run on 1 and 2 MPI ranks (ctest: test_lammps_pair_1, test_lammps_pair_2).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "atom.h"
#include "input.h"
#include "lammps.h"
#include "register.h"
#include "sempp/forces/pair_resolve.hpp"
#include "sempp/io/files.hpp"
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

struct Fixture {
  std::string dir, scenario, data;
  std::unique_ptr<Simulation> sim;
};

// The native system: the scenario's two balls, then phi states set by hand and a nucleus.
Fixture build(const std::string& dir) {
  Fixture fx;
  fx.dir = dir;
  fx.scenario = dir + "/tissue.toml";
  fx.data = dir + "/tissue.data";
  fx.sim = std::make_unique<Simulation>(io::load_scenario(fx.scenario).scenario);
  Engine& e = fx.sim->engine();
  ElementStore& s = e.elements;
  const double r_eq = fx.sim->scaled()[0].r_eq;
  for (Slot i = 0; i < s.slots(); ++i) {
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

// LAMMPS data file: atom id = element id + 1, molecule = cell + 1, type = cell type + 1; a
// Properties section with phi, phi state and nucleus radius (fix property/atom).
void write_data(const Fixture& fx) {
  const ElementStore& s = fx.sim->engine().elements;
  std::ofstream out(fx.data);
  out.precision(17);
  out << "sempp test configuration\n\n" << s.live() << " atoms\n1 atom types\n\n";
  out << "-1e-4 1e-4 xlo xhi\n-1e-4 1e-4 ylo yhi\n-1e-4 1e-4 zlo zhi\n\nAtoms # molecular\n\n";
  for (Slot i = 0; i < s.slots(); ++i)
    out << s.id[i] + 1 << ' ' << s.cell[i] + 1 << ' ' << s.type[i] + 1 << ' ' << s.position[i].x << ' '
        << s.position[i].y << ' ' << s.position[i].z << '\n';
  out << "\nProperties\n\n";
  for (Slot i = 0; i < s.slots(); ++i)
    out << s.id[i] + 1 << ' ' << s.phi[i] << ' ' << static_cast<int>(s.phi_state[i]) << ' '
        << (s.kind[i] == ElementKind::Nucleus ? s.radius[i] : 0.0) << '\n';
}

}  // namespace

TEST(PairSem, ForcesEqualTheNativeEngine) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string dir = "lammps_pair_test";
  if (rank == 0) {
    std::filesystem::create_directories(dir);
    io::write_file_atomic(dir + "/tissue.toml", kScenario);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  Fixture fx = build(dir);
  if (rank == 0) write_data(fx);
  MPI_Barrier(MPI_COMM_WORLD);

  const char* args[] = {"sempp-lammps", "-log", "none", "-screen", "none"};
  auto* lmp = new LAMMPS_NS::LAMMPS(5, const_cast<char**>(args), MPI_COMM_WORLD);
  sempp::lammps::register_styles(lmp);
  for (const std::string& line : {std::string("units si"), std::string("atom_style molecular"), std::string("boundary f f f"),
                                  std::string("fix props all property/atom d_phi i_phistate d_radius ghost yes"),
                                  "read_data " + fx.data + " fix props NULL Properties",
                                  "pair_style sem " + fx.scenario, std::string("pair_coeff * *"), std::string("mass * 1.0"),
                                  std::string("neighbor 1e-6 bin"), std::string("run 0")})
    lmp->input->one(line);
  // Forces by atom id, summed over ranks (each atom is local on exactly one).
  const int n = static_cast<int>(lmp->atom->natoms);
  std::vector<double> mine(3 * static_cast<std::size_t>(n), 0.0), f(mine.size());
  for (int i = 0; i < lmp->atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) mine[3 * static_cast<std::size_t>(lmp->atom->tag[i] - 1) + a] = lmp->atom->f[i][a];
  MPI_Reduce(mine.data(), f.data(), 3 * n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  delete lmp;
  if (rank != 0) return;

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
