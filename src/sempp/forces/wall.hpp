#pragma once
// A wall with the LJ 9-3 law of Eq. 16 in the distance r of an element from its surface:
//   plane:    the plane x[axis] = position, elements on the side `side` (+1: above, -1: below),
//             r = side (x[axis] - position);
//   cylinder: the cylinder of radius R around the line through `center` along `axis`, elements
//             inside, r = R - |x_perp| with x_perp the part of x - center normal to the axis.
// The force acts along the surface normal n (pointing to the elements' side): F = F(r) n.
// Walls act on SCEs; nuclei sit inside their cells, out of a wall's reach (docs/model.md).
// Positions are taken as given (a wall has no periodic images).
#include <cmath>
#include <string>

#include "sempp/core/vec.hpp"
#include "sempp/potentials/wall_lj93.hpp"

namespace sempp {

struct Wall {
  enum class Shape { Plane, Cylinder };

  std::string name;
  Shape shape = Shape::Plane;
  int axis = 2;           // plane: its normal; cylinder: its axis
  double position = 0.0;  // plane: coordinate of the plane (m)
  int side = 1;           // plane: +1 elements above, -1 below
  Vec3 center{};          // cylinder: a point on its axis (m)
  double radius = 0.0;    // cylinder: R (m)
  potentials::WallLaw law{};

  // x - center without its component along the axis (cylinder).
  Vec3 radial(const Vec3& x) const {
    Vec3 d = x - center;
    d[axis] = 0.0;
    return d;
  }
  double distance(const Vec3& x) const {
    if (shape == Shape::Plane) return side * (x[axis] - position);
    return radius - std::sqrt(norm2(radial(x)));
  }
  // Unit normal towards the elements' side (zero on a cylinder's axis, where no force acts).
  Vec3 normal(const Vec3& x) const {
    Vec3 n{};
    if (shape == Shape::Plane) {
      n[axis] = side;
    } else {
      const Vec3 d = radial(x);
      const double len = std::sqrt(norm2(d));
      if (len > 0.0) n = (-1.0 / len) * d;
    }
    return n;
  }
  // Force on an element at x (N).
  Vec3 force(const Vec3& x) const { return potentials::wall_force(law, distance(x)) * normal(x); }
  double energy(const Vec3& x) const { return potentials::wall_energy(law, distance(x)); }
  // |dF/dr| along the normal (N/m); a cylinder's curvature adds nothing to the normal stiffness.
  double stiffness(const Vec3& x) const { return potentials::wall_stiffness(law, distance(x)); }
};

}  // namespace sempp
