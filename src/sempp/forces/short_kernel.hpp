#pragma once
// Vectorised sum of the SCE-SCE forces (F_p1 / F_p2, Eqs. 12-14) over one short-list row: the
// same law as sem_pair.hpp, evaluated kLanes neighbours at a time without branches.
//   E = exp(rho - rho k r^2 / phi^2),  F/r = force_pref E (2E - a),  a = alpha + 8 (1 - phi) dep,
//   zero unless r^2 < r_c^2 max(1, phi^2) and phi > 0.
// The minimum image is d - L round(d / L) with L = 0 on open axes.
#include <cmath>
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/potentials/pair_table.hpp"
#include "sempp/forces/simd.hpp"
#include "sempp/neighbors/verlet_list.hpp"

namespace sempp {

// Per-law coefficients as flat arrays indexed like PairTable's laws (intra t, inter n + a n + b).
struct LawArrays {
  std::vector<double> rho, rho_k, pref, alpha, rc2;
  int types = 1;

  explicit LawArrays(const PairTable& pt) : types(pt.types()) {
    const int n = pt.types();
    auto add = [&](const potentials::MorseLaw& law) {
      rho.push_back(law.rho);
      rho_k.push_back(law.rho * law.k);
      pref.push_back(law.force_pref);
      alpha.push_back(law.alpha);
      rc2.push_back(law.r_cut * law.r_cut);
    };
    for (int t = 0; t < n; ++t) add(pt.intra(t));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) add(pt.inter(a, b));
  }
};

// Per-element data the kernel gathers for every neighbour, in one 32-byte record: position and
// phi, with the depolymerizing flag in phi's sign bit (-0.0 included).
struct alignas(32) KernelRecord {
  double x, y, z, q;
};

inline double signed_phi(double phi, PhiState state) { return state == PhiState::Depolymerizing ? -phi : phi; }

struct ShortKernelInput {
  const KernelRecord* rec;
  const LawArrays* laws;
  double L[3], inv_L[3];  // periodic lengths, 0 on open axes
};

// kUnitPhi: i and every element in its row have phi = 1 and polymerize (q = 1): the same values
// without the division by phi^2 and the phi terms (x / 1 = x, 8 (1 - 1) = 0 exactly).
template <int D, bool kOneType, bool kUnitPhi>
Vec3 short_row_force_simd(const ShortKernelInput& in, const neighbors::VerletList& list, Slot i) {
  using simd::vd;
  using simd::vi;
  constexpr int W = simd::kLanes;
  const KernelRecord ri = in.rec[i];
  const double phi_i = std::abs(ri.q), dep_i = std::signbit(ri.q) ? 1.0 : 0.0;
  const LawArrays& L = *in.laws;
  const Slot* row = list.row(i);
  const std::uint8_t* law_row = list.law_row(i);
  const std::uint32_t m = list.row_size(i);
  vd fx{}, fy{}, fz{};
  for (std::uint32_t k = 0; k < m; k += W) {  // past m: padding with i itself (zero separation)
    vd xj, yj, zj, qj;
    vi law;
    const double* rec[W];
    for (int l = 0; l < W; ++l) {
      rec[l] = &in.rec[row[k + l]].x;
      law[l] = law_row[k + l];
    }
    simd::load_transposed(rec, xj, yj, zj, qj);
    vd rho, rho_k, pref, alpha, rc2;
    if constexpr (kOneType) {  // law 0: intra, law 1: inter
      const vi intra = law == 0;
      rho = simd::select(intra, simd::broadcast(L.rho[0]), simd::broadcast(L.rho[1]));
      rho_k = simd::select(intra, simd::broadcast(L.rho_k[0]), simd::broadcast(L.rho_k[1]));
      pref = simd::select(intra, simd::broadcast(L.pref[0]), simd::broadcast(L.pref[1]));
      alpha = simd::select(intra, simd::broadcast(L.alpha[0]), simd::broadcast(L.alpha[1]));
      rc2 = simd::select(intra, simd::broadcast(L.rc2[0]), simd::broadcast(L.rc2[1]));
    } else {
      for (int l = 0; l < W; ++l) {
        const auto li = static_cast<std::size_t>(law[l]);
        rho[l] = L.rho[li], rho_k[l] = L.rho_k[li], pref[l] = L.pref[li], alpha[l] = L.alpha[li], rc2[l] = L.rc2[li];
      }
    }
    vd dx = ri.x - xj, dy = ri.y - yj, dz = ri.z - zj;
    dx -= in.L[0] * simd::round_nearest(dx * in.inv_L[0]);
    dy -= in.L[1] * simd::round_nearest(dy * in.inv_L[1]);
    if constexpr (D == 3) dz -= in.L[2] * simd::round_nearest(dz * in.inv_L[2]);
    else dz = vd{};
    const vd r2 = dx * dx + dy * dy + dz * dz;
    const vi qbits = (vi)qj;  // bit cast (GCC vector extension)
    const vi dep_j = qbits < 0;  // sign bit
    const vi abs_bits = qbits & 0x7fffffffffffffffLL;
    const vd phi = phi_i * (vd)abs_bits;
    const vd dep = simd::select(dep_j, simd::broadcast(1.0), simd::broadcast(dep_i));
    vd e, a;
    vi ok;
    if constexpr (kUnitPhi) {
      e = simd::exp(rho - rho_k * r2), a = alpha, ok = r2 < rc2;
    } else {
      e = simd::exp(rho - rho_k * r2 / (phi * phi));  // phi = 0: inf or nan, masked below
      a = alpha + dep * (8.0 * (1.0 - phi));
      ok = (r2 < rc2 * simd::max(simd::broadcast(1.0), phi * phi)) & (phi > 0.0);
    }
    const vd fr = pref * e * (2.0 * e - a);
    const vd f = simd::select(ok, fr, vd{});
    fx += f * dx, fy += f * dy, fz += f * dz;
  }
  return {simd::sum(fx), simd::sum(fy), D == 3 ? simd::sum(fz) : 0.0};
}

}  // namespace sempp
