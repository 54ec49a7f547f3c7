#include "fix_sem_walls.h"

#include <mpi.h>

#include <algorithm>
#include <exception>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "property_columns.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemWalls::FixSemWalls(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4 && !(narg == 6 && std::string(arg[4]) == "stage"))
    fail("expected fix ID GROUP sem/walls FILE [stage NAME]");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    const std::vector<std::string>* listed = nullptr;
    if (narg == 6) {
      const auto st = std::find_if(sc.stages.begin(), sc.stages.end(), [&](const StageDef& s) { return s.name == arg[5]; });
      if (st == sc.stages.end()) fail(std::string("no stage \"") + arg[5] + "\" in " + arg[3]);
      if (st->walls) listed = &*st->walls;
    }
    const auto scaled = scaled_parameters(sc);
    for (const WallDef& w : sc.walls)
      if (!listed || std::find(listed->begin(), listed->end(), w.name) != listed->end())
        walls_.push_back(wall_of(w, sc, scaled));
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  energy_global_flag = 1;
}

void FixSemWalls::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/walls: ") + message); }

int FixSemWalls::setmask() { return FixConst::POST_FORCE; }

void FixSemWalls::init() {
  if (domain->dimension != dim_)
    fail("the scenario is " + std::to_string(dim_) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
}

// As at a native stage's start: an SCE behind a wall would be shot back with an enormous force.
void FixSemWalls::setup(int vflag) {
  const double* radius = nucleus_radius(atom);
  for (const Wall& w : walls_) {
    int behind = 0, all = 0;
    for (int i = 0; i < atom->nlocal; ++i)
      if ((atom->mask[i] & groupbit) && !(radius && radius[i] > 0.0) &&
          w.distance({atom->x[i][0], atom->x[i][1], atom->x[i][2]}) <= 0.0)
        ++behind;
    MPI_Allreduce(&behind, &all, 1, MPI_INT, MPI_SUM, world);
    if (all > 0) fail("walls." + w.name + ": " + std::to_string(all) + " SCEs are on the wrong side of the wall");
  }
  post_force(vflag);
}

void FixSemWalls::post_force(int) {
  const double* radius = nucleus_radius(atom);
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit) || (radius && radius[i] > 0.0)) continue;
    const Vec3 x{atom->x[i][0], atom->x[i][1], atom->x[i][2]};
    Vec3 f{};
    for (const Wall& w : walls_) f += w.force(x);
    for (int a = 0; a < dim_; ++a) atom->f[i][a] += f[a];
  }
}

double FixSemWalls::compute_scalar() {
  const double* radius = nucleus_radius(atom);
  double mine = 0.0, all = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit) || (radius && radius[i] > 0.0)) continue;
    for (const Wall& w : walls_) mine += w.energy({atom->x[i][0], atom->x[i][1], atom->x[i][2]});
  }
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

}  // namespace sempp::lammps
