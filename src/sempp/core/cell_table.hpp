#pragma once
// Cell table: one row per cell ever created, indexed by its stable CellId. A cell's elements
// are the store's slots carrying its id; the table keeps their live count.
#include <array>
#include <cstdint>
#include <vector>

#include "sempp/core/ids.hpp"
#include "sempp/core/vec.hpp"

namespace sempp {

struct Cell {
  std::uint16_t type = 0;
  bool alive = true;
  std::uint32_t elements = 0;  // live elements, the nucleus included
  Vec3 polarity{};             // unit polarity vector p_i (Sec. 2.2.2), 0 until known
  double elongation = 0.0;     // major / minor axis of the fitted ellipse (ellipsoid), 0 until known
  std::int8_t phase = -1;      // cell-cycle phase index (cell/cycle.hpp), -1 outside a cycle
  std::array<double, 3> signal{};  // juxtacrine ligand a, receptor f, complex b (molecules), 0 until signaling
};

class CellTable {
 public:
  std::vector<Cell> rows;

  CellId create(std::uint16_t type) {
    Cell c;
    c.type = type;
    return add(c);
  }
  CellId add(const Cell& c) {
    rows.push_back(c);
    return static_cast<CellId>(rows.size() - 1);
  }
  std::size_t size() const { return rows.size(); }
  std::size_t alive_count() const {
    std::size_t n = 0;
    for (const Cell& c : rows) n += c.alive ? 1 : 0;
    return n;
  }
  Cell& operator[](CellId id) { return rows[id]; }
  const Cell& operator[](CellId id) const { return rows[id]; }
};

}  // namespace sempp
