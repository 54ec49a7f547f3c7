#include "sempp/signaling/juxtacrine.hpp"

#include <cmath>
#include <string>

#include "sempp/core/error.hpp"

namespace sempp::signaling {

double ligand_production(double b, const JuxtacrineParams& p) {
  const double bm = std::pow(b, p.m);
  return p.c1 * bm / (std::pow(p.c2, p.m) + bm);
}

double receptor_production(double b, const JuxtacrineParams& p) {
  const double bn = std::pow(b, p.n);
  return p.c3 + p.c4 * bn / (std::pow(p.c5, p.n) + bn);
}

Species rates(const Species& x, const Species& avg, const JuxtacrineParams& p) {
  const double a = x[kLigand], f = x[kReceptor], b = x[kComplex];
  const double bind_here = p.ka * a * avg[kReceptor];  // our ligand on the neighbours' receptors
  const double bind_there = p.ka * avg[kLigand] * f;   // the neighbours' ligand on our receptors
  return {-bind_here + p.kd * avg[kComplex] - p.da * a + ligand_production(b, p),
          -bind_there + p.kd * b - p.df * f + receptor_production(b, p),
          bind_there - p.kd * b - p.ki * b};
}

std::array<std::array<double, 3>, 3> homogeneous_jacobian(const Species& x, const JuxtacrineParams& p) {
  const double a = x[kLigand], f = x[kReceptor], b = x[kComplex];
  // dP/db of the Hill terms: C m b^(m-1) K^m / (K^m + b^m)^2.
  auto hill_slope = [b](double c, double k, double e) {
    const double km = std::pow(k, e), bm = std::pow(b, e);
    return b > 0.0 ? c * e * bm / b * km / ((km + bm) * (km + bm)) : 0.0;
  };
  const double dpa = hill_slope(p.c1, p.c2, p.m), dpf = hill_slope(p.c4, p.c5, p.n);
  return {{{-p.ka * f - p.da, -p.ka * a, p.kd + dpa},
           {-p.ka * f, -p.ka * a - p.df, p.kd + dpf},
           {p.ka * f, p.ka * a, -p.kd - p.ki}}};
}

Species homogeneous_steady_state(const Species& guess, const JuxtacrineParams& p) {
  Species x = guess;
  for (int iter = 0; iter < 100; ++iter) {
    const Species r = rates(x, x, p);
    const auto J = homogeneous_jacobian(x, p);
    // Solve J dx = -r by Cramer's rule (3 x 3).
    auto det = [](const std::array<std::array<double, 3>, 3>& m) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d = det(J);
    if (d == 0.0) break;
    Species dx{};
    for (int c = 0; c < 3; ++c) {
      auto m = J;
      for (int r_ = 0; r_ < 3; ++r_) m[r_][c] = -r[r_];
      dx[c] = det(m) / d;
    }
    double change = 0.0;
    for (int c = 0; c < 3; ++c) x[c] += dx[c], change = std::max(change, std::abs(dx[c]) / std::max(1.0, std::abs(x[c])));
    if (change < 1e-14) return x;
  }
  throw RuntimeError("juxtacrine: Newton's method found no homogeneous steady state near (" + std::to_string(guess[0]) +
                     ", " + std::to_string(guess[1]) + ", " + std::to_string(guess[2]) + ")");
}

std::vector<Species> neighbour_averages(const std::vector<Species>& x, const ContactWeights& w) {
  std::vector<Species> avg(w.cells(), Species{});
  for (std::size_t i = 0; i < w.cells(); ++i)
    for (std::uint32_t k = w.start[i]; k < w.start[i + 1]; ++k)
      for (std::size_t s = 0; s < 3; ++s) avg[i][s] += w.weight[k] * x[w.neighbor[k]][s];
  return avg;
}

double patterning_intensity(const std::vector<Species>& x, const ContactWeights& w) {
  double sum = 0.0;
  for (std::size_t i = 0; i < w.cells(); ++i) {
    const std::size_t n = w.neighbors_of(i);
    if (n == 0) continue;
    double mean = 0.0;
    for (std::uint32_t k = w.start[i]; k < w.start[i + 1]; ++k) mean += x[w.neighbor[k]][kComplex];
    mean /= static_cast<double>(n);
    const double d = x[i][kComplex] - mean;
    sum += d * d;
  }
  return std::sqrt(sum);
}

void advance_signals(std::vector<Species>& x, const std::vector<bool>& alive, const ContactWeights& w,
                     const JuxtacrineParams& p, double h, std::uint64_t steps, Rk4Workspace& work) {
  const std::size_t n = x.size();
  std::vector<double> y(3 * n);
  for (std::size_t c = 0; c < n; ++c)
    for (std::size_t k = 0; k < 3; ++k) y[3 * c + k] = x[c][k];
  std::vector<Species> at(n);
  auto derivative = [&](const std::vector<double>& state, std::vector<double>& dydt) {
    for (std::size_t c = 0; c < n; ++c) at[c] = {state[3 * c], state[3 * c + 1], state[3 * c + 2]};
    const auto avg = neighbour_averages(at, w);
    for (std::size_t c = 0; c < n; ++c) {
      const Species r = alive[c] ? rates(at[c], avg[c], p) : Species{};
      for (std::size_t k = 0; k < 3; ++k) dydt[3 * c + k] = r[k];
    }
  };
  for (std::uint64_t s = 0; s < steps; ++s) rk4_step(y, h, derivative, work);
  for (std::size_t c = 0; c < n; ++c)
    for (std::size_t k = 0; k < 3; ++k) x[c][k] = y[3 * c + k];
}

}  // namespace sempp::signaling
