#pragma once
// Nucleus element force (Milde et al. 2014, Eq. 15): the SCE law shifted outwards by n_sft.
//
//   F_nuc(r, phi) = F_p1(n(r), phi),   n(r) = max(r - n_sft, phi r_min),   n_sft = R_nuc - r_eq
//
// so the equilibrium moves from r_eq to R_nuc and the force saturates at F_p1(phi r_min) for
// r < n_sft + phi r_min (r_min < r_eq). The paper saturates at r_min whatever phi; then for
// phi < r_min / r_eq the saturated force is attractive (the zero of F_p1 sits at ~phi r_eq < r_min)
// and a nucleus fading in pulls its neighbours, and two nuclei in mitosis, together. Scaling the
// saturation with phi, as the zero of F_p1 scales, keeps it repulsive (docs/model.md). Range: n < r_c max(1, phi), i.e. r < n_sft + 2.5 r_eq max(1, phi).
// Energy: V_p1(n(r)) - V_p1(n_c), continued linearly (constant force) inside the saturation radius.
// Between two nuclei of radii R_a, R_b, n_sft = R_a + R_b - r_eq (contact at R_a + R_b); see
// docs/model.md. F/r uses max(r, 1e-9 r_eq) so that a pair at r = 0 gets a zero force vector.
#include <algorithm>
#include <cmath>

#include "sempp/potentials/sem_pair.hpp"

namespace sempp::potentials {

struct NucleusShift {
  double shift = 0.0;  // n_sft (m)
  double r_min = 0.5;  // saturation distance r_min (m), 0 < r_min < r_eq
};

inline double nucleus_range(const MorseLaw& law, const NucleusShift& ns, double phi) {
  return ns.shift + cutoff_radius(law, phi);
}

// Force along the pair axis (N), positive = repulsive; zero beyond the range.
// Saturation distance phi r_min (m).
inline double saturation(const NucleusShift& ns, double phi) { return phi * ns.r_min; }

inline double nucleus_force(const MorseLaw& law, const NucleusShift& ns, double r, double phi) {
  const double n = std::max(r - ns.shift, saturation(ns, phi));
  const double nc = cutoff_radius(law, phi);
  return n < nc ? n * sem_force_over_r_uncut(law, n * n, phi, false) : 0.0;
}

// F/r (N/m) for r^2.
inline double nucleus_force_over_r(const MorseLaw& law, const NucleusShift& ns, double r2, double phi) {
  const double r = std::sqrt(r2);
  return nucleus_force(law, ns, r, phi) / std::max(r, 1e-9 * law.r_eq);
}

// Stiffness max(|dF/dr|, |F/r|) (N/m); dF/dr = 0 where the force is saturated.
inline double nucleus_stiffness(const MorseLaw& law, const NucleusShift& ns, double r2, double phi) {
  const double r = std::sqrt(r2);
  const double n = r - ns.shift;
  if (n >= cutoff_radius(law, phi) || phi <= 0.0) return 0.0;
  const double transverse = std::abs(nucleus_force_over_r(law, ns, r2, phi));
  if (n < saturation(ns, phi)) return transverse;
  return std::max(std::abs(sem_force_slope_uncut(law, n * n, phi, false)), transverse);
}

// V(r) - V(range) (J).
inline double nucleus_energy(const MorseLaw& law, const NucleusShift& ns, double r, double phi) {
  const double nc = cutoff_radius(law, phi);
  const double n = r - ns.shift;
  if (n >= nc) return 0.0;
  const double v_cut = sem_energy_uncut(law, nc * nc, phi, false);
  const double sat = saturation(ns, phi);
  if (n >= sat) return sem_energy_uncut(law, n * n, phi, false) - v_cut;
  const double f_sat = sat * sem_force_over_r_uncut(law, sat * sat, phi, false);
  return sem_energy_uncut(law, sat * sat, phi, false) - v_cut + f_sat * (sat - n);
}

}  // namespace sempp::potentials
