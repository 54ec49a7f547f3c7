#include "fix_sem_membrane.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "sempp/core/error.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/neighbors/cell_grid.hpp"
#include "sempp/sim/processes/anatomy.hpp"
#include "sempp/sim/simulation.hpp"
#include "property_columns.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemMembrane::FixSemMembrane(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/membrane FILE");
  if (igroup != 0) fail("use the group all (a membrane is found among every atom of a cell)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    const ProcessConfig& c = sc.processes.at("membrane");  // defaults where FILE has no table
    params_ = membrane_params(c, sc, scaled_parameters(sc));
    interval_ = std::get<double>(c.at("interval"));
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  peratom_flag = 1;
  size_peratom_cols = 4;
  peratom_freq = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; ++i) std::fill(flags_[i], flags_[i] + 4, 0.0);
}

FixSemMembrane::~FixSemMembrane() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(flags_);
}

void FixSemMembrane::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/membrane: ") + message); }

int FixSemMembrane::setmask() { return FixConst::END_OF_STEP; }

void FixSemMembrane::init() {
  if (domain->dimension != dim_)
    fail("the scenario is " + std::to_string(dim_) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
  if (!atom->molecule_flag) fail("needs molecule ids (atom_style molecular): a cell is a molecule");
  if (atom->ntypes > static_cast<int>(params_.radius.size()))
    fail(std::to_string(atom->ntypes) + " atom types, but the scenario has " + std::to_string(params_.radius.size()) +
         " cell types");
  // As the native process: every max(1, round(interval / dt)) steps, every step for interval 0.
  nevery = interval_ <= 0.0 ? 1 : static_cast<int>(std::max(1.0, std::round(interval_ / update->dt)));
}

void FixSemMembrane::setup(int) { detect(); }

void FixSemMembrane::end_of_step() {
  comm->forward_comm();  // the ghosts at this step's positions (fix sem/bd moved the owners)
  detect();
}

void FixSemMembrane::detect() {
  auto column = [&](const char* name) {
    double* found = real_column(atom, name);
    if (!found)
      fail(std::string("needs the per-atom value d_") + name + " with ghosts (fix property/atom d_phi i_phistate " +
           "d_radius ... ghost yes; see lammps/README.md)");
    return found;
  };
  const double* phi = column("phi");
  const double* radius = column("radius");
  const int n = atom->nlocal + atom->nghost;
  double** x = atom->x;
  std::vector<Vec3> position(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) position[i] = {x[i][0], x[i][1], dim_ == 2 ? 0.0 : x[i][2]};

  // Nuclei by cell (molecule - 1), every image among the local and ghost atoms; the ball radius.
  std::map<int, std::vector<int>> nuclei;
  double ball = 0.0, reach = 0.0;
  for (int i = 0; i < n; ++i)
    if (radius[i] > 0.0 && phi[i] > 0.0) {
      nuclei[static_cast<int>(atom->molecule[i]) - 1].push_back(i);
      ball = std::max(ball, cell::nucleus_ball_radius(phi[i], radius[i], params_.r_eq[atom->type[i] - 1]));
    }
  for (int t = 0; t < atom->ntypes; ++t) reach = std::max(reach, cell::membrane_reach(params_, t, dim_));
  double needed = reach + ball, all_needed = 0.0;
  MPI_Allreduce(&needed, &all_needed, 1, MPI_DOUBLE, MPI_MAX, world);
  if (comm->get_comm_cutoff() < all_needed)
    fail("the ghost cutoff " + format_double(comm->get_comm_cutoff()) + " m is shorter than the membrane " +
         "neighbourhood plus a nucleus ball, " + format_double(all_needed) + " m: set comm_modify cutoff to at least that");

  // Ghosts carry their periodic images: the geometry is that of an open box.
  Box open;
  open.dim = dim_;
  neighbors::CellGrid grid;
  grid.build(position, open, reach, [&](Slot j) { return radius[j] == 0.0; });
  std::vector<cell::NeighbourOffset> near;
  std::vector<cell::NucleusBall> own;
  int here = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    std::fill(flags_[i], flags_[i] + 4, 0.0);
    if (radius[i] > 0.0) continue;  // a nucleus is not membrane
    const int type = atom->type[i] - 1;
    const tagint molecule = atom->molecule[i];
    const double r = cell::membrane_reach(params_, type, dim_);
    near.clear(), own.clear();
    grid.for_each_near(position[i], 1, [&](Slot j) {
      const Vec3 d = position[j] - position[i];
      const double r2 = norm2(d);
      if (static_cast<int>(j) != i && r2 < r * r) near.push_back({d, r2, atom->molecule[j] == molecule});
    });
    if (const auto it = nuclei.find(static_cast<int>(molecule) - 1); it != nuclei.end()) {
      std::map<tagint, cell::NucleusBall> nearest;  // the nearest image of each nucleus
      for (int j : it->second) {
        const Vec3 d = position[j] - position[i];
        auto [k, fresh] = nearest.try_emplace(atom->tag[j], cell::NucleusBall{d, 0.0});
        if (fresh || norm2(d) < norm2(k->second.d))
          k->second = {d, cell::nucleus_ball_radius(phi[j], radius[j], params_.r_eq[atom->type[j] - 1])};
      }
      for (const auto& [tag, b] : nearest) own.push_back(b);
    }
    const cell::MembraneVerdict v = cell::classify_membrane(dim_, type, near, own, params_);
    flags_[i][0] = v.membrane ? 1.0 : 0.0;
    flags_[i][1] = v.normal.x, flags_[i][2] = v.normal.y, flags_[i][3] = v.normal.z;
    here += v.membrane ? 1 : 0;
  }
  int all = 0;
  MPI_Allreduce(&here, &all, 1, MPI_INT, MPI_SUM, world);
  membrane_ = all;
  array_atom = flags_;
}

double FixSemMembrane::compute_scalar() { return membrane_; }

double FixSemMembrane::memory_usage() { return 4.0 * sizeof(double) * atom->nmax; }

void FixSemMembrane::grow_arrays(int nmax) {
  memory->grow(flags_, nmax, 4, "sem/membrane:flags");
  array_atom = flags_;
}

void FixSemMembrane::copy_arrays(int i, int j, int) { std::copy(flags_[i], flags_[i] + 4, flags_[j]); }

int FixSemMembrane::pack_exchange(int i, double* buf) {
  std::copy(flags_[i], flags_[i] + 4, buf);
  return 4;
}

int FixSemMembrane::unpack_exchange(int i, double* buf) {
  std::copy(buf, buf + 4, flags_[i]);
  return 4;
}

}  // namespace sempp::lammps
