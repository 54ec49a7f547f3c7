#pragma once
// Contact weights of juxtacrine signaling (Milde et al. 2014, Eqs. 19, 23, 24): how much of the
// membrane protein of cell j cell i sees, from the membrane elements of the two cells in contact.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"

namespace sempp::signaling {

// Sparse weights w_ij, rows by cell index: row i holds its neighbours j (ascending) and w_ij.
struct ContactWeights {
  std::vector<std::uint32_t> start{0};  // row i: entries start[i] .. start[i + 1]
  std::vector<std::uint32_t> neighbor;
  std::vector<double> weight;

  std::size_t cells() const { return start.size() - 1; }
  std::size_t neighbors_of(std::size_t i) const { return start[i + 1] - start[i]; }
  double row_sum(std::size_t i) const {
    double s = 0.0;
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) s += weight[k];
    return s;
  }
};

// Eqs. 23-24 for contact elements at `position` belonging to cells `cell` (< cells). For element
// alpha of cell i, N_alpha = the contact elements of other cells within `radius` (per element;
// a pair is within reach when closer than the larger of its two radii), n_alpha = |N_alpha|, and
//   w_ij = (1 / A_i) sum_{alpha in i} sum_{beta in N_alpha, beta in j} n_beta / sum_{gamma in N_alpha} n_gamma,
// A_i = the number of alpha in i with a non-empty N_alpha. Eq. 24 as printed has no 1 / A_i and its
// weights sum to A_i; with it every row with a contact sums to 1, so <x>_i is an average and a
// uniform state stays a steady state whatever a cell's number of contacts (docs/model.md). On a
// regular lattice of one-element cells with six neighbours within reach, every w_ij = 6/36 = 1/6.
ContactWeights contact_weights(const std::vector<Vec3>& position, const std::vector<std::uint32_t>& cell,
                               const std::vector<double>& radius, std::size_t cells, const Box& box);

// The contact elements of a system: its live SCEs flagged membrane, and the single SCE of a cell
// that has only one; then contact_weights with radius[type] for each element (m).
ContactWeights membrane_contact_weights(const ElementStore& s, std::size_t cells, const Box& box,
                                        const std::vector<double>& radius_per_type);

// Cells (among `cells`) with more than one SCE and none flagged membrane: they cannot signal.
std::vector<CellId> cells_without_membrane(const ElementStore& s, std::size_t cells);

}  // namespace sempp::signaling
