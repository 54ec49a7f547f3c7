#include "sempp/forces/stability.hpp"

#include <cmath>
#include <limits>

namespace sempp {

TimeStepLimits time_step_limits(const PairTable& pairs, const std::vector<double>& sce_drag, int dim) {
  TimeStepLimits out;
  double worst = 0.0;  // largest k mu (1/s)
  const int n = pairs.types();
  auto consider = [&](int index, int a, int b, bool intra) {
    const potentials::MorseLaw& law = pairs.law(index);
    const double k = std::abs(potentials::sem_force_slope_uncut(law, law.r_eq * law.r_eq, 1.0, false));
    const double mu = 1.0 / sce_drag[a] + 1.0 / sce_drag[b];
    if (k * mu > worst) {
      worst = k * mu;
      out.law = index, out.type_a = a, out.type_b = b, out.intra = intra, out.stiffness = k, out.mobility = mu;
    }
  };
  for (int t = 0; t < n; ++t) consider(pairs.law_index(true, t, t), t, t, true);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) consider(pairs.law_index(false, a, b), a, b, false);
  if (worst <= 0.0) {
    out.packed = out.pair = std::numeric_limits<double>::infinity();
    return out;
  }
  const double c = dim == 2 ? 6.0 : 8.0;  // lambda_max of the close-packed lattice, in units of k mu / 2
  out.pair = 2.0 / worst;
  out.packed = out.pair / (c / 2.0);
  return out;
}

}  // namespace sempp
