#pragma once
// Classical fourth-order Runge-Kutta step for dy/dt = f(y), y a vector of doubles:
//   k1 = f(y), k2 = f(y + h/2 k1), k3 = f(y + h/2 k2), k4 = f(y + h k3),
//   y <- y + h/6 (k1 + 2 k2 + 2 k3 + k4).
// derivative(y, dydt) writes f(y) into dydt (same size). Local error O(h^5), global O(h^4).
#include <cstddef>
#include <vector>

namespace sempp {

struct Rk4Workspace {
  std::vector<double> k1, k2, k3, k4, trial;
};

template <class Derivative>
void rk4_step(std::vector<double>& y, double h, Derivative&& derivative, Rk4Workspace& w) {
  const std::size_t n = y.size();
  for (auto* v : {&w.k1, &w.k2, &w.k3, &w.k4, &w.trial}) v->resize(n);
  auto trial = [&](const std::vector<double>& k, double scale) {
    for (std::size_t i = 0; i < n; ++i) w.trial[i] = y[i] + scale * k[i];
  };
  derivative(y, w.k1);
  trial(w.k1, 0.5 * h);
  derivative(w.trial, w.k2);
  trial(w.k2, 0.5 * h);
  derivative(w.trial, w.k3);
  trial(w.k3, h);
  derivative(w.trial, w.k4);
  for (std::size_t i = 0; i < n; ++i) y[i] += h / 6.0 * (w.k1[i] + 2.0 * w.k2[i] + 2.0 * w.k3[i] + w.k4[i]);
}

}  // namespace sempp
