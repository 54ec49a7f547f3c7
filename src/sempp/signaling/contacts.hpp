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
// alpha of cell i, N_alpha = the contact elements of other cells within reach of alpha (a pair is
// within reach when closer than the larger of its two radii), n_alpha = |N_alpha|, and
//   w_ij = (1 / A_i) sum_{alpha in i} sum_{beta in N_alpha, beta in j} n_beta / sum_{gamma in N_alpha} n_gamma.
// Eq. 24 as printed has no 1 / A_i: its weights sum to the number of i's elements in contact.
//   Normalisation::Contacts  A_i = i's elements with a non-empty N_alpha: every row with a contact
//                            sums to 1, <x>_i is an average and a uniform state stays steady
//                            whatever a cell's contacts (the default; docs/model.md).
//   Normalisation::Membrane  A_i = all of i's contact elements: a row sums to the fraction of i's
//                            membrane in contact (f_ni of Eq. 19 read as a membrane fraction); cells
//                            with free membrane see less of their neighbours.
// On a regular lattice of one-element cells with six neighbours within reach, w_ij = 6/36 = 1/6.
enum class Normalisation { Contacts, Membrane };
ContactWeights contact_weights(const std::vector<Vec3>& position, const std::vector<std::uint32_t>& cell,
                               const std::vector<double>& radius, std::size_t cells, const Box& box,
                               Normalisation norm = Normalisation::Contacts);

// The contact elements of a system: its live SCEs flagged membrane, and the single SCE of a cell
// that has only one; then contact_weights with radius[type] for each element (m).
ContactWeights membrane_contact_weights(const ElementStore& s, std::size_t cells, const Box& box,
                                        const std::vector<double>& radius_per_type, Normalisation norm);

// Cells (among `cells`) with more than one SCE and none flagged membrane: they cannot signal.
std::vector<CellId> cells_without_membrane(const ElementStore& s, std::size_t cells);

}  // namespace sempp::signaling
