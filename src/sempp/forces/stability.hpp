#pragma once
// Time-step limits implied by the pair laws and the drags alone (no configuration), for the guard
// before a run. Near r_eq a law is a spring of stiffness k = |dF/dr|(r_eq) (k = kappa of Eq. 6 for
// alpha = 2), and the noise-free Euler step of y' = F/eta is stable while dt < 2 / lambda_max:
//
//   pair:         one bonded pair at rest, lambda = k mu, mu = 1/eta_a + 1/eta_b: diverges above
//                 dt_pair = 2 / (k mu) (exact);
//   close-packed: elements at r_eq on a triangular (2D) or fcc (3D) lattice, nearest neighbours
//                 only: lambda_max = c k mu / 2 with c = 6 (2D) or 8 (3D) (the zone-boundary mode),
//                 so dt_packed = dt_pair / (c/2) = dt_pair / 3 (2D), dt_pair / 4 (3D).
//
// dt_packed is the estimate of the largest safe step, dt_pair the step above which any contact is
// certainly unstable. The configuration-dependent bound of forces.hpp is the rigorous (and more
// conservative) counterpart for a given state.
#include <vector>

#include "sempp/potentials/pair_table.hpp"

namespace sempp {

struct TimeStepLimits {
  double packed = 0.0;  // s, dt_packed: warn above
  double pair = 0.0;    // s, dt_pair: refuse above
  int law = -1;         // PairTable index of the stiffest law (-1: no law acts; both limits infinite)
  int type_a = -1, type_b = -1;  // its cell types
  bool intra = false;            // whether it is an intra-cell law
  double stiffness = 0.0;        // N/m, |dF/dr| of that law at r_eq
  double mobility = 0.0;         // 1/(N s/m), 1/eta_a + 1/eta_b
};

// sce_drag[t]: eta of an SCE of type t (N s/m). Laws with u0 = 0 (switched off) do not count.
TimeStepLimits time_step_limits(const PairTable& pairs, const std::vector<double>& sce_drag, int dim);

}  // namespace sempp
