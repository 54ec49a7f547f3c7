#pragma once
// All-pairs oracle, O(N^2): the interacting pairs and forces computed without any neighbour
// list, with minimum images. For tests of the lists and of the pair loop.
#include <algorithm>
#include <utility>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/potentials/pair_resolve.hpp"

namespace sempp::neighbors {

// Pairs of live elements closer than their interaction range, as (smaller id, larger id), sorted.
inline std::vector<std::pair<ElementId, ElementId>> all_interacting_pairs(const ElementStore& s, const PairTable& pt,
                                                                          const Box& box) {
  std::vector<std::pair<ElementId, ElementId>> out;
  for (Slot i = 0; i < s.slots(); ++i)
    for (Slot j = i + 1; j < s.slots(); ++j) {
      if (!s.alive(i) || !s.alive(j)) continue;
      const double rc = pair_cutoff(resolve_pair(s, pt, i, j));
      Vec3 d = box.minimum_image(s.position[i] - s.position[j]);
      if (box.dim == 2) d.z = 0.0;
      if (norm2(d) < rc * rc) out.emplace_back(std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j]));
    }
  std::sort(out.begin(), out.end());
  return out;
}

// Total pair force on every slot (N), summed over all pairs.
inline std::vector<Vec3> all_pairs_forces(const ElementStore& s, const PairTable& pt, const Box& box) {
  std::vector<Vec3> f(s.slots());
  for (Slot i = 0; i < s.slots(); ++i)
    for (Slot j = i + 1; j < s.slots(); ++j) {
      if (!s.alive(i) || !s.alive(j)) continue;
      Vec3 d = box.minimum_image(s.position[i] - s.position[j]);
      if (box.dim == 2) d.z = 0.0;
      const Vec3 fij = pair_force_over_r(resolve_pair(s, pt, i, j), norm2(d)) * d;
      f[i] += fij;
      f[j] -= fij;
    }
  return f;
}

}  // namespace sempp::neighbors
