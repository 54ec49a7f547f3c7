#include "fix_sem_growth.h"

#include <mpi.h>

#include <algorithm>
#include <exception>
#include <vector>

#include "atom.h"
#include "error.h"
#include "exchange.hpp"
#include "sempp/cell/growth.hpp"
#include "sempp/io/scenario_file.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemGrowth::FixSemGrowth(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/growth FILE");
  if (igroup != 0) fail("use the group all (cells are molecules of any group)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    const auto table = sc.processes.find("growth");  // absent when FILE sets none of its keys
    growth_ = growth_settings(table != sc.processes.end() ? table->second : ProcessConfig{}, sc);
    for (const CellTypeDef& t : sc.types) target_.push_back(growth_.target_of(t));
    seed_ = sc.system.seed;
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (growth_.duration <= 0.0) fail("processes.growth.duration: expected > 0 s (or a stage of FILE running growth)");
  declare_cell_fix(*this, 2);
}

void FixSemGrowth::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/growth: ") + message); }

int FixSemGrowth::setmask() { return FixConst::PRE_EXCHANGE; }

void FixSemGrowth::init() {
  if (const std::string why = cell_fix_problem(lmp, dim_, target_.size()); !why.empty()) fail(why);
}

// The first run: the homes learn their growing cells; N_max sets the interval.
void FixSemGrowth::setup(int) {
  if (!started_) {
    started_ = true;
    max_tag_ = largest_tag(lmp);
    std::uint32_t n_max = 1, all_max = 1;
    for (const auto& [c, count] : home_cells(lmp, std::vector<bool>(target_.size(), true))) {
      const std::uint32_t target = target_.at(count.type);
      if (count.atoms >= target) continue;
      growing_[c] = target;
      n_max = std::max(n_max, target);
    }
    MPI_Allreduce(&n_max, &all_max, 1, MPI_UINT32_T, MPI_MAX, world);
    events_.start = static_cast<double>(update->ntimestep) * update->dt;
    events_.interval = growth_.duration / all_max;
    ramp_ = growth_.ramp.value_or(events_.interval);
  }
  schedule_next_event();
}

void FixSemGrowth::schedule_next_event() {
  int mine = growing_.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  next_event_ = next_reneighbor = any ? events_.next_step(lmp) : -1;
}

void FixSemGrowth::pre_exchange() {
  if (update->ntimestep != next_event_) return;
  grow(static_cast<double>(update->ntimestep - 1) * update->dt);
  ++events_.done;
  schedule_next_event();
}

// Event of every growing cell (the native growth process's step).
void FixSemGrowth::grow(double t) {
  std::vector<int> here;
  for (const auto& [c, target] : growing_) here.push_back(c);
  std::vector<int> cells = gather_to_all(world, here);
  std::sort(cells.begin(), cells.end());
  const auto members = gather_at_homes(lmp, cells);
  std::vector<NewAtom> copies;
  const auto step = static_cast<std::uint64_t>(update->ntimestep - 1);
  for (auto it = growing_.begin(); it != growing_.end();) {
    const auto [c, target] = *it;
    const auto m = members.find(c);
    std::vector<const CellAtom*> sces;
    if (m != members.end())
      for (const CellAtom& a : m->second)
        if (a.radius <= 0.0) sces.push_back(&a);
    const std::size_t atoms = m == members.end() ? 0 : m->second.size();
    if (atoms >= target || sces.empty()) {  // grown (or gone)
      it = growing_.erase(it);
      continue;
    }
    const CellAtom& parent = *sces[cell::growth_pick(seed_, step, static_cast<std::uint64_t>(c), sces.size())];
    copies.push_back({c, parent.type, parent.mask, {parent.x[0], parent.x[1], parent.x[2]}, 0.0, ramp_});
    if (atoms + 1 >= target) it = growing_.erase(it);
    else ++it;
  }
  auto all = gather_to_all(world, copies);
  std::stable_sort(all.begin(), all.end(), [](const NewAtom& a, const NewAtom& b) { return a.cell < b.cell; });
  insert_atoms(lmp, all, t, max_tag_, "fix sem/growth");
  inserted_ += static_cast<double>(all.size());
}

// [1] atoms inserted, [2] cells still growing.
double FixSemGrowth::compute_vector(int n) {
  if (n == 0) return inserted_;
  double mine = static_cast<double>(growing_.size()), all = 0.0;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

}  // namespace sempp::lammps
