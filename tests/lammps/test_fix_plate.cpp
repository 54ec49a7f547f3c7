// fix sem/plate: the creep protocol (scenarios/creep.toml, shortened as in tests/cli/test_creep.py)
// prepared natively (growth between the plates, relaxation), then tagged, loaded and unloaded under
// LAMMPS (layers as LAMMPS regions, bottom held, top a rigid plate with the plate rule's load),
// continuing the native step count so the noise keys are the native run's: the layers, the load
// and the heights at the end of loading and of recovery equal the native run's to round-off.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/scenario_run.hpp"
#include "atom.h"
#include "fix.h"
#include "group.h"
#include "input.h"
#include "lammps.h"
#include "lammps_support.hpp"
#include "modify.h"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/rheology/plates.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

TEST(FixSemPlate, CreepUnderLammpsFollowsTheNativeCreepRun) {
  const std::vector<std::string> shorter = {
      "cell_types.cell.elements=300", "processes.creep.layer=2e-6", "processes.creep.stress=15",
      "stages.grow.duration=20",      "stages.relax.duration=10",   "stages.tag.duration=1",
      "stages.load.duration=3",       "stages.recover.duration=2",  "stages.tag.dt=1e-3",
      "stages.load.dt=1e-3",          "stages.recover.dt=1e-3",     "output.frames=false"};
  const std::string dir = scratch_dir(), scenario = dir + "/creep.toml", data = dir + "/creep.data";
  // The native run; at the end of the preparation, its state as a LAMMPS data file and its layers.
  std::uint64_t prep_steps = 0;
  std::size_t top = 0, bottom = 0;
  double native_load = 0.0, load_end = 0.0, recover_end = 0.0, h0 = 0.0;
  if (rank() == 0) {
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
