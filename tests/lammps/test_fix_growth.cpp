// fix sem/growth: two 2D cells grown from one element each (as scenarios/quickstart.toml) under
// LAMMPS: every cell reaches its N, ids unique, the same on 1 and N ranks; each cell one connected
// cluster of the native grown cell's size.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "lammps_support.hpp"
#include "sempp/io/lammps_data.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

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

}  // namespace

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
