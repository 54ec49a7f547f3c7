#pragma once
// Lennard-Jones 9-3 wall (Milde et al. 2014, Eq. 16), r = distance from the wall plane.
//
//   paper:  V(r) = 3 sqrt(3) eps [(sigma/r)^9 - (sigma/r)^3]    well depth 2 eps at r = 3^(1/6) sigma
//   lammps: V(r) = eps [2/15 (sigma/r)^9 - (sigma/r)^3]         LAMMPS wall/lj93, the authors' inputs
//                                                               (minimum at r = 0.858 sigma)
// Force F = -dV/dr (N), positive = away from the wall; zero beyond r_c, V reported as V(r) - V(r_c).
// Distances below r_floor = 0.2 sigma are treated as r_floor (an element past the plane is pushed back
// with a large but finite force).
#include <algorithm>
#include <cmath>

namespace sempp::potentials {

enum class Lj93Form { Paper, Lammps };

struct WallLaw {
  Lj93Form form = Lj93Form::Lammps;
  double epsilon = 1.0;  // J
  double sigma = 1.0;    // m
  double r_cut = 2.5;    // m

  // Coefficients of V = a9 (sigma/r)^9 - a3 (sigma/r)^3.
  double a9() const { return form == Lj93Form::Paper ? 3.0 * std::sqrt(3.0) * epsilon : epsilon * 2.0 / 15.0; }
  double a3() const { return form == Lj93Form::Paper ? 3.0 * std::sqrt(3.0) * epsilon : epsilon; }
  double r_floor() const { return 0.2 * sigma; }
};

inline double wall_force(const WallLaw& w, double r) {
  if (r >= w.r_cut) return 0.0;
  r = std::max(r, w.r_floor());
  const double q3 = std::pow(w.sigma / r, 3);
  return (9.0 * w.a9() * q3 * q3 * q3 - 3.0 * w.a3() * q3) / r;
}

// |dF/dr| (N/m); zero beyond the cutoff and inside r_floor (constant force there).
inline double wall_stiffness(const WallLaw& w, double r) {
  if (r >= w.r_cut || r < w.r_floor()) return 0.0;
  const double q3 = std::pow(w.sigma / r, 3);
  return std::abs(-90.0 * w.a9() * q3 * q3 * q3 + 12.0 * w.a3() * q3) / (r * r);
}

inline double wall_energy(const WallLaw& w, double r) {
  if (r >= w.r_cut) return 0.0;
  auto v = [&](double x) {
    const double q3 = std::pow(w.sigma / x, 3);
    return w.a9() * q3 * q3 * q3 - w.a3() * q3;
  };
  const double rf = w.r_floor();
  if (r >= rf) return v(r) - v(w.r_cut);
  return v(rf) - v(w.r_cut) + wall_force(w, rf) * (rf - r);
}

}  // namespace sempp::potentials
