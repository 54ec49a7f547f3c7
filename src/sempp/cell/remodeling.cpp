#include "sempp/cell/remodeling.hpp"

#include <algorithm>
#include <cmath>

namespace sempp::cell {

PolarThresholds polar_thresholds(const std::vector<double>& p, double pi_p, double pi_dp) {
  PolarThresholds t;
  if (p.empty()) return t;
  double sum = 0.0;
  for (double x : p) sum += x;
  t.mu = sum / static_cast<double>(p.size());
  double var = 0.0;
  for (double x : p) var += (x - t.mu) * (x - t.mu);
  t.sigma = p.size() > 1 ? std::sqrt(var / static_cast<double>(p.size() - 1)) : 0.0;
  t.front = t.mu + pi_p * t.sigma;
  t.rear = t.mu - pi_dp * t.sigma;
  return t;
}

std::optional<PolarPick> polar_pick(const std::vector<double>& p, double pi_p, double pi_dp, double u_front,
                                    double u_rear) {
  const PolarThresholds th = polar_thresholds(p, pi_p, pi_dp);
  std::vector<std::size_t> front, rear;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k] >= th.front) front.push_back(k);
    if (p[k] <= th.rear) rear.push_back(k);
  }
  if (front.empty() || rear.empty()) return std::nullopt;
  return PolarPick{front[pick(front.size(), u_front)], rear[pick(rear.size(), u_rear)]};
}

DensityPick density_pick(const std::vector<double>& d, bool low_to_high, double u_grow, double u_shrink) {
  const auto grow = extremes(d, low_to_high), shrink = extremes(d, !low_to_high);
  return {grow[pick(grow.size(), u_grow)], shrink[pick(shrink.size(), u_shrink)]};
}

std::size_t pick(std::size_t n, double u) {
  return std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
}

std::vector<std::size_t> extremes(const std::vector<double>& value, bool most) {
  std::vector<std::size_t> out;
  if (value.empty()) return out;
  const double best = most ? *std::max_element(value.begin(), value.end()) : *std::min_element(value.begin(), value.end());
  for (std::size_t k = 0; k < value.size(); ++k)
    if (value[k] == best) out.push_back(k);
  return out;
}

}  // namespace sempp::cell
