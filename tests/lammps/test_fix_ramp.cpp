// fix sem/ramp: phi ramps (insertion from 0, swelling above 1, a ramp begun before the export,
// removals that end mid-run) advance as the native engine's, removed atoms disappear at the same
// step, and the thermal trajectory of the rest follows the native one to round-off.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "lammps_support.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

TEST(FixSemRamp, RampsAndRemovalsFollowTheNativeEngine) {
  Fixture fx = prepare("ramps.toml", kThermal, false);
  Engine& e = fx.sim->engine();
  ElementStore& s = e.elements;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (s.kind[i] == ElementKind::Nucleus) continue;
    if (i % 7 == 0) s.phi[i] = 0.0, s.start_ramp(i, PhiState::Polymerizing, 1.0, e.time(), 0.05);
    else if (i % 11 == 0) s.start_ramp(i, PhiState::Depolymerizing, 0.0, e.time() - 0.01, 0.04);  // removed at step 30
    else if (i % 13 == 0) s.start_ramp(i, PhiState::Polymerizing, 1.1, e.time(), 0.15);             // swelling
  }
  if (rank() == 0) write_data(fx);
  MPI_Barrier(MPI_COMM_WORLD);
  const int steps = 100;
  const std::string dump = fx.dir + "/ramps.dump";
  run_lammps(fx, steps, true, {"fix ramp all sem/ramp", "dump d all custom " + std::to_string(steps) + " " + dump +
                               " id mol type x y z d_phi i_phistate d_radius", "dump_modify d format float %.17g"});
  if (rank() != 0) return;
  const std::size_t before = s.live();
  e.run(steps);
  const io::LammpsSnapshot last = io::read_lammps_dump(io::read_file(dump), dump, steps);
  ASSERT_LT(s.live(), before);  // the removals happened
  ASSERT_EQ(last.atoms.size(), s.live());
  std::map<ElementId, Slot> native;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i)) native[s.id[i]] = i;
  const double r_eq = fx.sim->scaled()[0].r_eq;
  double worst = 0.0;
  std::size_t ramping = 0;
  for (const io::LammpsAtom& a : last.atoms) {
    const auto it = native.find(a.id - 1);
    ASSERT_NE(it, native.end()) << "atom " << a.id << " survives in LAMMPS only";
    const Slot i = it->second;
    worst = std::max(worst, norm(a.x - s.position[i]));
    EXPECT_EQ(a.phi, s.phi[i]) << "element " << s.id[i];
    EXPECT_EQ(a.phi_state, static_cast<int>(s.phi_state[i])) << "element " << s.id[i];
    ramping += s.phi_state[i] != PhiState::Steady;
  }
  EXPECT_GT(ramping, 10u);  // the swelling ramps are still running at step 100
  EXPECT_LT(worst, 1e-9 * r_eq);
  std::printf("fix sem/ramp, %d steps: %zu of %zu elements left, largest deviation %.3g r_eq\n", steps, s.live(), before,
              worst / r_eq);
}
