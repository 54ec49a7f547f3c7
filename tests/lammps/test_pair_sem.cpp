// pair_style sem against the native engine, on 1 and 2 MPI ranks: the two adhering cells with a
// nucleus, elements polymerizing, depolymerizing and swollen, written as a LAMMPS data file; every
// element's force equals the native one within 1e-12 of the sum of its pair-force magnitudes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "lammps_support.hpp"
#include "sempp/potentials/pair_resolve.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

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
