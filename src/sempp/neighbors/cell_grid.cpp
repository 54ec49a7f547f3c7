#include "sempp/neighbors/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sempp::neighbors {

void CellGrid::setup(const std::vector<Vec3>& pos, const std::vector<Slot>& slots, const Box& box, double min_bin) {
  box_ = box;
  n_ = {1, 1, 1};
  width_ = {min_bin, min_bin, min_bin};
  origin_ = Vec3{};
  // Keep the bin count proportional to the members: an element far away must not allocate a
  // huge empty grid along an open axis.
  const double max_bins = 8.0 * static_cast<double>(slots.size()) + 64.0;
  double bin = min_bin;
  for (int attempt = 0; attempt < 64; ++attempt) {
    double total = 1.0;
    for (int a = 0; a < box.dim; ++a) {
      if (box.periodic(a)) {
        const double L = box.length(a);
        n_[a] = std::max(1, static_cast<int>(std::floor(L / bin)));
        width_[a] = L / n_[a];
        origin_[a] = box.lo[a];
      } else {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (Slot s : slots) lo = std::min(lo, pos[s][a]), hi = std::max(hi, pos[s][a]);
        if (slots.empty()) lo = hi = 0.0;
        n_[a] = static_cast<int>(std::floor((hi - lo) / bin)) + 1;
        width_[a] = bin;
        origin_[a] = lo;
      }
      total *= n_[a];
    }
    if (total <= max_bins) break;
    bin *= 1.5;
  }
}

int CellGrid::axis_bin(const Vec3& p, int a) const {
  const double u = (p[a] - origin_[a]) / width_[a];
  int b = static_cast<int>(std::floor(u));
  if (box_.periodic(a)) return ((b % n_[a]) + n_[a]) % n_[a];
  return std::clamp(b, 0, n_[a] - 1);
}

int CellGrid::bin_of(const Vec3& p) const {
  int b = 0;
  for (int a = 0; a < 3; ++a) b = b * n_[a] + (a < box_.dim ? axis_bin(p, a) : 0);
  return b;
}

void CellGrid::fill(const std::vector<Vec3>& pos, const std::vector<Slot>& slots) {
  const std::size_t nbins = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  start_.assign(nbins + 1, 0);
  std::vector<int> bin(slots.size());
  for (std::size_t k = 0; k < slots.size(); ++k) {
    bin[k] = bin_of(pos[slots[k]]);
    ++start_[bin[k] + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b) start_[b + 1] += start_[b];
  members_.resize(slots.size());
  std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < slots.size(); ++k) members_[next[bin[k]]++] = slots[k];
}

}  // namespace sempp::neighbors
