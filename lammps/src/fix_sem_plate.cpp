#include "fix_sem_plate.h"

#include <mpi.h>

#include <array>
#include <exception>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "exchange.hpp"
#include "fix_sem_bd.h"
#include "modify.h"
#include "property_columns.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemPlate::FixSemPlate(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4 && narg != 6) fail("expected fix ID GROUP sem/plate FILE [stress S]");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    dynamics_ = std::make_unique<ScenarioDynamics>(sc);
    settings_ = creep_settings(sc.processes.at("creep"), sc.system.dimension);  // defaults where FILE has no table
    r_eq_ = scaled_parameters(sc).front().r_eq;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (narg == 6) {
    if (std::string(arg[4]) != "stress") fail(std::string("unknown keyword \"") + arg[4] + "\" (expected stress)");
    try {
      std::size_t used = 0;
      stress_ = std::stod(arg[5], &used);
      if (used != std::string(arg[5]).size() || !(stress_ >= 0.0)) throw std::invalid_argument("stress");
    } catch (const std::exception&) {
      fail(std::string("stress: expected a number >= 0 (Pa), got \"") + arg[5] + "\"");
    }
  }
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 0;
}

void FixSemPlate::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/plate: ") + message); }

int FixSemPlate::setmask() { return FixConst::FINAL_INTEGRATE; }

void FixSemPlate::init() {
  if (domain->dimension != dynamics_->dim)
    fail("the scenario is " + std::to_string(dynamics_->dim) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
  int twice = 0, any = 0;
  for (int k = 0; k < modify->nfix; ++k)
    if (dynamic_cast<FixSemBd*>(modify->fix[k]))
      for (int i = 0; i < atom->nlocal; ++i)
        twice += (atom->mask[i] & groupbit) && (atom->mask[i] & modify->fix[k]->groupbit);
  MPI_Allreduce(&twice, &any, 1, MPI_INT, MPI_SUM, world);
  if (any > 0) fail(std::to_string(any) + " atoms of its group are also moved by a fix sem/bd: give that fix a group without them");
}

// At the start of each run: the projected area of the plate and the load per atom.
void FixSemPlate::setup(int) {
  const int u = (settings_.axis + 1) % 3, v = (settings_.axis + 2) % 3;
  std::vector<std::array<double, 2>> mine;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) mine.push_back({atom->x[i][u], atom->x[i][v]});
  const auto all = gather_to_all(world, mine);
  if (all.empty()) fail("its group has no atoms");
  area_ = rheology::convex_hull_area(all);
  atoms_ = static_cast<double>(all.size());
  load_ = rheology::load_per_element(settings_.rule, stress_, area_, all.size(), r_eq_, settings_.force);
}

// The mean over the plate of y += (dt / eta)(F + load) + sqrt(2 D dt) xi, applied to every atom.
void FixSemPlate::final_integrate() {
  const StepInfo info{dynamics_->seed, static_cast<std::uint64_t>(update->ntimestep - 1), update->dt};
  const double* radius = nucleus_radius(atom);
  double local[4] = {0.0, 0.0, 0.0, 0.0}, sum[4];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    Vec3 f{atom->f[i][0], atom->f[i][1], atom->f[i][2]};
    f[settings_.axis] += load_;
    const Vec3 dx = dynamics_->displacement(f, atom->type[i] - 1, radius && radius[i] > 0.0, atom->tag[i], info);
    for (int a = 0; a < 3; ++a) local[a] += dx[a];
    local[3] += 1.0;
  }
  MPI_Allreduce(local, sum, 4, MPI_DOUBLE, MPI_SUM, world);
  if (sum[3] == 0.0) return;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit)
      for (int a = 0; a < 3; ++a) atom->x[i][a] += sum[a] / sum[3];
}

double FixSemPlate::compute_vector(int n) {
  switch (n) {
    case 0: return load_;
    case 1: return area_;
    case 2: return atoms_;
    default: return rheology::implied_stress(load_, static_cast<std::size_t>(atoms_), area_);
  }
}

}  // namespace sempp::lammps
