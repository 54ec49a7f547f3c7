#include "fix_sem_nucleus.h"

#include <mpi.h>

#include <algorithm>
#include <exception>

#include "atom.h"
#include "cell_homes.hpp"
#include "domain.h"
#include "error.h"
#include "exchange.hpp"
#include "modify.h"
#include "property_columns.hpp"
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
    const ProcessConfig& c = sc.processes.at("nucleus");  // defaults where FILE has no table
    fraction_ = config_number(c, "volume_fraction", 0.1);
    ramp_ = config_number(c, "ramp", 100.0);
    radius_ = config_number(c, "radius", 0.0);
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
  if (domain->dimension != dim_)
    fail("the scenario is " + std::to_string(dim_) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
  if (!atom->molecule_flag) fail("needs molecule ids (atom_style molecular): a cell is a molecule");
  if (atom->ntypes > static_cast<int>(r_eq_.size()))
    fail(std::to_string(atom->ntypes) + " atom types, but the scenario has " + std::to_string(r_eq_.size()) +
         " cell types");
  if (modify->find_fix_by_style("sem/ramp") < 0) fail("needs fix sem/ramp (it runs the phi ramps this fix starts)");
  for (const char* name : {"phi", "radius", "ramp_from", "ramp_to", "ramp_start", "ramp_duration"})
    if (!real_column(atom, name))
      fail(std::string("needs the per-atom value d_") + name +
           " (fix property/atom d_phi i_phistate d_radius d_ramp_from d_ramp_to d_ramp_start d_ramp_duration; "
           "see lammps/README.md)");
  if (!integer_column(atom, "phistate")) fail("needs the per-atom value i_phistate (fix property/atom)");
}

// The first run's first step makes the nuclei (as the native process at its stage's start).
void FixSemNucleus::setup(int) {
  if (done_) return;
  std::int64_t tag = 0;
  for (int i = 0; i < atom->nlocal; ++i) tag = std::max<std::int64_t>(tag, atom->tag[i]);
  MPI_Allreduce(&tag, &max_tag_, 1, MPI_INT64_T, MPI_MAX, world);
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
    const cell::NucleusPlan plan = cell::plan_nucleus(positions, open, fraction_, radius_, r_eq_[first.type - 1]);
    for (const std::size_t k : plan.removed) removals.push_back({atoms[k].tag, 0.0});
    nuclei.push_back({c, first.type, first.mask, {plan.centre.x, plan.centre.y, plan.centre.z}, plan.radius, ramp_});
  }
  made_ = static_cast<double>(apply_coupled_events(lmp, nuclei, removals, t, max_tag_, "fix sem/nucleus"));
}

}  // namespace sempp::lammps
