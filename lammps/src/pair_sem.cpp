#include "pair_sem.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <vector>

#include "atom.h"
#include "error.h"
#include "fix_sem_bd.h"
#include "fix_sem_cycle.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "property_columns.hpp"
#include "sempp/potentials/pair_resolve.hpp"
#include "sempp/forces/short_kernel.hpp"
#include "sempp/forces/simd.hpp"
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
  laws_ = std::make_unique<LawArrays>(table_);  // the laws of two steady SCEs at phi = 1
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
  // Rows of steady SCEs at phi = 1 (most pairs) go through the vectorised law (row_simd); the
  // rest, and all pairs on energy / virial steps, are resolved pair by pair.
  auto plain = [&](int i) {
    return (!phi_ || phi_[i] == 1.0) && (!phi_state_ || phi_state_[i] == 0) && (!radius_ || radius_[i] <= 0.0);
  };
  // What the loop reads of every local and ghost atom, packed in one 32-byte record.
  const int all = nlocal + atom->nghost;
  sites_.resize(static_cast<std::size_t>(all));
  for (int j = 0; j < all; ++j) {
    if (molecule[j] > std::numeric_limits<std::int32_t>::max()) fail("molecule ids above 2^31 - 1 are not supported");
    sites_[j] = {x[j][0], x[j][1], x[j][2], static_cast<std::int32_t>(molecule[j]), static_cast<std::int16_t>(type[j] - 1),
                 static_cast<std::int16_t>(plain(j) && !evflag)};
  }
  const double reach2 = reach_ * reach_;
  auto resolved = [&](int i, const PairMember& mi, int j, double dx, double dy, double dz, double r2) {
    const ResolvedPair p = resolve_pair(table_, mi, member(j));
    const double rc = pair_cutoff(p);
    if (r2 >= rc * rc) return;
    const double fpair = pair_force_over_r(p, r2);  // force on i = fpair (x_i - x_j)
    f[i][0] += fpair * dx, f[i][1] += fpair * dy, f[i][2] += fpair * dz;
    if (newton || j < nlocal) f[j][0] -= fpair * dx, f[j][1] -= fpair * dy, f[j][2] -= fpair * dz;
    if (evflag) ev_tally(i, j, nlocal, newton, eflag ? pair_energy(p, r2) : 0.0, 0.0, fpair, dx, dy, dz);
  };
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const Site& si = sites_[i];
    const PairMember mi = member(i);
    const int* jlist = list->firstneigh[i];
    const int m = list->numneigh[i];
    if (si.plain) {
      row_simd(i, jlist, m, f, nlocal, newton, [&](int j, double dx, double dy, double dz, double r2) {
        if (r2 < reach2) resolved(i, mi, j, dx, dy, dz, r2);
      });
      continue;
    }
    for (int jj = 0; jj < m; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const Site& sj = sites_[j];
      const double dx = si.x - sj.x, dy = si.y - sj.y, dz = si.z - sj.z;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 < reach2) resolved(i, mi, j, dx, dy, dz, r2);  // else in the list's skin
    }
  }
  if (vflag_fdotr) virial_fdotr_compute();
}

// Row i of a steady phi = 1 SCE, kLanes neighbours at a time with the native kernel's law and exp
// (forces/short_kernel.hpp, kUnitPhi): F/r = force_pref E (2E - alpha), E = exp(rho - rho k r^2),
// zero beyond r_c. A neighbour that is not a steady phi = 1 SCE goes to `other` (j, d, r^2).
template <class Other>
void PairSem::row_simd(int i, const int* jlist, int m, double** f, int nlocal, int newton, Other&& other) {
  using simd::vd;
  using simd::vi;
  constexpr int W = simd::kLanes;
  const LawArrays& L = *laws_;
  const Site& si = sites_[i];
  const int n = L.types;
  vd fx{}, fy{}, fz{};
  for (int k = 0; k < m; k += W) {
    int js[W];
    const double* rec[W];
    for (int l = 0; l < W; ++l) {
      js[l] = k + l < m ? jlist[k + l] & NEIGHMASK : i;  // past the row: i itself, masked below
      rec[l] = &sites_[js[l]].x;
    }
    vd xj, yj, zj, qj;
    simd::load_transposed(rec, xj, yj, zj, qj);
    const vd dx = si.x - xj, dy = si.y - yj, dz = si.z - zj;
    const vd r2 = dx * dx + dy * dy + dz * dz;
    const vi bits = (vi)qj;  // Site's molecule (bits 0-31), type (32-47), plain (48-63)
    const vi same = (bits & 0xffffffffLL) == static_cast<std::int64_t>(si.molecule);
    const vi tj = (bits >> 32) & 0xffffLL;
    const vi plain = ((bits >> 48) & 0xffffLL) != 0;
    vd rho, rho_k, pref, alpha, rc2;
    if (n == 1) {  // law 0: intra, law 1: inter
      auto pick = [&](const std::vector<double>& c) { return simd::select(same, simd::broadcast(c[0]), simd::broadcast(c[1])); };
      rho = pick(L.rho), rho_k = pick(L.rho_k), pref = pick(L.pref), alpha = pick(L.alpha), rc2 = pick(L.rc2);
    } else {
      for (int l = 0; l < W; ++l) {
        const auto law = static_cast<std::size_t>(same[l] ? si.type : n + si.type * n + tj[l]);
        rho[l] = L.rho[law], rho_k[l] = L.rho_k[law], pref[l] = L.pref[law], alpha[l] = L.alpha[law], rc2[l] = L.rc2[law];
      }
    }
    const vd e = simd::exp(rho - rho_k * r2);
    vi valid;
    for (int l = 0; l < W; ++l) valid[l] = k + l < m ? -1 : 0;
    const vi ok = valid & plain & (r2 < rc2);
    const vd fr = simd::select(ok, pref * e * (2.0 * e - alpha), vd{});
    fx += fr * dx, fy += fr * dy, fz += fr * dz;
    for (int l = 0; l < W; ++l) {
      if (!valid[l]) break;
      const int j = js[l];
      if (!plain[l]) {
        other(j, dx[l], dy[l], dz[l], r2[l]);
      } else if (ok[l] && (newton || j < nlocal)) {
        f[j][0] -= fr[l] * dx[l], f[j][1] -= fr[l] * dy[l], f[j][2] -= fr[l] * dz[l];
      }
    }
  }
  f[i][0] += simd::sum(fx), f[i][1] += simd::sum(fy), f[i][2] += simd::sum(fz);
}

}  // namespace sempp::lammps
