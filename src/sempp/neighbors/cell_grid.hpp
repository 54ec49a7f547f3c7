#pragma once
// Uniform grid of bins ("cell list") over element positions. Periodic axes are divided into
// floor(L / bin) bins of width L / n; open axes span the positions' bounding box. Members are
// sorted by bin (stable in slot order), so the grid is a pure function of its input.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/ids.hpp"

namespace sempp::neighbors {

class CellGrid {
 public:
  // Bins the slots for which include(slot) is true; bin width >= min_bin.
  template <class Include>
  void build(const std::vector<Vec3>& pos, const Box& box, double min_bin, Include include);

  // Calls f(slot) for every member of every bin within `reach` bins of p along each axis.
  template <class F>
  void for_each_near(const Vec3& p, int reach, F&& f) const;
  // The same bins, each once: f(begin, end, image) for members()[begin, end). When the box has at
  // least 2 reach + 1 bins along every periodic axis, image points to the periodic offset of that
  // bin as seen from p's: a member at x (wrapped into the box) is near p at x + *image. Otherwise
  // image is null and the caller takes the minimum image of each separation.
  template <class F>
  void for_each_near_bin(const Vec3& p, int reach, F&& f) const;

  int bin_of(const Vec3& p) const;
  const std::vector<Slot>& members() const { return members_; }
  std::size_t bins() const { return start_.size() - 1; }
  // Bin b holds members()[first(b), first(b + 1)).
  std::uint32_t first(std::size_t b) const { return start_[b]; }
  Vec3 bin_center(std::size_t b) const;
  double bin_width(int axis) const { return width_[axis]; }
  int bins_along(int axis) const { return n_[axis]; }

 private:
  int axis_bin(const Vec3& p, int a) const;
  void setup(const std::vector<Vec3>& pos, const std::vector<Slot>& slots, const Box& box, double min_bin);
  void fill(const std::vector<Vec3>& pos, const std::vector<Slot>& slots);

  Box box_{};
  std::array<int, 3> n_{1, 1, 1};
  Vec3 origin_{};
  std::array<double, 3> width_{1, 1, 1};
  std::vector<std::uint32_t> start_;  // bin b holds members_[start_[b] .. start_[b+1])
  std::vector<Slot> members_;
};

template <class Include>
void CellGrid::build(const std::vector<Vec3>& pos, const Box& box, double min_bin, Include include) {
  std::vector<Slot> slots;
  slots.reserve(pos.size());
  for (Slot s = 0; s < pos.size(); ++s)
    if (include(s)) slots.push_back(s);
  setup(pos, slots, box, min_bin);
  fill(pos, slots);
}

template <class F>
void CellGrid::for_each_near(const Vec3& p, int reach, F&& f) const {
  for_each_near_bin(p, reach, [&](std::uint32_t begin, std::uint32_t end, const Vec3*) {
    for (std::uint32_t m = begin; m < end; ++m) f(members_[m]);
  });
}

template <class F>
void CellGrid::for_each_near_bin(const Vec3& p, int reach, F&& f) const {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool distinct_images = true;
  for (int a = 0; a < box_.dim; ++a) {
    const int c = axis_bin(p, a);
    if (box_.periodic(a) && 2 * reach + 1 > n_[a]) {
      lo[a] = 0, hi[a] = n_[a] - 1;  // every bin once
      distinct_images = false;
    } else if (box_.periodic(a)) {
      lo[a] = c - reach, hi[a] = c + reach;
    } else {
      lo[a] = std::max(c - reach, 0), hi[a] = std::min(c + reach, n_[a] - 1);
    }
  }
  // Unwrapped bin index u along axis a: bin u mod n, image offset floor(u / n) L.
  auto wrap = [&](int u, int a, double& offset) {
    const int w = (u % n_[a] + n_[a]) % n_[a];
    offset = box_.periodic(a) ? static_cast<double>((u - w) / n_[a]) * box_.length(a) : 0.0;
    return w;
  };
  Vec3 image{};
  for (int i = lo[0]; i <= hi[0]; ++i) {
    const int bi = wrap(i, 0, image.x);
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const int bj = wrap(j, 1, image.y);
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const int bk = wrap(k, 2, image.z);
        const int b = (bi * n_[1] + bj) * n_[2] + bk;
        f(start_[b], start_[b + 1], distinct_images ? &image : nullptr);
      }
    }
  }
}

}  // namespace sempp::neighbors
