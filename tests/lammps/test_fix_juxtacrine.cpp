// fix sem/juxtacrine: the native signaling of (1) 64 one-element cells held on the periodic lattice
// of juxtacrine_single.toml with 5 % noise, (2) 16 cells of 10 elements equilibrated natively and
// held, their membrane from fix sem/membrane, membrane-fraction weights, no noise, (3) the same cells
// moving (fix sem/bd; weights recomputed as they move): every cell's a, f, b after the run equal the
// native process's, on 1 and 2 ranks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "fix_sem_juxtacrine.h"
#include "input.h"
#include "lammps.h"
#include "lammps_support.hpp"
#include "modify.h"
#include "sempp/io/files.hpp"
#include "sempp/io/scenario_file.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

const char* kSignalLattice = R"([system]
dimension = 2
boundary = ["periodic", "periodic"]
box_lo = ["-10 um", "-8.660254037844386 um"]
box_hi = ["150 um", "129.9038105676658 um"]
seed = 3
[cell_types.cell]
radius = "10 um"
elements = 1
[[lattices]]
type = "cell"
kind = "hexagonal"
count = [8, 8]
spacing = "20 um"
shape = "element"
[[stages]]
name = "signal"
duration = "300 min"
dt = "0.1 min"
mechanics = false
processes = ["juxtacrine"]
[processes.juxtacrine]
initial_noise = 0.05
dt = "0.1 min"
)";

const char* kSignalTissue = R"([system]
dimension = 2
boundary = ["periodic", "periodic"]
box_lo = ["-9.525 um", "-8.248891971046778 um"]
box_hi = ["66.675 um", "57.742243797327446 um"]
temperature = 298.0
seed = 2
[cell_types.cell]
radius = "10 um"
elements = 10
[[lattices]]
type = "cell"
kind = "hexagonal"
count = [4, 4]
spacing = "19.05 um"
shape = "ball"
element_jitter = 1.0
[[stages]]
name = "equilibrate"
duration = 1.0
dt = 1e-3
processes = ["membrane"]
[processes.membrane]
interval = 0.5
[processes.juxtacrine]
normalisation = "membrane"
dt = "0.1 min"
)";
const char* kSignalStage = R"(
[[stages]]
name = "signal"
duration = "200 min"
dt = "0.1 min"
mechanics = false
processes = ["juxtacrine"]
)";

// The species of every cell after `steps` steps under LAMMPS, on rank 0: held steps of 0.1 min, or
// with `moving` thermal Brownian steps of 1 ms counted from `start` (the native step count).
std::vector<signaling::Species> juxtacrine_by_lammps(const Fixture& fx, int steps, bool membrane, bool moving = false,
                                                     long start = 0) {
  auto* lmp = open_lammps(MPI_COMM_WORLD);
  std::vector<std::string> script = read_commands(fx.data, fx.scenario, 2, "p p p");
  script.insert(script.end(), {"neighbor 5e-7 bin", "neigh_modify every 1 delay 0 check yes"});
  if (moving)
    script.insert(script.end(), {"fix bd all sem/bd " + fx.scenario, "timestep 1e-3",
                                 "reset_timestep " + std::to_string(start)});
  else
    script.push_back("timestep 6.0");
  if (membrane) script.push_back("fix membrane all sem/membrane " + fx.scenario);
  script.push_back("fix signal all sem/juxtacrine " + fx.scenario);
  script.push_back("run " + std::to_string(steps));
  for (const std::string& line : script) lmp->input->one(line);
  const auto* fix = dynamic_cast<sempp::lammps::FixSemJuxtacrine*>(lmp->modify->fix[lmp->modify->find_fix("signal")]);
  std::vector<signaling::Species> out = fix ? fix->species() : std::vector<signaling::Species>{};
  delete lmp;
  return out;
}

void expect_species_equal(const std::vector<signaling::Species>& lammps, const std::vector<signaling::Species>& native,
                          const char* what) {
  ASSERT_EQ(lammps.size(), native.size()) << what;
  double worst = 0.0, spread = 0.0;
  for (std::size_t c = 0; c < native.size(); ++c)
    for (std::size_t k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(lammps[c][k] - native[c][k]) / native[c][k]);
      spread = std::max(spread, std::abs(native[c][k] - native[0][k]) / native[0][k]);
    }
  EXPECT_GT(spread, 0.01) << what;  // the cells differ: a pattern is forming
  EXPECT_LT(worst, 1e-9) << what;
  std::printf("fix sem/juxtacrine, %s: %zu cells, largest relative difference from the native run %.2g (cells differ "
              "by up to %.0f %%)\n", what, native.size(), worst, 100.0 * spread);
}

std::vector<signaling::Species> native_species(const Simulation& sim) {
  std::vector<signaling::Species> x;
  for (const Cell& c : sim.engine().cells.rows) x.push_back(c.signal);
  return x;
}

}  // namespace

TEST(FixSemJuxtacrine, HeldTissueSignalsAsTheNativeProcess) {
  {  // one-element lattice: the process's own run of the scenario
    Fixture fx = signaling_fixture("signal_lattice.toml", kSignalLattice, false);
    const auto lammps = juxtacrine_by_lammps(fx, 3000, false);
    struct None : RunObserver {} none;
    fx.sim->run(none);
    if (rank() == 0) expect_species_equal(lammps, native_species(*fx.sim), "64 one-element cells, 300 min");
  }
  {  // many-element cells: equilibrated natively, then held; the native run goes on in a signal stage
    Fixture fx = signaling_fixture("signal_tissue.toml", kSignalTissue, true);
    const auto lammps = juxtacrine_by_lammps(fx, 2000, true);
    const std::string full = fx.scenario + ".full.toml";  // the same scenario with its signal stage
    if (rank() == 0) io::write_file_atomic(full, std::string(kSignalTissue) + kSignalStage);
    MPI_Barrier(MPI_COMM_WORLD);
    Simulation both(io::load_scenario(full).scenario);
    struct None : RunObserver {} none;
    both.run(none);
    if (rank() == 0) expect_species_equal(lammps, native_species(both), "16 cells of 10 elements, 200 min");
  }
  {  // the same cells moving (thermal steps, membrane every 0.5 s), signaling 600x faster: 2 s = 20 min
    const std::string text = std::string(kSignalTissue) + "time_scale = 600.0\n";
    Fixture fx = signaling_fixture("signal_moving.toml", text, true);
    const auto lammps = juxtacrine_by_lammps(fx, 2000, true, true, 1000);  // after the 1000 steps of equilibration
    const std::string full = fx.scenario + ".full.toml";
    if (rank() == 0)
      io::write_file_atomic(full, text + "[[stages]]\nname = \"signal\"\nduration = 2.0\ndt = 1e-3\n"
                                         "processes = [\"membrane\", \"juxtacrine\"]\n");
    MPI_Barrier(MPI_COMM_WORLD);
    Simulation both(io::load_scenario(full).scenario);
    struct None : RunObserver {} none;
    both.run(none);
    if (rank() == 0) expect_species_equal(lammps, native_species(both), "16 moving cells of 10 elements, 20 min");
  }
}
