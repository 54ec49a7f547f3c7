// fix sem/nucleus: two 3D cells get their nuclei under LAMMPS as the native process makes them at
// its stage's start: the same SCEs removed, the same nuclei (ids, radii, centres), and after the
// first step every element where the native run has it, on 1 and N ranks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "lammps_support.hpp"
#include "sempp/io/lammps_data.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

const std::string kNucleus = std::string(kThermal).substr(0, std::string(kThermal).find("[[stages]]")) +
                             "[[stages]]\nduration = 0.002\ndt = 1e-3\nprocesses = [\"nucleus\"]\n"
                             "[processes.nucleus]\nvolume_fraction = 0.15\nramp = 0.5\n";

}  // namespace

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
