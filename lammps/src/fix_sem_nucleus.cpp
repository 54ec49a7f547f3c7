#include "fix_sem_nucleus.h"

#include <mpi.h>

#include <algorithm>
#include <exception>

#include "atom.h"
#include "cell_homes.hpp"
#include "error.h"
#include "exchange.hpp"
#include "sempp/cell/anatomy.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemNucleus::FixSemNucleus(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/nucleus FILE");
  if (igroup != 0) fail("use the group all (cells are molecules of any group)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    settings_ = nucleus_settings(sc.processes.at("nucleus"));  // defaults where FILE has no table
    for (const auto& p : scaled_parameters(sc)) r_eq_.push_back(p.r_eq);
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  force_reneighbor = 1;
  next_reneighbor = -1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
}

void FixSemNucleus::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/nucleus: ") + message); }

int FixSemNucleus::setmask() { return FixConst::PRE_EXCHANGE; }

void FixSemNucleus::init() {
  if (const std::string why = cell_fix_problem(lmp, dim_, r_eq_.size()); !why.empty()) fail(why);
}

// The first run's first step makes the nuclei (as the native process at its stage's start).
void FixSemNucleus::setup(int) {
  if (done_) return;
  max_tag_ = largest_tag(lmp);
  at_ = next_reneighbor = update->ntimestep + 1;
}

void FixSemNucleus::pre_exchange() {
  if (done_ || update->ntimestep != at_) return;
  done_ = true;
  make_nuclei(static_cast<double>(update->ntimestep - 1) * update->dt);
}

void FixSemNucleus::make_nuclei(double t) {
  std::vector<int> here;
  for (const auto& [c, count] : home_cells(lmp, std::vector<bool>(r_eq_.size(), true)))
    if (count.atoms == count.sces && count.sces >= 2) here.push_back(c);  // no nucleus yet
  std::vector<int> cells = gather_to_all(world, here);
  std::sort(cells.begin(), cells.end());
  const auto members = gather_at_homes(lmp, cells);
  Box open;  // unwrapped coordinates: no minimum images
  open.dim = dim_;
  std::vector<NewAtom> nuclei;
  std::vector<Removal> removals;
  for (const int c : here) {
    const std::vector<CellAtom>& atoms = members.at(c);
    std::vector<Vec3> positions;
    for (const CellAtom& a : atoms) positions.push_back({a.x[0], a.x[1], a.x[2]});
    const CellAtom& first = atoms.front();
    const cell::NucleusPlan plan = cell::plan_nucleus(positions, open, settings_.volume_fraction, settings_.radius,
                                                        r_eq_[first.type - 1]);
    for (const std::size_t k : plan.removed) removals.push_back({atoms[k].tag, 0.0});
    nuclei.push_back({c, first.type, first.mask, {plan.centre.x, plan.centre.y, plan.centre.z}, plan.radius, settings_.ramp});
  }
  made_ = static_cast<double>(apply_coupled_events(lmp, nuclei, removals, t, max_tag_, "fix sem/nucleus"));
}

}  // namespace sempp::lammps
