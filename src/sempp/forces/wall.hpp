#pragma once
// A flat wall: the plane x[axis] = position, with elements on the side `side` (+1: above, -1:
// below). Its law is the LJ 9-3 potential of Eq. 16 in the distance r = side (x[axis] - position).
// Walls act on SCEs; nuclei sit inside their cells, out of a wall's reach (docs/model.md).
#include <string>

#include "sempp/core/vec.hpp"
#include "sempp/potentials/wall_lj93.hpp"

namespace sempp {

struct Wall {
  std::string name;
  int axis = 2;
  double position = 0.0;  // m
  int side = 1;
  potentials::WallLaw law{};

  double distance(const Vec3& x) const { return side * (x[axis] - position); }
  // Force on an element at x (N).
  Vec3 force(const Vec3& x) const {
    Vec3 f{};
    f[axis] = side * potentials::wall_force(law, distance(x));
    return f;
  }
  double energy(const Vec3& x) const { return potentials::wall_energy(law, distance(x)); }
  double stiffness(const Vec3& x) const { return potentials::wall_stiffness(law, distance(x)); }
};

}  // namespace sempp
