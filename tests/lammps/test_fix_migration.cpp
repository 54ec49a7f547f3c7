// fix sem/migration: a cell relaxed natively with its polarity (2D: from the shape, as
// scenarios/migration_2d.toml; 3D: imposed in the plane with rotational noise, on a substrate, as
// migration_3d.toml) migrates 10 s under LAMMPS (20 events). On 1 and N ranks: the same events,
// atoms and phi states, positions equal to round-off; every event in flight has its copy and its
// removal, the element count is kept; the centroid moves as the events predict.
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
#include "lammps_support.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

const char* kMigration2d = R"([system]
dimension = 2
temperature = 298.0
seed = 3
[cell_types.cell]
elements = 100
[[cells]]
center = [0.0, 0.0]
[[stages]]
duration = 2.0
dt = 1e-3
processes = ["polarity"]
[processes.polarity]
interval = 0.1
[processes.migration]
ramp = 1.0
interval = 0.5
)";
const char* kMigration3d = R"([system]
dimension = 3
temperature = 298.0
seed = 5
[cell_types.cell]
elements = 200
[walls.substrate]
axis = "z"
position = "-10.5 um"
side = "above"
epsilon = 0.28
sigma = 0.58
[[cells]]
center = [0.0, 0.0, 0.0]
[[stages]]
duration = 3.0
dt = 1e-3
[processes.polarity]
mode = "imposed"
direction = [1.0, 1.0, 0.0]
rotational_diffusion = 1e-3
in_plane = true
[processes.migration]
ramp = 1.0
interval = 0.25
)";

// The native continuation: migration for the 10 s LAMMPS runs.
const char* kMigrateStage = R"(
[[stages]]
name = "migrate"
duration = 10.0
dt = 1e-3
processes = ["polarity", "migration"]
)";

struct MigrationRun {
  std::vector<io::LammpsAtom> start, end;  // by id
  std::vector<double> vector;              // fix sem/migration's
};

MigrationRun run_migration(MPI_Comm comm, const Fixture& fx, int dim, int steps, const std::string& dump) {
  std::vector<std::string> fixes{"fix migrate all sem/migration " + fx.scenario};
  if (dim == 3) fixes.push_back("fix walls all sem/walls " + fx.scenario);
  const FixRun r = run_fixes(comm, fx, dim, dim == 2 ? "s s p" : "s s s", 5e-7, fixes, "migrate", steps, steps, dump);
  return {io::read_lammps_dump(r.dump, dump, 0).atoms,
          io::read_lammps_dump(r.dump, dump, static_cast<std::uint64_t>(steps)).atoms, r.vector};
}

Vec3 sce_centroid(const std::vector<io::LammpsAtom>& atoms) {
  Vec3 sum{};
  double n = 0.0;
  for (const auto& a : atoms)
    if (a.radius <= 0.0) sum += a.x, n += 1.0;
  return (1.0 / n) * sum;
}

void expect_migration(const std::string& name, const char* text, int dim) {
  Fixture fx = signaling_fixture(name, text, true);  // relaxed natively
  const double r_eq = fx.sim->scaled()[0].r_eq;
  const int steps = 10000;
  const MigrationRun many = run_migration(MPI_COMM_WORLD, fx, dim, steps, fx.dir + "/" + name + "_np.dump");
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const MigrationRun one = run_migration(alone, fx, dim, steps, fx.dir + "/" + name + "_1.dump");
  MPI_Comm_free(&alone);

  // Event k at t = k interval < 10 s copied a front SCE and began removing a rear one; those of the
  // last T_p = 1 s are in flight at the end (the run's last step is at t = 9.999 s).
  const double interval = dim == 2 ? 0.5 : 0.25;
  const auto events = static_cast<std::size_t>(std::llround(10.0 / interval)) - 1;
  const auto in_flight = static_cast<std::size_t>(std::llround(1.0 / interval));
  EXPECT_EQ(many.vector.at(0), static_cast<double>(events)) << name;
  EXPECT_EQ(many.vector.at(1), 1.0) << name;
  const std::size_t initial = many.start.size();
  std::size_t polymerizing = 0, depolymerizing = 0;
  for (const auto& a : many.end) polymerizing += a.phi_state == 1, depolymerizing += a.phi_state == 2;
  EXPECT_EQ(polymerizing, in_flight) << name;
  EXPECT_EQ(depolymerizing, in_flight) << name;
  EXPECT_EQ(many.end.size(), initial + depolymerizing) << name;  // the element count is kept
  EXPECT_EQ(many.end.back().id, many.start.back().id + events) << name;  // one new id per event

  // The centroid of the SCEs moves as the events predict, sum (y_front - y_rear) / N: the measured
  // share of the prediction (in 3D the substrate holds the cell back: natively about 0.85 after
  // 10 s) and the predicted displacement are the native process's from the same relaxed state,
  // which picks other elements (slot order) with the same rules: to within 0.1 and 25 %.
  const Vec3 moved = sce_centroid(many.end) - sce_centroid(many.start);
  const double predicted = many.vector.at(4);
  Simulation native(io::resolve_scenario(io::parse_toml(std::string(text) + kMigrateStage, name), name).scenario);
  struct Quiet : RunObserver {} quiet;
  native.run(quiet);
  const Observation o = native.observe();
  const double native_net = test_support::cell_column(o, "net_displacement").at(0);
  const double native_predicted = test_support::cell_column(o, "predicted_displacement").at(0);
  EXPECT_GT(predicted, 0.3 * r_eq) << name;
  EXPECT_NEAR(norm(moved) / predicted, native_net / native_predicted, 0.1) << name;
  EXPECT_NEAR(predicted, native_predicted, 0.25 * native_predicted) << name;
  if (dim == 3) {
    EXPECT_GT(dot(moved, Vec3{1.0, 1.0, 0.0}) / (std::sqrt(2.0) * norm(moved)), 0.9) << name;  // the imposed direction
    for (const auto& a : many.end) EXPECT_GT(a.x.z, -10.5e-6) << name << " atom " << a.id;  // above the substrate
  }

  // The same run on 1 and N ranks.
  ASSERT_EQ(one.end.size(), many.end.size()) << name;
  double worst = 0.0;
  for (std::size_t k = 0; k < one.end.size(); ++k) {
    ASSERT_EQ(one.end[k].id, many.end[k].id) << name;
    EXPECT_EQ(one.end[k].phi_state, many.end[k].phi_state) << name << " atom " << one.end[k].id;
    worst = std::max(worst, norm(one.end[k].x - many.end[k].x));
  }
  EXPECT_LT(worst, 1e-4 * r_eq) << name;  // round-off grown by copies starting on their parents; a wrong
                                           // pick or force would be of order r_eq
  EXPECT_EQ(one.vector.at(0), many.vector.at(0)) << name;
  std::printf("fix sem/migration, %s: %.0f events in %d steps, centroid moved %.3g r_eq (predicted %.3g; native %.3g, "
              "predicted %.3g), path %.3g; 1 vs N ranks %.3g r_eq\n", name.c_str(), many.vector.at(0), steps,
              norm(moved) / r_eq, predicted / r_eq, native_net / r_eq, native_predicted / r_eq, many.vector.at(3) / r_eq,
              worst / r_eq);
}

}  // namespace

TEST(FixSemMigration, SameEventsOnAnyRankCountAndTheCentroidMovesAsPredicted) {
  expect_migration("migration_2d.toml", kMigration2d, 2);
  expect_migration("migration_3d.toml", kMigration3d, 3);
}
