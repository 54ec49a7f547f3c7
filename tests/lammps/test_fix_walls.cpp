// fix sem/walls: two cells with a nucleus between a substrate below and a plane above, each within
// its cutoff of some elements: pair plus wall forces equal the native engine's (walls on SCEs only).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "lammps_support.hpp"
#include "sempp/io/scenario_file.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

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
