#include "sempp/forces/forces.hpp"

#include <cmath>
#include <limits>

#include "sempp/forces/pair_resolve.hpp"
#include "sempp/forces/short_kernel.hpp"

namespace sempp {

namespace {

template <int D>
Vec3 separation(const Box& box, const Vec3& a, const Vec3& b) {
  Vec3 d = a - b;
  if constexpr (D == 2) d.z = 0.0;
  return box.minimum_image(d);
}

// Sum of SCE-SCE pair forces on element i from its short row (F_p1 / F_p2, Eqs. 12, 14).
template <int D>
Vec3 short_row_force(const ElementStore& s, const neighbors::VerletList& list, const PairTable& pt, const Box& box,
                     Slot i) {
  const Vec3 xi = s.position[i];
  const CellId ci = s.cell[i];
  const int ti = s.type[i];
  const double phi_i = s.phi[i];
  const bool depol_i = s.phi_state[i] == PhiState::Depolymerizing;
  const Slot* row = list.row(i);
  const std::uint32_t m = list.row_size(i);
  Vec3 f{};
  for (std::uint32_t k = 0; k < m; ++k) {
    const Slot j = row[k];
    const Vec3 d = separation<D>(box, xi, s.position[j]);
    const potentials::MorseLaw& law = pt.law(ci == s.cell[j], ti, s.type[j]);
    const bool depol = depol_i || s.phi_state[j] == PhiState::Depolymerizing;
    f += potentials::sem_force_over_r(law, norm2(d), phi_i * s.phi[j], depol) * d;
  }
  return f;
}

template <int D, bool kOneType>
void short_forces_simd(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                       const Box& box, std::vector<Vec3>& force, ForceWorkspace& work) {
  const std::size_t n = s.slots();
  const LawArrays laws(*ff.pairs);
  work.signed_phi.resize(n);
  work.inv_phi2.resize(n);
  double* phi = work.signed_phi.data();
  double* inv_phi2 = work.inv_phi2.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    phi[i] = signed_phi(s.phi[i], s.phi_state[i]);
    inv_phi2[i] = 1.0 / (s.phi[i] * s.phi[i]);
  }
  ShortKernelInput in{s.position.data(), phi, inv_phi2, &laws, {0, 0, 0}, {0, 0, 0}};
  for (int a = 0; a < D; ++a)
    if (box.periodic(a)) in.L[a] = box.length(a), in.inv_L[a] = 1.0 / box.length(a);
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if (!s.alive(i) || s.kind[i] != ElementKind::Sce) {
      force[i] = Vec3{};
      continue;
    }
    Vec3 f = short_row_force_simd<D, kOneType>(in, list, i);
    for (const Wall& w : *ff.walls) f += w.force(s.position[i]);
    force[i] = f;
  }
}

template <int D>
void short_forces_reference(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                            const Box& box, std::vector<Vec3>& force) {
  const std::size_t n = s.slots();
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if (!s.alive(i) || s.kind[i] != ElementKind::Sce) {
      force[i] = Vec3{};
      continue;
    }
    Vec3 f = short_row_force<D>(s, list, *ff.pairs, box, i);
    for (const Wall& w : *ff.walls) f += w.force(s.position[i]);
    force[i] = f;
  }
}

template <int D>
void compute_forces_dim(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                        const Box& box, std::vector<Vec3>& force, ForceWorkspace& work, ForceKernel kernel) {
  force.resize(s.slots());  // every slot is written below
  const PairTable& pt = *ff.pairs;
  if (kernel == ForceKernel::Reference)
    short_forces_reference<D>(s, list, ff, box, force);
  else if (pt.types() == 1)
    short_forces_simd<D, true>(s, list, ff, box, force, work);
  else
    short_forces_simd<D, false>(s, list, ff, box, force, work);
  const auto& pairs = list.long_pairs();
  if (pairs.empty()) return;
  std::vector<Vec3>& pair_force = work.pair_force;
  pair_force.resize(pairs.size());
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [a, b] = pairs[k];
    const Vec3 d = separation<D>(box, s.position[a], s.position[b]);
    pair_force[k] = pair_force_over_r(resolve_pair(s, pt, a, b), norm2(d)) * d;
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    force[pairs[k].first] += pair_force[k];
    force[pairs[k].second] -= pair_force[k];
  }
}

template <int D>
double potential_energy_dim(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                            const Box& box) {
  const std::size_t n = s.slots();
  const PairTable& pt = *ff.pairs;
  std::vector<double> per_element(n, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if (!s.alive(i) || s.kind[i] != ElementKind::Sce) continue;
    double e = 0.0;
    const Slot* row = list.row(i);
    for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
      const Slot j = row[k];
      if (j < i) continue;  // each pair once
      const Vec3 d = separation<D>(box, s.position[i], s.position[j]);
      e += pair_energy(resolve_pair(s, pt, i, j), norm2(d));
    }
    for (const Wall& w : *ff.walls) e += w.energy(s.position[i]);
    per_element[ii] = e;
  }
  double total = 0.0;
  for (double e : per_element) total += e;
  for (const auto& [a, b] : list.long_pairs())
    total += pair_energy(resolve_pair(s, pt, a, b), norm2(separation<D>(box, s.position[a], s.position[b])));
  return total;
}

template <int D>
double stable_time_step_dim(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                            const Box& box) {
  const std::size_t n = s.slots();
  const PairTable& pt = *ff.pairs;
  std::vector<double> rate(n, 0.0);  // row sums of the Gershgorin bound (1/s)
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if (!s.alive(i) || s.kind[i] != ElementKind::Sce) continue;
    double sum = 0.0;
    const Slot* row = list.row(i);
    for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
      const Slot j = row[k];
      const double kappa = pair_stiffness(resolve_pair(s, pt, i, j), norm2(separation<D>(box, s.position[i], s.position[j])));
      sum += kappa * (1.0 / s.drag[i] + 1.0 / std::sqrt(s.drag[i] * s.drag[j]));
    }
    for (const Wall& w : *ff.walls) sum += w.stiffness(s.position[i]) / s.drag[i];
    rate[ii] = sum;
  }
  for (const auto& [a, b] : list.long_pairs()) {
    const double kappa = pair_stiffness(resolve_pair(s, pt, a, b), norm2(separation<D>(box, s.position[a], s.position[b])));
    const double cross = 1.0 / std::sqrt(s.drag[a] * s.drag[b]);
    rate[a] += kappa * (1.0 / s.drag[a] + cross);
    rate[b] += kappa * (1.0 / s.drag[b] + cross);
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if ((s.flags[i] & (flag::kDead | flag::kFrozen)) == 0) worst = std::max(worst, rate[i]);
  return worst > 0.0 ? 2.0 / worst : std::numeric_limits<double>::infinity();
}

}  // namespace

void compute_forces(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff, const Box& box,
                    std::vector<Vec3>& force, ForceWorkspace& work, ForceKernel kernel) {
  if (box.dim == 2)
    compute_forces_dim<2>(s, list, ff, box, force, work, kernel);
  else
    compute_forces_dim<3>(s, list, ff, box, force, work, kernel);
}

void compute_forces(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff, const Box& box,
                    std::vector<Vec3>& force, ForceKernel kernel) {
  ForceWorkspace work;
  compute_forces(s, list, ff, box, force, work, kernel);
}

double potential_energy(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                        const Box& box) {
  return box.dim == 2 ? potential_energy_dim<2>(s, list, ff, box) : potential_energy_dim<3>(s, list, ff, box);
}

double stable_time_step(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                        const Box& box) {
  return box.dim == 2 ? stable_time_step_dim<2>(s, list, ff, box) : stable_time_step_dim<3>(s, list, ff, box);
}

}  // namespace sempp
