#pragma once
// Generators of initial element positions.
#include <cstdint>
#include <vector>

#include "sempp/core/vec.hpp"
#include "sempp/sim/engine.hpp"

namespace sempp {

// The n points of a close-packed lattice (hexagonal in 2D, fcc in 3D) with nearest-neighbour
// distance `spacing` that lie closest to the origin, nearest first: a compact round cell.
std::vector<Vec3> close_packed_ball(int dim, int n, double spacing);

// Points of a close-packed lattice (hexagonal in 2D, fcc in 3D) filling [lo, hi) with nearest-
// neighbour distance `spacing`; the box lengths should be multiples of the lattice periods for a
// seamless periodic lattice (2D: spacing x spacing sqrt 3; 3D: spacing sqrt 2 along each axis).
std::vector<Vec3> close_packed_box(int dim, const Vec3& lo, const Vec3& hi, double spacing);

// Adds a uniform random displacement in [-amplitude, amplitude] per axis, keyed by (seed, key, index).
void jitter(std::vector<Vec3>& points, int dim, double amplitude, std::uint64_t seed, std::uint64_t key);

// Adds a cell of `type` with one SCE of drag `drag` at centre + p for every point p.
CellId add_cell_at(Engine& engine, std::uint16_t type, const Vec3& centre, const std::vector<Vec3>& points, double drag);

}  // namespace sempp
