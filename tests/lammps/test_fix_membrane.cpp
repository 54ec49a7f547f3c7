// fix sem/membrane: the flags and normals of the native detection (Sec. 2.2.4) in 3D (with a
// nucleus) and in 2D, at the run's start and, after thermal steps, at the last step divisible by
// the interval; on 1 and 2 ranks (ghost atoms across the subdomains).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "lammps_support.hpp"
#include "modify.h"
#include "sempp/cell/anatomy.hpp"
#include "sempp/sim/processes/anatomy.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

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

}  // namespace

TEST(FixSemMembrane, FlagsAndNormalsEqualTheNativeDetection) {
  expect_native_membrane("membrane3d.toml", kThermal + "[processes.membrane]\ninterval = 0.005\n", 3);
  expect_native_membrane("membrane2d.toml", kMembrane2d, 2);
}
