#include "pair_sem.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "atom.h"
#include "error.h"
#include "property_columns.hpp"
#include "fix_sem_bd.h"
#include "fix_sem_cycle.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "sempp/forces/pair_resolve.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/neighbors/verlet_list.hpp"
#include "sempp/sim/simulation.hpp"

namespace sempp::lammps {

using namespace LAMMPS_NS;

PairSem::PairSem(LAMMPS* host) : Pair(host) {
  single_enable = 0;
  restartinfo = 0;
  one_coeff = 1;
}

PairSem::~PairSem() {
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairSem::fail(const std::string& message) { error->all(FLERR, std::string("pair_style sem: ") + message); }

void PairSem::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) setflag[i][j] = 0;
}

void PairSem::settings(int narg, char** arg) {
  if (narg != 1) fail("expected one argument, the sempp scenario file (pair_style sem FILE)");
  scenario_path_ = arg[0];
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const io::LoadedScenario loaded = io::load_scenario(scenario_path_);
    table_ = pair_table(loaded.scenario, scaled_parameters(loaded.scenario), true, true);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void PairSem::coeff(int narg, char** arg) {
  if (narg != 2 || std::string(arg[0]) != "*" || std::string(arg[1]) != "*")
    fail("use pair_coeff * * (the laws come from the scenario file)");
  if (!allocated) allocate();
  if (atom->ntypes > table_.types())
    fail("the data has " + std::to_string(atom->ntypes) + " atom types, the scenario " + scenario_path_ + " " +
         std::to_string(table_.types()) + " cell types");
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) setflag[i][j] = 1;
}

void PairSem::bind_columns() {
  phi_ = real_column(atom, "phi");
  phi_state_ = integer_column(atom, "phistate");
  radius_ = nucleus_radius(atom);
}

void PairSem::init_style() {
  if (!atom->molecule_flag) fail("needs molecule ids (the cell of each element): use an atom style with molecules");
  bind_columns();
  const double* ramp_to = real_column(atom, "ramp_to");
  // The range of the farthest-reaching pair present: phi above 1 (swelling, with the native lists'
  // cap; a ramp's target included, fix sem/ramp; the swelling of fix sem/cycle) and the largest
  // nucleus extend it.
  double swelling = 1.0;
  for (int k = 0; k < modify->nfix; ++k)
    if (const auto* cycle = dynamic_cast<const FixSemCycle*>(modify->fix[k])) swelling = std::max(swelling, cycle->swelling());
  double local[2] = {neighbors::phi_cap(swelling), 0.0};  // max phi cap, max nucleus radius
  for (int i = 0; i < atom->nlocal; ++i) {
    if (phi_) local[0] = std::max(local[0], neighbors::phi_cap(phi_[i]));
    if (phi_state_ && ramp_to && phi_state_[i] != 0) local[0] = std::max(local[0], neighbors::phi_cap(ramp_to[i]));
    if (radius_) local[1] = std::max(local[1], radius_[i]);
  }
  double global[2] = {1.0, 0.0};
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_MAX, world);
  reach_ = 0.0;
  for (int a = 0; a < table_.types(); ++a)
    for (int b = 0; b < table_.types(); ++b)
      for (const bool same : {true, false}) {
        const potentials::MorseLaw& law = table_.law(same, a, b);
        // phi^2 for two swollen elements; a nucleus pair reaches R_a + R_b - r_eq further.
        const double pair_phi = global[0] * global[0];
        reach_ = std::max({reach_, potentials::cutoff_radius(law, pair_phi),
                           2.0 * global[1] - law.r_eq + potentials::cutoff_radius(law, pair_phi)});
      }
  Pair::init_style();  // the default half list
}

double PairSem::init_one(int, int) { return reach_; }

void PairSem::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  bind_columns();
  double** x = atom->x;
  double** f = atom->f;
  const int* type = atom->type;
  const tagint* molecule = atom->molecule;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  auto member = [&](int i) {
    PairMember m;
    m.cell = static_cast<std::uint64_t>(molecule[i]);
    m.type = type[i] - 1;
    m.phi = phi_ ? phi_[i] : 1.0;
    m.phi_state = phi_state_ ? static_cast<PhiState>(phi_state_[i]) : PhiState::Steady;
    m.radius = radius_ ? radius_[i] : 0.0;
    m.kind = m.radius > 0.0 ? ElementKind::Nucleus : ElementKind::Sce;
    return m;
  };
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const PairMember mi = member(i);
    const int* jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      const ResolvedPair p = resolve_pair(table_, mi, member(j));
      const double rc = pair_cutoff(p);
      if (r2 >= rc * rc) continue;
      const double fpair = pair_force_over_r(p, r2);  // force on i = fpair (x_i - x_j)
      f[i][0] += fpair * dx, f[i][1] += fpair * dy, f[i][2] += fpair * dz;
      if (newton || j < nlocal) f[j][0] -= fpair * dx, f[j][1] -= fpair * dy, f[j][2] -= fpair * dz;
      if (evflag) ev_tally(i, j, nlocal, newton, eflag ? pair_energy(p, r2) : 0.0, 0.0, fpair, dx, dy, dz);
    }
  }
  if (vflag_fdotr) virial_fdotr_compute();
}

}  // namespace sempp::lammps
