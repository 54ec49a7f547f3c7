#include "fix_sem_bd.h"

#include <exception>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "sempp/io/scenario_file.hpp"
#include "property_columns.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemBd::FixSemBd(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4 && narg != 6) fail("expected fix ID GROUP sem/bd FILE [seed S]");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    dynamics_ = std::make_unique<ScenarioDynamics>(io::load_scenario(arg[3]).scenario);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (narg == 6) {
    if (std::string(arg[4]) != "seed") fail(std::string("unknown keyword \"") + arg[4] + "\" (expected seed)");
    try {
      dynamics_->seed = std::stoull(arg[5]);
    } catch (const std::exception&) {
      fail(std::string("seed: expected a non-negative integer, got \"") + arg[5] + "\"");
    }
  }
}

void FixSemBd::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/bd: ") + message); }

int FixSemBd::setmask() { return FixConst::FINAL_INTEGRATE; }

void FixSemBd::init() {
  if (domain->dimension != dynamics_->dim)
    fail("the scenario is " + std::to_string(dynamics_->dim) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
  if (atom->ntypes > static_cast<int>(dynamics_->sce_drag.size()))
    fail(std::to_string(atom->ntypes) + " atom types, but the scenario has " + std::to_string(dynamics_->sce_drag.size()) +
         " cell types");
}

// After the forces at t: y(t + dt) = y(t) + (dt / eta) F + sqrt(2 D dt) xi. LAMMPS counts the
// step being taken from 1; the native engine from 0.
void FixSemBd::final_integrate() {
  const StepInfo info{dynamics_->seed, static_cast<std::uint64_t>(update->ntimestep - 1), update->dt};
  double** x = atom->x;
  double** f = atom->f;
  const double* radius = nucleus_radius(atom);
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    const Vec3 dx = dynamics_->displacement({f[i][0], f[i][1], f[i][2]}, atom->type[i] - 1, radius && radius[i] > 0.0,
                                            atom->tag[i], info);
    for (int a = 0; a < 3; ++a) x[i][a] += dx[a];
  }
}

}  // namespace sempp::lammps
