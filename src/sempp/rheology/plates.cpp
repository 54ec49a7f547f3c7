#include "sempp/rheology/plates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sempp::rheology {

namespace {

bool is_sce(const ElementStore& s, Slot i) { return s.alive(i) && s.kind[i] == ElementKind::Sce; }

}  // namespace

double load_per_element(LoadRule rule, double sigma, double area, std::size_t n, double r_eq, double force) {
  switch (rule) {
    case LoadRule::Plate: return sigma * area / static_cast<double>(n);
    case LoadRule::Printed: return sigma * M_PI * r_eq * r_eq;
    case LoadRule::Force: return force;
    case LoadRule::Total: return force / static_cast<double>(n);
  }
  return 0.0;
}

double implied_stress(double force, std::size_t n, double area) {
  return area > 0.0 ? force * static_cast<double>(n) / area : 0.0;
}

double convex_hull_area(std::vector<std::array<double, 2>> p) {
  if (p.size() < 3) return 0.0;
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return 0.0;
  auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  // Lower then upper chain, counter-clockwise; the last point of each chain starts the other.
  std::vector<std::array<double, 2>> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  double twice = 0.0;  // shoelace formula
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * std::abs(twice);
}

double projected_area(const ElementStore& s, const std::vector<Slot>& slots, int axis) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  std::vector<std::array<double, 2>> p;
  p.reserve(slots.size());
  for (Slot i : slots) p.push_back({s.position[i][u], s.position[i][v]});
  return convex_hull_area(std::move(p));
}

Layers select_layers(const ElementStore& s, int axis, double thickness) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Slot i = 0; i < s.slots(); ++i)
    if (is_sce(s, i)) lo = std::min(lo, s.position[i][axis]), hi = std::max(hi, s.position[i][axis]);
  Layers out;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!is_sce(s, i)) continue;
    const double x = s.position[i][axis];
    if (x <= lo + thickness) out.bottom.push_back(s.id[i]);
    else if (x >= hi - thickness) out.top.push_back(s.id[i]);  // a thin cell's element goes to the bottom only
  }
  std::sort(out.bottom.begin(), out.bottom.end());
  std::sort(out.top.begin(), out.top.end());
  return out;
}

double mean_coordinate(const ElementStore& s, const std::vector<Slot>& slots, int axis) {
  double sum = 0.0;
  std::size_t n = 0;
  for (Slot i : slots)
    if (s.alive(i)) sum += s.position[i][axis], ++n;
  return n ? sum / static_cast<double>(n) : 0.0;
}

double extent(const ElementStore& s, int axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i)) lo = std::min(lo, s.position[i][axis]), hi = std::max(hi, s.position[i][axis]);
  return hi >= lo ? hi - lo : 0.0;
}

Connectivity connectivity(const ElementStore& s, const neighbors::VerletList& list, const Box& box, double link,
                          std::size_t min_piece) {
  const std::size_t n = s.slots();
  std::vector<Slot> root(n);
  std::iota(root.begin(), root.end(), Slot{0});
  auto find = [&](Slot a) {
    while (root[a] != a) a = root[a] = root[root[a]];
    return a;
  };
  Connectivity out;
  for (Slot i = 0; i < n; ++i) {
    if (!is_sce(s, i)) continue;
    const Slot* row = list.row(i);
    for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
      const Slot j = row[k];
      if (j <= i || !is_sce(s, j)) continue;  // each pair once (the rows are full lists)
      if (norm2(box.minimum_image(s.position[j] - s.position[i])) >= link * link) continue;
      root[find(i)] = find(j);
      if (((s.flags[i] ^ s.flags[j]) & flag::kPlate) != 0) ++out.plate_links;
    }
  }
  std::vector<std::size_t> size(n, 0);
  for (Slot i = 0; i < n; ++i)
    if (is_sce(s, i)) ++size[find(i)];
  for (Slot i = 0; i < n; ++i) {
    if (size[i] == 0) continue;
    out.largest = std::max(out.largest, size[i]);
    if (size[i] >= min_piece) ++out.pieces;
  }
  return out;
}

}  // namespace sempp::rheology
