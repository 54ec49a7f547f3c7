#pragma once
// Growth by duplication, shared by growth from one element (Sec. 4.1) and the cell cycle's
// phase I (Sec. 4.3): at each event one SCE of the cell is copied at its position.
#include <cstddef>
#include <cstdint>

#include "sempp/cell/remodeling.hpp"
#include "sempp/integrate/rng.hpp"

namespace sempp::cell {

// Which of a cell's n > 0 candidate SCEs (in the executor's order) is copied at the growth event
// of `step`: uniform, keyed by (seed, Growth, step, cell), whatever executes it.
inline std::size_t growth_pick(std::uint64_t seed, std::uint64_t step, std::uint64_t cell, std::size_t n) {
  return pick(n, rng::uniforms({seed, rng::Stream::Growth, step, cell})[0]);
}

}  // namespace sempp::cell
