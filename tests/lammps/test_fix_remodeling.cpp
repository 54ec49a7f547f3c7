// fix sem/remodeling: the circling pair (scenarios/circling_b.toml's cells, relaxed natively), the
// quiescent cell remodeling its membrane by the total density under LAMMPS with fix sem/membrane.
// The densities of the first event equal cell::count_density on the same configuration; the element
// removed is one of the lowest density among the steady membrane SCEs; on 1 and N ranks the same
// run; every event in flight has its copy and its removal.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lammps_support.hpp"
#include "sempp/cell/anatomy.hpp"
#include "sempp/sim/processes/common.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

const char* kRemodeling = R"([system]
dimension = 2
temperature = 298.0
seed = 7
[cell_types.migrating]
elements = 100
inter_strength = 0.4
[cell_types.quiescent]
elements = 100
inter_strength = 0.4
[[cells]]
type = "quiescent"
center = [0.0, 0.0]
[[cells]]
type = "migrating"
center = ["19 um", 0.0]
[[stages]]
duration = 2.0
dt = 1e-3
[processes.membrane]
interval = 0.25
[processes.remodeling]
types = ["quiescent"]
metric = "d"
where = "membrane"
ramp = 1.0
interval = 0.5
)";

// Every column of a dump's snapshot at `timestep`, by atom id.
std::map<std::uint64_t, std::map<std::string, double>> dump_rows(const std::string& text, std::uint64_t timestep) {
  std::istringstream in(text);
  std::string line;
  std::map<std::uint64_t, std::map<std::string, double>> out;
  while (std::getline(in, line)) {
    if (line != "ITEM: TIMESTEP") continue;
    std::getline(in, line);
    const bool wanted = std::stoull(line) == timestep;
    std::getline(in, line), std::getline(in, line);
    const auto n = std::stoul(line);
    for (int k = 0; k < 5; ++k) std::getline(in, line);  // box bounds (4 lines), then the columns
    std::istringstream header(line.substr(std::strlen("ITEM: ATOMS ")));
    std::vector<std::string> names;
    for (std::string w; header >> w;) names.push_back(w);
    for (std::size_t a = 0; a < n; ++a) {
      std::getline(in, line);
      if (!wanted) continue;
      std::istringstream row(line);
      std::map<std::string, double> values;
      for (const std::string& name : names) row >> values[name];
      out[static_cast<std::uint64_t>(values["id"])] = values;
    }
    if (wanted) return out;
  }
  ADD_FAILURE() << "no snapshot at step " << timestep;
  return out;
}

std::string run_remodeling(MPI_Comm comm, const Fixture& fx, int steps, const std::string& dump) {
  return run_fixes(comm, fx, 2, "s s p", 5e-7,
                   {"fix membrane all sem/membrane " + fx.scenario, "fix remodel all sem/remodeling " + fx.scenario},
                   "remodel", steps, 500, dump, " f_membrane[1] f_remodel[1] f_remodel[2]")
      .dump;
}

}  // namespace

TEST(FixSemRemodeling, DensitiesAndPicksFollowTheNativeRulesOnAnyRankCount) {
  Fixture fx = signaling_fixture("remodeling.toml", kRemodeling, true);  // relaxed natively
  const int steps = 5000;
  const std::string many = run_remodeling(MPI_COMM_WORLD, fx, steps, fx.dir + "/remodeling_np.dump");
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank() == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank() != 0) return;
  const std::string one = run_remodeling(alone, fx, steps, fx.dir + "/remodeling_1.dump");
  MPI_Comm_free(&alone);
  const double r_eq = fx.sim->scaled()[0].r_eq;
  const CellId quiescent = 0;

  // The first event (t = 0.5 s, step 501) counted the densities on the positions of step 500; the
  // dump of step 1000 shows them (the next event is at step 1001).
  const auto before = dump_rows(many, 500), after = dump_rows(many, 1000);
  const std::string at500 = fx.dir + "/remodeling_500.dump";
  {
    std::ofstream out(at500);
    std::istringstream in(many);
    std::string line;  // the snapshot of step 500 alone, for the native reader
    bool keep = false;
    while (std::getline(in, line)) {
      if (line == "ITEM: TIMESTEP") {
        std::string ts;
        std::getline(in, ts);
        keep = ts == "500";
        if (keep) out << line << "\n" << ts << "\n";
        continue;
      }
      if (keep) out << line << "\n";
    }
  }
  const auto native = from_dump(fx, at500, 500);
  Engine& e = native->engine();
  const auto radius = radius_per_type(native->scenario(), native->scaled(), 1.5, "processes.density.radius");
  cell::count_density(e.elements, e.current_neighbor_list(), e.config().box, radius);
  const ElementStore& s = e.elements;
  std::size_t compared = 0;
  double lowest = 1e300;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i) || s.cell[i] != quiescent || s.kind[i] != ElementKind::Sce) continue;
    const auto& row = after.at(s.id[i] + 1);
    EXPECT_EQ(row.at("f_remodel[1]"), s.density_int[i]) << "atom " << s.id[i] + 1;
    EXPECT_EQ(row.at("f_remodel[2]"), s.density_ext[i]) << "atom " << s.id[i] + 1;
    ++compared;
    const auto& was = before.at(s.id[i] + 1);
    if (was.at("f_membrane[1]") > 0.5 && was.at("i_phistate") == 0.0)
      lowest = std::min(lowest, static_cast<double>(s.density_int[i] + s.density_ext[i]));
  }
  EXPECT_GE(compared, 100u);
  std::size_t removing = 0, copies = 0;
  for (const auto& [id, row] : after) {
    if (row.at("i_phistate") == 2.0) {
      ++removing;
      EXPECT_EQ(row.at("f_remodel[1]") + row.at("f_remodel[2]"), lowest) << "removed atom " << id;
    }
    copies += row.at("i_phistate") == 1.0;
  }
  EXPECT_EQ(removing, 1u);
  EXPECT_EQ(copies, 1u);
  EXPECT_GT(lowest, 0.0);

  // The end: the events of the last T_p in flight (4.0 and 4.5 s); the same on 1 and N ranks.
  const auto end_many = dump_rows(many, steps), end_one = dump_rows(one, steps);
  std::size_t polymerizing = 0, depolymerizing = 0;
  for (const auto& [id, row] : end_many)
    polymerizing += row.at("i_phistate") == 1.0, depolymerizing += row.at("i_phistate") == 2.0;
  EXPECT_EQ(polymerizing, 2u);
  EXPECT_EQ(depolymerizing, 2u);
  EXPECT_EQ(end_many.size(), before.size() + depolymerizing);
  ASSERT_EQ(end_one.size(), end_many.size());
  double worst = 0.0;
  for (const auto& [id, row] : end_many) {
    const auto& other = end_one.at(id);
    EXPECT_EQ(other.at("i_phistate"), row.at("i_phistate")) << "atom " << id;
    worst = std::max(worst, std::hypot(other.at("x") - row.at("x"), other.at("y") - row.at("y")));
  }
  EXPECT_LT(worst, 1e-4 * r_eq);
  std::printf("fix sem/remodeling: densities of %zu SCEs equal the native counts; removed at d = %.0f (the lowest); "
              "1 vs N ranks %.3g r_eq after %d steps\n", compared, lowest, worst / r_eq, steps);
}
