#include "sempp/neighbors/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sempp::neighbors {

namespace {
// floor(cells) as an int, at most cap + 1 (enough to tell "too many"): no overflow for far-apart
// elements or a huge box.
int capped_floor(double cells, double cap) { return cells < cap ? static_cast<int>(std::floor(cells)) : static_cast<int>(cap) + 1; }
}  // namespace

void CellGrid::setup(const std::vector<Vec3>& pos, const std::vector<Slot>& slots, const Box& box, double min_bin) {
  box_ = box;
  n_ = {1, 1, 1};
  width_ = {min_bin, min_bin, min_bin};
  origin_ = Vec3{};
  // Keep the bin count proportional to the members: an element far away must not allocate a
  // huge empty grid along an open axis.
  const double max_bins = 8.0 * static_cast<double>(slots.size()) + 64.0;
  Vec3 lo{}, half_span{};  // open axes: the members' extent (halved: finite for any finite positions)
  for (int a = 0; a < box.dim; ++a) {
    if (box.periodic(a) || slots.empty()) continue;
    double l = std::numeric_limits<double>::infinity(), h = -l;
    for (Slot s : slots) l = std::min(l, pos[s][a]), h = std::max(h, pos[s][a]);
    lo[a] = l, half_span[a] = 0.5 * h - 0.5 * l;
    if (!std::isfinite(half_span[a])) half_span[a] = 0.0;  // non-finite positions (never stored): one bin
  }
  for (double bin = min_bin;; bin *= 1.5) {
    double total = 1.0;
    for (int a = 0; a < box.dim; ++a) {
      if (box.periodic(a)) {
        const double L = box.length(a);
        n_[a] = std::max(1, capped_floor(L / bin, max_bins));
        width_[a] = L / n_[a];
        origin_[a] = box.lo[a];
      } else {
        n_[a] = capped_floor(half_span[a] / (0.5 * bin), max_bins) + 1;
        width_[a] = bin;
        origin_[a] = lo[a];
      }
      total *= n_[a];
    }
    if (total <= max_bins) break;
  }
}

int CellGrid::axis_bin(const Vec3& p, int a) const {
  const double u = std::floor((p[a] - origin_[a]) / width_[a]);
  // Clamped before the conversion to int (written so that NaN clamps too): wrapped positions are
  // within one bin of the periodic range anyway.
  if (box_.periodic(a)) {
    const int b = u > -1.0 ? static_cast<int>(std::min(u, static_cast<double>(n_[a]))) : -1;
    return ((b % n_[a]) + n_[a]) % n_[a];
  }
  return u > 0.0 ? static_cast<int>(std::min(u, static_cast<double>(n_[a] - 1))) : 0;
}

int CellGrid::bin_of(const Vec3& p) const {
  int b = 0;
  for (int a = 0; a < 3; ++a) b = b * n_[a] + (a < box_.dim ? axis_bin(p, a) : 0);
  return b;
}

Vec3 CellGrid::bin_center(std::size_t b) const {
  const std::size_t k = b % n_[2], j = b / n_[2] % n_[1], i = b / n_[2] / n_[1];
  const std::size_t index[3] = {i, j, k};
  Vec3 c{};
  for (int a = 0; a < box_.dim; ++a) c[a] = origin_[a] + (static_cast<double>(index[a]) + 0.5) * width_[a];
  return c;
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
