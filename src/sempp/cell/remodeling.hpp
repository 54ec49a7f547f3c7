#pragma once
// Cytoskeleton remodeling (Milde et al. 2014, Sec. 2.2.3, 4.2): where to polymerize and where to
// depolymerize. Pure selection rules; the processes (sim/processes/remodeling.cpp) apply them.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "sempp/core/ids.hpp"

namespace sempp::cell {

// Eq. 17: N(mu, sigma^2) fitted to the polar distances p of a cell's elements,
//   Pi_dp = mu - pi_dp sigma (rear),  Pi_p = mu + pi_p sigma (front).
struct PolarThresholds {
  double mu = 0, sigma = 0, front = 0, rear = 0;
};
PolarThresholds polar_thresholds(const std::vector<double>& p, double pi_p, double pi_dp);

// One migration event (Eq. 17) among candidates with polar distances p: the front set
// (p >= Pi_p) and the rear set (p <= Pi_dp), and one of each picked with the uniform deviates
// u_front, u_rear in (0, 1]; indices into p, nullopt when a set is empty.
struct PolarPick {
  std::size_t front, rear;
};
std::optional<PolarPick> polar_pick(const std::vector<double>& p, double pi_p, double pi_dp, double u_front,
                                    double u_rear);

// One density-aware remodeling event (Sec. 4.2) among candidates with densities d: low_to_high
// copies one where d is highest and removes one where it is lowest (high_to_low the reverse), each
// picked among the ties with the uniform deviates u_grow, u_shrink; indices into d (not empty).
struct DensityPick {
  std::size_t grow, shrink;
};
DensityPick density_pick(const std::vector<double>& d, bool low_to_high, double u_grow, double u_shrink);

// One of n candidates, uniformly, from a uniform deviate u in (0, 1].
std::size_t pick(std::size_t n, double u);

// The candidates with the largest (most = true) or smallest value, for density-aware remodeling.
std::vector<std::size_t> extremes(const std::vector<double>& value, bool most);

}  // namespace sempp::cell
