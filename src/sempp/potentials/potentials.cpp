#include <cmath>
#include <numbers>
#include <string>

#include "sempp/core/error.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/potentials/sem_pair.hpp"

namespace sempp::potentials {

MorseLaw MorseLaw::from(const MorseParams& p) {
  require(p.u0 >= 0.0 && std::isfinite(p.u0), "u0", ">= 0", p.u0);
  require(p.r_eq > 0.0 && std::isfinite(p.r_eq), "r_eq", "> 0", p.r_eq);
  require(p.rho > 0.0 && std::isfinite(p.rho), "rho", "> 0", p.rho);
  const double alpha_max = 2.0 * std::exp(p.rho);
  require(p.alpha > 0.0 && p.alpha < alpha_max, "alpha",
          "in (0, 2 e^rho) = (0, " + format_double(alpha_max) + ") for rho = " + format_double(p.rho), p.alpha);
  require(p.cutoff > 0.0 && std::isfinite(p.cutoff), "cutoff", "> 0 (in units of r_eq)", p.cutoff);
  MorseLaw law;
  law.rho = p.rho;
  law.alpha = p.alpha;
  law.s = std::sqrt(1.0 + std::log(2.0 / p.alpha) / p.rho);
  law.k = law.s * law.s / (p.r_eq * p.r_eq);
  law.force_pref = 2.0 * law.s * p.rho * p.u0 / (p.r_eq * p.r_eq);
  law.energy_pref = p.u0 / law.s;
  law.r_eq = p.r_eq;
  law.r_cut = p.cutoff * p.r_eq;
  return law;
}

double packing_density(int dim) {
  return dim == 2 ? std::numbers::pi / (2.0 * std::sqrt(3.0)) : std::numbers::pi / (3.0 * std::sqrt(2.0));
}

ScaledParams scale_parameters(const ScalingInput& in) {
  require(in.dim == 2 || in.dim == 3, "dimension", "2 or 3", in.dim);
  require(in.radius > 0.0 && std::isfinite(in.radius), "radius", "> 0 m", in.radius);
  require(in.elements >= 1, "elements", ">= 1", in.elements);
  require(in.stiffness > 0.0 && std::isfinite(in.stiffness), "stiffness", "> 0 N/m", in.stiffness);
  require(in.viscosity > 0.0 && std::isfinite(in.viscosity), "viscosity", "> 0 N s/m", in.viscosity);
  require(in.rho > 0.0 && std::isfinite(in.rho), "rho", "> 0", in.rho);
  const double n = in.elements;
  const double n13 = std::cbrt(n);
  require(in.lambda >= 0.0 && in.lambda < n13, "lambda",
          "in [0, N^(1/3)) = [0, " + format_double(n13) + ") so that kappa > 0", in.lambda);
  ScaledParams out{};
  out.r_eq = 2.0 * in.radius * std::pow(packing_density(in.dim) / n, 1.0 / in.dim);
  out.eta = in.viscosity / n;
  out.kappa = in.stiffness / n13 * (1.0 - in.lambda / n13);
  out.u0 = out.kappa * out.r_eq * out.r_eq / (8.0 * in.rho * in.rho);
  return out;
}

}  // namespace sempp::potentials
