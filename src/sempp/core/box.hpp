#pragma once
// Simulation box: dimension (2 or 3) and per-axis boundary. Periodic axes span [lo, hi) and use
// the minimum-image convention; open axes are unbounded (lo/hi only describe the initial region).
#include <array>
#include <cmath>

#include "sempp/core/vec.hpp"

namespace sempp {

enum class Boundary { Open, Periodic };

struct Box {
  int dim = 3;
  Vec3 lo{}, hi{};
  std::array<Boundary, 3> boundary{Boundary::Open, Boundary::Open, Boundary::Open};

  bool periodic(int axis) const { return boundary[axis] == Boundary::Periodic; }
  double length(int axis) const { return hi[axis] - lo[axis]; }

  // Shortest periodic image of a displacement.
  Vec3 minimum_image(Vec3 d) const {
    for (int a = 0; a < dim; ++a)
      if (periodic(a)) {
        const double L = length(a);
        d[a] -= L * std::nearbyint(d[a] / L);
      }
    return d;
  }

  // Position mapped into [lo, hi) along periodic axes.
  Vec3 wrap(Vec3 p) const {
    for (int a = 0; a < dim; ++a)
      if (periodic(a)) {
        const double L = length(a);
        p[a] -= L * std::floor((p[a] - lo[a]) / L);
        if (p[a] >= hi[a]) p[a] = lo[a];  // round-off at the upper edge
      }
    return p;
  }
};

// Branch-free minimum image for hot loops: d - L round(d / L) per axis, with L = 0 on open axes
// (and on z in 2D, where z is zeroed). Same result as Box::minimum_image.
struct MinimumImage {
  double L[3] = {0, 0, 0}, inv_L[3] = {0, 0, 0};
  bool planar = false;

  explicit MinimumImage(const Box& box) : planar(box.dim == 2) {
    for (int a = 0; a < box.dim; ++a)
      if (box.periodic(a)) L[a] = box.length(a), inv_L[a] = 1.0 / box.length(a);
  }
  Vec3 operator()(Vec3 d) const {
    for (int a = 0; a < 3; ++a) d[a] -= L[a] * std::nearbyint(d[a] * inv_L[a]);
    if (planar) d.z = 0.0;
    return d;
  }
};

}  // namespace sempp
