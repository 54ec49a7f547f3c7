// fix sem/cycle: a colony grows and divides under LAMMPS. Checked: atoms are conserved (every atom
// is an initial one or one the fix inserted, ids unique), every cell has one or two nuclei, 1 and N
// ranks give the same atoms (ids, cells, phi states; positions to round-off amplified by the
// dynamics: measured 1e-14 r_eq after 250 steps, 8e-12 at 1000, 5e-9 at 2000, 1e-6 at 3000), and
// the cycle itself (phase durations keyed by cell id, daughters' ids) is the native process's: the
// same divisions and the same cells in each phase at the end.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "../support/scenario_run.hpp"
#include "lammps_support.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

const char* kColony = R"([system]
dimension = 3
temperature = 298.0
seed = 11
[cell_types.cell]
elements = 60
[[cells]]
center = ["-5 um", 0.0, 0.0]
[[cells]]
center = ["5 um", 0.0, 0.0]
[[stages]]
duration = 3.0
dt = 1e-3
processes = ["cell_cycle"]
[processes.cell_cycle]
mean = [0.3, 0.6, 0.3, 0.2]
sd = [0.05, 0.05, 0.02, 0.02]
)";

struct ColonyRun {
  std::vector<io::LammpsAtom> atoms;  // at the end, by id
  std::vector<double> vector;         // fix sem/cycle's: divisions, inserted, cells, cells per phase
};

ColonyRun run_colony(MPI_Comm comm, const Fixture& fx, int steps, const std::string& dump) {
  const FixRun r = run_fixes(comm, fx, 3, "f f f", 3e-7, {"fix cycle all sem/cycle " + fx.scenario}, "cycle", steps,
                             steps, dump);
  return {io::read_lammps_dump(r.dump, dump, static_cast<std::uint64_t>(steps)).atoms, r.vector};
}

}  // namespace

TEST(FixSemCycle, ColonyConservesAtomsOnAnyRankCountAndRunsTheNativeCycle) {
  Fixture fx;
  fx.dir = scratch_dir();
  fx.scenario = fx.dir + "/colony.toml";
  fx.data = fx.scenario + ".data";
  if (rank() == 0) io::write_file_atomic(fx.scenario, kColony);
  MPI_Barrier(MPI_COMM_WORLD);
  fx.sim = std::make_unique<Simulation>(io::load_scenario(fx.scenario).scenario);
  Engine& e = fx.sim->engine();
  const double r_eq = fx.sim->scaled()[0].r_eq;
  for (CellId c = 0; c < 2; ++c) {  // a nucleus at each cell's centre
    ElementInit nucleus;
    nucleus.position = {c == 0 ? -5e-6 : 5e-6, 0.0, 0.0};
    nucleus.cell = c;
    nucleus.kind = ElementKind::Nucleus;
    nucleus.radius = 1.5 * r_eq;
    nucleus.drag = fx.sim->scenario().types[0].nucleus_drag * fx.sim->scaled()[0].eta;
    e.add_element(nucleus);
  }
  const std::size_t initial = e.elements.live();
  if (rank() == 0) io::write_file_atomic(fx.data, io::lammps_data(e, "colony", 3e-5));
  MPI_Barrier(MPI_COMM_WORLD);
  const int steps = 3000;
  const ColonyRun many = run_colony(MPI_COMM_WORLD, fx, steps, fx.dir + "/colony_np.dump");
  MPI_Comm alone;  // rank 0 by itself
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const ColonyRun one = run_colony(alone, fx, steps, fx.dir + "/colony_1.dump");
  MPI_Comm_free(&alone);

  // Conservation: the initial atoms plus the inserted ones, ids unique; one cell per division.
  const auto divisions = static_cast<std::size_t>(many.vector.at(0)), inserted = static_cast<std::size_t>(many.vector.at(1));
  EXPECT_GE(divisions, 2u);
  EXPECT_EQ(many.atoms.size(), initial + inserted);
  std::map<std::uint64_t, std::vector<const io::LammpsAtom*>> cells;
  for (std::size_t k = 0; k < many.atoms.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(many.atoms[k - 1].id, many.atoms[k].id);
    }
    cells[many.atoms[k].mol].push_back(&many.atoms[k]);
  }
  EXPECT_EQ(cells.size(), 2 + divisions);
  std::size_t smallest = SIZE_MAX, largest = 0;
  for (const auto& [mol, members] : cells) {
    const auto nuclei = std::count_if(members.begin(), members.end(), [](const io::LammpsAtom* a) { return a->radius > 0.0; });
    EXPECT_GE(nuclei, 1) << "cell " << mol - 1;
    EXPECT_LE(nuclei, 2) << "cell " << mol - 1;
    smallest = std::min(smallest, members.size() - nuclei), largest = std::max(largest, members.size() - nuclei);
  }
  EXPECT_GE(smallest, 15u);   // no daughter is a sliver of its mother (60-120 SCEs before division)
  EXPECT_LE(largest, 125u);

  // The same atoms on 1 and on N ranks.
  ASSERT_EQ(one.atoms.size(), many.atoms.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < one.atoms.size(); ++k) {
    ASSERT_EQ(one.atoms[k].id, many.atoms[k].id);
    EXPECT_EQ(one.atoms[k].mol, many.atoms[k].mol) << "atom " << one.atoms[k].id;
    EXPECT_EQ(one.atoms[k].phi_state, many.atoms[k].phi_state) << "atom " << one.atoms[k].id;
    worst = std::max(worst, norm(one.atoms[k].x - many.atoms[k].x));
  }
  EXPECT_LT(worst, 1e-4 * r_eq);  // a missing or misplaced force would be of order r_eq
  EXPECT_EQ(one.vector, many.vector);

  // The native process from the same state: the same cycle.
  struct Quiet : RunObserver {} quiet;
  fx.sim->run(quiet);
  const Observation o = fx.sim->observe();
  auto value = [&](const std::string& name) { return test_support::value_of(o, name); };
  EXPECT_EQ(value("divisions"), many.vector.at(0));
  const auto& phases = std::get<std::vector<std::string>>(fx.sim->scenario().processes.at("cell_cycle").at("phases"));
  for (std::size_t k = 0; k < phases.size(); ++k)
    EXPECT_EQ(value("phase_" + phases[k]), many.vector.at(3 + k)) << "phase " << phases[k];
  std::printf("fix sem/cycle, %d steps: %zu divisions, %zu atoms inserted, %zu cells of %zu-%zu SCEs; 1 vs N ranks "
              "%.3g r_eq; native: %.0f divisions, %zu elements\n",
              steps, divisions, inserted, cells.size(), smallest, largest, worst / r_eq, value("divisions"),
              fx.sim->engine().elements.live());
}
