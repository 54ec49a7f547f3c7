// fix sem/bd: 2000 thermal Brownian steps of the two adhering cells with a nucleus follow the
// native trajectory (same noise keys) to round-off, which also makes the 1- and 2-rank
// trajectories equal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "lammps_support.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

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
