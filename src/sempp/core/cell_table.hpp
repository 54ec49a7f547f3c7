#pragma once
// Cell table: one row per cell ever created, indexed by its stable CellId. A cell's elements
// are the store's slots carrying its id; the table keeps their live count.
#include <cstdint>
#include <vector>

#include "sempp/core/ids.hpp"

namespace sempp {

struct Cell {
  std::uint16_t type = 0;
  bool alive = true;
  std::uint32_t elements = 0;  // live elements, the nucleus included
};

class CellTable {
 public:
  std::vector<Cell> rows;

  CellId create(std::uint16_t type) {
    rows.push_back(Cell{type, true, 0});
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
