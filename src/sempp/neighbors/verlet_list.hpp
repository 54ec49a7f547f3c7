#pragma once
// Verlet neighbour lists with skin and displacement-triggered rebuild.
//
// Short list: a full list of SCE-SCE pairs in fixed-stride rows (row i holds every j with
// |x_i - x_j| < r_c(t_i, t_j) cap_i cap_j + skin at build time), so each element sums its own
// force without write conflicts. Rows are symmetric: j in row i iff i in row j. Long list: a
// half list of the pairs with a nucleus, whose range
// R_nuc + 2.5 r_eq exceeds the SCE cutoff.
//
// The lists stay valid while every element has moved less than skin/2 since the build and no
// phi exceeds its cap (caps >= max(1, phi) let the cutoff grow with swelling, r_c max(1, phi)).
// An element inserted at its parent's position takes the parent's build position and row
// (add_copy), so growth and migration do not force a rebuild; removed (dead) slots stay listed
// and exert no force until the next rebuild compacts the store. Each short entry also stores the
// index of its pair's law (intra or inter, by type), fixed at build: an element that changes cell
// or type needs a rebuild. Row i is padded to the stride with i itself (law 0), so a kernel can
// read whole vectors past row_size(i): a pair with itself has zero separation and exerts no force.
#include <cstdint>
#include <utility>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/potentials/pair_table.hpp"
#include "sempp/neighbors/cell_grid.hpp"

namespace sempp::neighbors {

// Cap of phi used for list radii: 1 for phi <= 1, else phi rounded up to a multiple of 1/16.
double phi_cap(double phi);

class VerletList {
 public:
  explicit VerletList(double skin = 0.0) : skin_(skin) {}

  double skin() const { return skin_; }
  void set_skin(double skin) { skin_ = skin; }

  // Builds both lists from the current positions, which become the build positions.
  void build(const ElementStore& s, const PairTable& pt, const Box& box);
  // Rebuilds the long list from the build positions (after insertions).
  void build_long(const ElementStore& s, const PairTable& pt, const Box& box);

  // True when some element moved more than skin/2 since the build or its phi exceeds its cap.
  bool needs_rebuild(const ElementStore& s) const;

  // Instead of a rebuild: every element that moved more than skin/2 takes its position as build
  // position, a new row, and its place in its new neighbours' rows (leaving its old ones'), found
  // in the bins of the last build plus the elements already re-listed or inserted since. Returns
  // false (a full build is then due) when a phi exceeds its cap, more than max_off_grid elements
  // would be off those bins, or a row overflows.
  bool relist_moved(const ElementStore& s, const PairTable& pt, const Box& box, std::size_t max_off_grid);

  // Registers `child`, the newest slot, inserted at the position of `parent`. Returns false when a
  // row overflows; the list must then be rebuilt before forces are computed.
  bool add_copy(Slot parent, Slot child, const ElementStore& s, const PairTable& pt);

  bool long_dirty() const { return long_dirty_; }
  void mark_long_dirty() { long_dirty_ = true; }

  const Slot* row(Slot i) const { return entries_.data() + static_cast<std::size_t>(i) * stride_; }
  const std::uint8_t* law_row(Slot i) const { return law_.data() + static_cast<std::size_t>(i) * stride_; }
  std::uint32_t row_size(Slot i) const { return count_[i]; }
  std::uint32_t stride() const { return stride_; }
  const std::vector<std::pair<Slot, Slot>>& long_pairs() const { return long_pairs_; }
  const std::vector<Vec3>& build_positions() const { return build_position_; }

  std::size_t builds() const { return builds_; }
  std::size_t relists() const { return relists_; }  // successful relist_moved calls
  std::size_t bytes() const;

 private:
  void build_short(const ElementStore& s, const PairTable& pt, const Box& box);
  void repack(std::uint32_t stride);  // rows that fit, moved to rows of another stride
  void append(const ElementStore& s, const PairTable& pt, Slot a, Slot b);  // b at the end of row a
  void erase(Slot a, Slot b);                                                // b out of row a
  double long_radius(const ElementStore& s, const PairTable& pt, Slot n, Slot j) const;

  double skin_ = 0.0;
  std::uint32_t stride_ = 0;
  std::vector<Slot> entries_;
  std::vector<std::uint8_t> law_;  // PairTable::law_index of each entry
  std::vector<std::uint32_t> count_;
  std::vector<std::pair<Slot, Slot>> long_pairs_;
  std::vector<Vec3> build_position_;
  std::vector<double> cap_;
  CellGrid grid_;                          // bins of the SCE build positions of the last build
  std::vector<std::uint8_t> off_grid_;     // 1: re-listed or inserted since (not where grid_ has it)
  std::vector<Slot> off_grid_slots_;       // those SCEs, in the order they left the bins
  std::size_t nuclei_ = 0;
  bool long_dirty_ = false;
  std::size_t builds_ = 0, relists_ = 0;
};

}  // namespace sempp::neighbors
