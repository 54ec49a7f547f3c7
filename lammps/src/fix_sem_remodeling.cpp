#include "fix_sem_remodeling.h"

#include <mpi.h>

#include <algorithm>
#include <exception>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "property_columns.hpp"
#include "sempp/cell/remodeling.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/neighbors/cell_grid.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/simulation.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

namespace {
constexpr int kSteady = 0;
}

FixSemRemodeling::FixSemRemodeling(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/remodeling FILE");
  if (igroup != 0) fail("use the group all (cells are molecules of any group)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    remodeling_ = remodeling_settings(sc.processes.at("remodeling"), sc);
    radius_ = radius_per_type(sc, scaled_parameters(sc), std::get<double>(sc.processes.at("density").at("radius")),
                              "processes.density.radius");
    seed_ = sc.system.seed;
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  declare_cell_fix(*this, 2);
  peratom_flag = 1;
  size_peratom_cols = 2;
  peratom_freq = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; ++i) set_arrays(i);
}

FixSemRemodeling::~FixSemRemodeling() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(counts_);
}

void FixSemRemodeling::fail(const std::string& message) {
  error->all(FLERR, std::string("fix sem/remodeling: ") + message);
}

int FixSemRemodeling::setmask() { return FixConst::POST_INTEGRATE | FixConst::PRE_EXCHANGE; }

void FixSemRemodeling::init() {
  if (const std::string why = cell_fix_problem(lmp, dim_, remodeling_.types.size()); !why.empty()) fail(why);
  membrane_ = nullptr;
  if (remodeling_.where != RemodelingSettings::Where::All) {
    const int k = modify->find_fix_by_style("sem/membrane");
    if (k < 0) fail("remodeling.where = membrane or interior needs the membrane flags: define fix sem/membrane");
    membrane_ = modify->fix[k];
  }
}

void FixSemRemodeling::setup(int) {
  const double reach = *std::max_element(radius_.begin(), radius_.end());
  if (comm->get_comm_cutoff() < reach)
    fail("the ghost cutoff " + format_double(comm->get_comm_cutoff()) + " m is shorter than R_dens, " +
         format_double(reach) + " m: set comm_modify cutoff to at least that");
  if (!started_) {
    started_ = true;
    events_.start = static_cast<double>(update->ntimestep) * update->dt;
    events_.interval = remodeling_.interval;
    max_tag_ = largest_tag(lmp);
    last_cell_ = largest_cell(lmp);
    for (const auto& [c, count] : home_cells(lmp, remodeling_.types)) cells_.insert(c);
  }
  next_event_ = next_reneighbor = events_.next_step(lmp);
}

// The densities of an event step, before any fix's pre_exchange inserts atoms (which drops the
// ghosts until the step's borders).
void FixSemRemodeling::post_integrate() {
  if (update->ntimestep != next_event_) return;
  density_ = densities();
}

void FixSemRemodeling::pre_exchange() {
  if (update->ntimestep != next_event_) return;
  remodel(static_cast<double>(update->ntimestep - 1) * update->dt);
  ++events_.done;
  next_event_ = next_reneighbor = events_.next_step(lmp);
}

// Whether local atom i belongs to a remodeling cell: of a remodeling type and present at the first
// setup (cells made later have larger ids). Every rank decides it alone: no list of cells travels.
bool FixSemRemodeling::remodels(int i) const {
  return remodeling_.types[atom->type[i] - 1] && static_cast<int>(atom->molecule[i]) - 1 <= last_cell_;
}

// The density `metric` of every local SCE of a remodeling cell (others 0): d_int and d_ext counted
// over the SCEs among local and ghost atoms, as cell::count_density counts them natively.
std::vector<double> FixSemRemodeling::densities() {
  comm->forward_comm();  // the ghosts at this step's positions (fix sem/bd moved the owners)
  const double* radius = real_column(atom, "radius");
  const int n = atom->nlocal + atom->nghost;
  std::vector<Vec3> position(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) position[i] = {atom->x[i][0], atom->x[i][1], dim_ == 2 ? 0.0 : atom->x[i][2]};
  Box open;  // ghosts carry their periodic images: the geometry is that of an open box
  open.dim = dim_;
  neighbors::CellGrid grid;
  grid.build(position, open, *std::max_element(radius_.begin(), radius_.end()),
             [&](Slot j) { return radius[j] == 0.0; });
  std::vector<double> out(static_cast<std::size_t>(atom->nlocal), 0.0);
  for (int i = 0; i < atom->nlocal; ++i) {
    set_arrays(i);
    if (radius[i] != 0.0 || !remodels(i)) continue;
    const double r = radius_[atom->type[i] - 1];
    double& same = counts_[i][0];
    double& other = counts_[i][1];
    grid.for_each_near(position[i], 1, [&](Slot j) {
      if (static_cast<int>(j) != i && norm2(position[j] - position[i]) < r * r)
        (atom->molecule[j] == atom->molecule[i] ? same : other) += 1.0;
    });
    out[i] = remodeling_density(remodeling_, same, other);
  }
  return out;
}

// Event of every remodeling cell (the native remodeling process's step).
void FixSemRemodeling::remodel(double t) {
  const std::vector<double>& d = density_;  // indices of the atoms before this step's insertions
  const double* radius = real_column(atom, "radius");
  const int* state = integer_column(atom, "phistate");
  auto takes_part = [&](int i) {
    if (i >= static_cast<int>(d.size())) return false;  // inserted at this step
    const bool membrane = membrane_ && membrane_->array_atom[i][0] > 0.5;
    return radius[i] == 0.0 && state[i] == kSteady && remodels(i) && remodels_at(remodeling_, membrane);
  };
  const auto members = gather_at_homes(lmp, takes_part, [&](int i) { return d[i]; });
  std::vector<NewAtom> copies;
  std::vector<Removal> removals;
  const auto step = static_cast<std::uint64_t>(update->ntimestep - 1);
  for (const int c : cells_) {
    const auto it = members.find(c);
    if (it == members.end() || it->second.size() < 2) continue;
    const std::vector<CellAtom>& eligible = it->second;
    std::vector<double> value;
    for (const CellAtom& a : eligible) value.push_back(a.value);
    const auto u = rng::uniforms({seed_, rng::Stream::Remodeling, step, static_cast<std::uint64_t>(c)});
    const cell::DensityPick picked = cell::density_pick(value, remodeling_.low_to_high, u[0], u[1]);
    if (picked.grow == picked.shrink) continue;
    const CellAtom &f = eligible[picked.grow], &r = eligible[picked.shrink];
    copies.push_back({c, f.type, f.mask, {f.x[0], f.x[1], f.x[2]}, 0.0, remodeling_.ramp});
    removals.push_back({r.tag, remodeling_.ramp});
  }
  moves_ += static_cast<double>(apply_coupled_events(lmp, copies, removals, t, max_tag_, "fix sem/remodeling"));
}

// [1] coupled events made, [2] remodeling cells.
double FixSemRemodeling::compute_vector(int n) {
  if (n == 0) return moves_;
  double mine = static_cast<double>(cells_.size()), all = 0.0;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixSemRemodeling::memory_usage() { return 2.0 * sizeof(double) * atom->nmax; }

void FixSemRemodeling::grow_arrays(int nmax) {
  memory->grow(counts_, nmax, 2, "sem/remodeling:counts");
  array_atom = counts_;
}

void FixSemRemodeling::copy_arrays(int i, int j, int) { counts_[j][0] = counts_[i][0], counts_[j][1] = counts_[i][1]; }

void FixSemRemodeling::set_arrays(int i) { counts_[i][0] = counts_[i][1] = 0.0; }

int FixSemRemodeling::pack_exchange(int i, double* buf) {
  buf[0] = counts_[i][0], buf[1] = counts_[i][1];
  return 2;
}

int FixSemRemodeling::unpack_exchange(int i, double* buf) {
  counts_[i][0] = buf[0], counts_[i][1] = buf[1];
  return 2;
}

}  // namespace sempp::lammps
