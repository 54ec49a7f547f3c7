#include "sempp/forces/forces.hpp"

#include <cmath>
#include <limits>

#include "sempp/potentials/pair_resolve.hpp"
#include "sempp/forces/short_kernel.hpp"

namespace sempp {

namespace {

template <int D>
Vec3 separation(const Box& box, const Vec3& a, const Vec3& b) {
  Vec3 d = a - b;
  if constexpr (D == 2) d.z = 0.0;
  return box.minimum_image(d);
}

// The one loop over the rows: out[i] = row(i) for every live SCE i, zero for the other slots, in
// parallel (each row is computed by one thread alone, so out does not depend on the thread count).
template <class T, class Row>
void for_each_sce_row(const ElementStore& s, std::vector<T>& out, Row row) {
  const std::size_t n = s.slots();
  out.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    out[i] = s.alive(i) && s.kind[i] == ElementKind::Sce ? row(i) : T{};
  }
}

// The generic sum over the short lists: out[i] = own(i) + sum over i's row of pair(i, j, d, r^2)
// with d = y_i - y_j, for every live SCE i. Each element sums its own row in list order.
template <int D, class T, class Pair, class Own>
void sum_rows(const ElementStore& s, const neighbors::VerletList& list, const Box& box, std::vector<T>& out, Pair pair,
              Own own) {
  for_each_sce_row(s, out, [&](Slot i) {
    T sum = own(i);
    const Slot* row = list.row(i);
    for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
      const Slot j = row[k];
      const Vec3 d = separation<D>(box, s.position[i], s.position[j]);
      sum += pair(i, j, d, norm2(d));
    }
    return sum;
  });
}

// The long (nucleus) pairs in list order: f(a, b, d, r^2), d = y_a - y_b.
template <int D, class F>
void for_each_long_pair(const ElementStore& s, const neighbors::VerletList& list, const Box& box, F f) {
  for (const auto& [a, b] : list.long_pairs()) {
    const Vec3 d = separation<D>(box, s.position[a], s.position[b]);
    f(a, b, d, norm2(d));
  }
}

Vec3 wall_force(const ForceField& ff, const Vec3& x) {
  Vec3 f{};
  for (const Wall& w : *ff.walls) f += w.force(x);
  return f;
}

template <int D, bool kOneType>
void short_forces_fast(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff, const Box& box,
                       std::vector<Vec3>& force, ForceWorkspace& work) {
  const std::size_t n = s.slots();
  const LawArrays laws(*ff.pairs);
  work.records.resize(n);
  KernelRecord* rec = work.records.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = s.position[i];
    rec[i] = {x.x, x.y, x.z, signed_phi(s.phi[i], s.phi_state[i])};
  }
  // Rows holding an element with q != 1 (ramping, swollen, dead: rows list dead slots) take the
  // general path; the others the path without phi (kUnitPhi). Rows are symmetric, so the rows
  // holding k are those of k's neighbours.
  std::vector<std::uint8_t>& mixed = work.mixed_row;
  mixed.assign(n, 0);
  for (Slot k = 0; k < n; ++k) {
    if (rec[k].q == 1.0) continue;
    mixed[k] = 1;
    const Slot* row = list.row(k);
    for (std::uint32_t e = 0; e < list.row_size(k); ++e) mixed[row[e]] = 1;
  }
  ShortKernelInput in{rec, &laws, {0, 0, 0}, {0, 0, 0}};
  for (int a = 0; a < D; ++a)
    if (box.periodic(a)) in.L[a] = box.length(a), in.inv_L[a] = 1.0 / box.length(a);
  for_each_sce_row(s, force, [&](Slot i) {
    const Vec3 f = mixed[i] ? short_row_force_simd<D, kOneType, false>(in, list, i)
                            : short_row_force_simd<D, kOneType, true>(in, list, i);
    return f + wall_force(ff, s.position[i]);
  });
}

template <int D>
void compute_forces_dim(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                        const Box& box, std::vector<Vec3>& force, ForceWorkspace& work, ForceKernel kernel) {
  const PairTable& pt = *ff.pairs;
  if (kernel == ForceKernel::Reference)
    sum_rows<D, Vec3>(
        s, list, box, force,
        [&](Slot i, Slot j, const Vec3& d, double r2) { return pair_force_over_r(resolve_pair(s, pt, i, j), r2) * d; },
        [&](Slot i) { return wall_force(ff, s.position[i]); });
  else if (pt.types() == 1)
    short_forces_fast<D, true>(s, list, ff, box, force, work);
  else
    short_forces_fast<D, false>(s, list, ff, box, force, work);

  // Long pairs: evaluated in parallel, added in list order.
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
  const PairTable& pt = *ff.pairs;
  std::vector<double> per_element;
  sum_rows<D, double>(
      s, list, box, per_element,
      [&](Slot i, Slot j, const Vec3&, double r2) { return j < i ? 0.0 : pair_energy(resolve_pair(s, pt, i, j), r2); },
      [&](Slot i) {
        double e = 0.0;
        for (const Wall& w : *ff.walls) e += w.energy(s.position[i]);
        return e;
      });
  double total = 0.0;
  for (double e : per_element) total += e;
  for_each_long_pair<D>(s, list, box, [&](Slot a, Slot b, const Vec3&, double r2) {
    total += pair_energy(resolve_pair(s, pt, a, b), r2);
  });
  return total;
}

template <int D>
double stable_time_step_dim(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                            const Box& box) {
  const PairTable& pt = *ff.pairs;
  // Row sums of the Gershgorin bound (1/s): kappa_ij (1/eta_i + 1/sqrt(eta_i eta_j)).
  auto term = [&](Slot i, Slot j, double r2) {
    return pair_stiffness(resolve_pair(s, pt, i, j), r2) * (1.0 / s.drag[i] + 1.0 / std::sqrt(s.drag[i] * s.drag[j]));
  };
  std::vector<double> rate;
  sum_rows<D, double>(
      s, list, box, rate, [&](Slot i, Slot j, const Vec3&, double r2) { return term(i, j, r2); },
      [&](Slot i) {
        double k = 0.0;
        for (const Wall& w : *ff.walls) k += w.stiffness(s.position[i]) / s.drag[i];
        return k;
      });
  for_each_long_pair<D>(s, list, box, [&](Slot a, Slot b, const Vec3&, double r2) {
    rate[a] += term(a, b, r2);
    rate[b] += term(b, a, r2);
  });
  double worst = 0.0;
  for (std::size_t i = 0; i < s.slots(); ++i)
    if ((s.flags[i] & (flag::kDead | flag::kFrozen)) == 0) worst = std::max(worst, rate[i]);
  return worst > 0.0 ? 2.0 / worst : std::numeric_limits<double>::infinity();
}

}  // namespace

ForceWorkspace::ForceWorkspace() = default;
ForceWorkspace::~ForceWorkspace() = default;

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
