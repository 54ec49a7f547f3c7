#pragma once
// SEM++ pair law between two subcellular elements (Milde et al. 2014, Eqs. 7-9, 11-14).
//
//   r~(r)    = s r,   s = sqrt(1 + ln(2/alpha)/rho)                         Eq. 9 (corrected)
//   E(r,phi) = exp(rho (1 - r~^2/(phi r_eq)^2)),   E(r, 0) = 0                    Eq. 13
//   F(r,phi) = 2 r~ rho u0 / r_eq^2 (2 E^2 - a E)      positive = repulsive       Eqs. 8, 12, 14
//              a = alpha             for F_m and F_p1 (F_p1 = F_m at phi = 1)
//              a = alpha + 8(1-phi)  for F_p2 (a depolymerizing member)
//   V(r,phi) = (u0 phi^2 / s)(E^2 - a E),  so that F = -dV/dr exactly.
//
// phi is the pair factor phi_i phi_j >= 0. The cutoff is r_c = 2.5 r_eq max(1, phi), measured in
// r: F = 0 beyond it and V is continued as the constant V(r_c), reported as V(r) - V(r_c).
// Deviations from the printed text (docs/model.md): Eq. 9 printed with the opposite sign of the
// logarithm (F(r_eq) = 0 only for alpha = 2); the energy carries 1/s, since Eq. 8 is not the
// derivative of Eq. 7 for alpha != 2 and the force defines the model.
//
// Units: u0 in J, lengths in m; F/r in N/m, V in J. Any consistent unit system works.
#include <algorithm>
#include <cmath>

namespace sempp::potentials {

struct MorseParams {
  double u0 = 1.0;      // well depth u_0 (J)
  double r_eq = 1.0;    // equilibrium distance (m)
  double rho = 2.0;     // scaling factor rho (dimensionless)
  double alpha = 2.0;   // shifting parameter alpha, in (0, 2 e^rho)
  double cutoff = 2.5;  // r_c / r_eq
};

// Constants of one pair class, derived once (and validated) from MorseParams.
struct MorseLaw {
  double rho = 2.0, alpha = 2.0;
  double s = 1.0;            // Eq. 9 scaling factor
  double k = 1.0;            // s^2 / r_eq^2, so r~^2 / r_eq^2 = k r^2   (1/m^2)
  double force_pref = 1.0;   // 2 s rho u0 / r_eq^2                        (N/m)
  double energy_pref = 1.0;  // u0 / s                                     (J)
  double r_eq = 1.0;         // m
  double r_cut = 2.5;        // r_c at phi <= 1 (m)

  static MorseLaw from(const MorseParams& p);  // throws InputError on invalid parameters
};

// Cutoff radius for a pair with factor phi: r_c max(1, phi).
inline double cutoff_radius(const MorseLaw& law, double phi) { return law.r_cut * std::max(1.0, phi); }

// Shape a of the pair force: alpha (F_p1) or alpha + 8 (1 - phi) (F_p2).
inline double shape_factor(const MorseLaw& law, double phi, bool depolymerizing) {
  return depolymerizing ? law.alpha + 8.0 * (1.0 - phi) : law.alpha;
}

// E(r, phi) of Eq. 13 from r^2.
inline double morse_e(const MorseLaw& law, double r2, double phi) {
  return phi > 0.0 ? std::exp(law.rho * (1.0 - law.k * r2 / (phi * phi))) : 0.0;
}

// F/r of F_p1 / F_p2 without the cutoff test (finite at r = 0).
inline double sem_force_over_r_uncut(const MorseLaw& law, double r2, double phi, bool depolymerizing) {
  const double e = morse_e(law, r2, phi);
  return law.force_pref * e * (2.0 * e - shape_factor(law, phi, depolymerizing));
}

// V of F_p1 / F_p2 without the cutoff shift.
inline double sem_energy_uncut(const MorseLaw& law, double r2, double phi, bool depolymerizing) {
  const double e = morse_e(law, r2, phi);
  return law.energy_pref * phi * phi * e * (e - shape_factor(law, phi, depolymerizing));
}

// F/r (N/m): the force on element i is (F/r) (y_i - y_j). Zero at and beyond the cutoff.
inline double sem_force_over_r(const MorseLaw& law, double r2, double phi, bool depolymerizing) {
  const double rc = cutoff_radius(law, phi);
  return r2 < rc * rc ? sem_force_over_r_uncut(law, r2, phi, depolymerizing) : 0.0;
}

// dF/dr (N/m) without the cutoff test: g + 2 r^2 dg/d(r^2) with g = F/r and
//   dg/d(r^2) = -(rho k / phi^2) force_pref E (4E - a).
inline double sem_force_slope_uncut(const MorseLaw& law, double r2, double phi, bool depolymerizing) {
  if (phi <= 0.0) return 0.0;
  const double e = morse_e(law, r2, phi);
  const double a = shape_factor(law, phi, depolymerizing);
  const double g = law.force_pref * e * (2.0 * e - a);
  const double dg = -(law.rho * law.k / (phi * phi)) * law.force_pref * e * (4.0 * e - a);
  return g + 2.0 * r2 * dg;
}

// Stiffness of the pair (N/m): max(|dF/dr|, |F/r|), the largest eigenvalue magnitude of the pair's
// Hessian block (dF/dr along the axis, F/r across it). Zero beyond the cutoff.
inline double sem_stiffness(const MorseLaw& law, double r2, double phi, bool depolymerizing) {
  const double rc = cutoff_radius(law, phi);
  if (r2 >= rc * rc) return 0.0;
  return std::max(std::abs(sem_force_slope_uncut(law, r2, phi, depolymerizing)),
                  std::abs(sem_force_over_r_uncut(law, r2, phi, depolymerizing)));
}

// V(r) - V(r_c) (J), zero at and beyond the cutoff.
inline double sem_energy(const MorseLaw& law, double r2, double phi, bool depolymerizing) {
  const double rc = cutoff_radius(law, phi);
  if (r2 >= rc * rc) return 0.0;
  return sem_energy_uncut(law, r2, phi, depolymerizing) - sem_energy_uncut(law, rc * rc, phi, depolymerizing);
}

}  // namespace sempp::potentials
