#include "fix_sem_bd.h"

#include <exception>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

FixSemBd::FixSemBd(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 4 && narg != 6) fail("expected fix ID GROUP sem/bd FILE [seed S]");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    std::vector<potentials::ScaledParams> scaled;
    const EngineConfig cfg = engine_config(sc, scaled);
    noise_ = cfg.noise;
    seed_ = cfg.seed;
    dim_ = sc.system.dimension;
    sce_drag_ = cfg.sce_drag;
    for (std::size_t t = 0; t < sc.types.size(); ++t) nucleus_drag_.push_back(sc.types[t].nucleus_drag * scaled[t].eta);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (narg == 6) {
    if (std::string(arg[4]) != "seed") fail(std::string("unknown keyword \"") + arg[4] + "\" (expected seed)");
    try {
      seed_ = std::stoull(arg[5]);
    } catch (const std::exception&) {
      fail(std::string("seed: expected a non-negative integer, got \"") + arg[5] + "\"");
    }
  }
}

void FixSemBd::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/bd: ") + message); }

int FixSemBd::setmask() { return FixConst::FINAL_INTEGRATE; }

void FixSemBd::init() {
  if (domain->dimension != dim_)
    fail("the scenario is " + std::to_string(dim_) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
  if (atom->ntypes > static_cast<int>(sce_drag_.size()))
    fail(std::to_string(atom->ntypes) + " atom types, but the scenario has " + std::to_string(sce_drag_.size()) + " cell types");
  int flag = 0, cols = 0;
  const int irad = atom->find_custom("radius", flag, cols);
  radius_ = irad >= 0 && flag == 1 && cols == 0 ? atom->dvector[irad] : nullptr;
}

// After the forces at t: y(t + dt) = y(t) + (dt / eta) F + sqrt(2 D dt) xi. LAMMPS counts the
// step being taken from 1; the native engine from 0.
void FixSemBd::final_integrate() {
  const StepInfo info{seed_, static_cast<std::uint64_t>(update->ntimestep - 1), update->dt};
  double** x = atom->x;
  double** f = atom->f;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int t = atom->type[i] - 1;
    const bool nucleus = radius_ && radius_[i] > 0.0;
    const Vec3 dx = brownian_displacement({f[i][0], f[i][1], f[i][2]}, nucleus ? nucleus_drag_[t] : sce_drag_[t],
                                          sce_drag_[t], static_cast<ElementId>(atom->tag[i] - 1), dim_, noise_, info);
    for (int a = 0; a < 3; ++a) x[i][a] += dx[a];
  }
}

}  // namespace sempp::lammps
