#include "sempp/potentials/pair_table.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sempp/core/error.hpp"

namespace sempp {

potentials::MorseParams mix_inter(const potentials::MorseParams& a, const potentials::MorseParams& b) {
  return {std::sqrt(a.u0 * b.u0), 0.5 * (a.r_eq + b.r_eq), 0.5 * (a.rho + b.rho), 0.5 * (a.alpha + b.alpha),
          0.5 * (a.cutoff + b.cutoff)};
}

PairTable::PairTable(const std::vector<TypeLaws>& types,
                     const std::map<std::pair<int, int>, potentials::MorseParams>& heterotypic)
    : ntypes_(static_cast<int>(types.size())) {
  const int n = ntypes_;
  if (n < 1) throw InputError("at least one cell type is required");
  if (n > kMaxTypes)
    throw InputError("at most " + std::to_string(kMaxTypes) + " cell types are supported (got " + std::to_string(n) + ")");
  laws_.resize(static_cast<std::size_t>(n + n * n));
  for (int t = 0; t < n; ++t) {
    laws_[t] = potentials::MorseLaw::from(types[t].intra);
    require(types[t].nucleus_r_min > 0.0 && types[t].nucleus_r_min < 1.0, "nucleus r_min / r_eq", "in (0, 1)",
            types[t].nucleus_r_min);
    r_min_.push_back(types[t].nucleus_r_min);
    require(types[t].nucleus_strength > 0.0 && std::isfinite(types[t].nucleus_strength), "nucleus strength", "> 0",
            types[t].nucleus_strength);
    potentials::MorseParams nucleus = types[t].intra;
    nucleus.u0 *= types[t].nucleus_strength;
    nucleus_laws_.push_back(potentials::MorseLaw::from(nucleus));
  }
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      potentials::MorseParams p = a == b ? types[a].inter : mix_inter(types[a].inter, types[b].inter);
      if (auto it = heterotypic.find({std::min(a, b), std::max(a, b)}); it != heterotypic.end() && a != b)
        p = it->second;
      laws_[n + a * n + b] = potentials::MorseLaw::from(p);
    }
  reach_.resize(static_cast<std::size_t>(n * n));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      double r = inter(a, b).r_cut;
      if (a == b) r = std::max(r, intra(a).r_cut);
      reach_[a * n + b] = r;
      max_reach_ = std::max(max_reach_, r);
    }
}

}  // namespace sempp
