#include "sempp/signaling/contacts.hpp"

#include <algorithm>
#include <map>

#include "sempp/neighbors/cell_grid.hpp"

namespace sempp::signaling {

ContactWeights contact_weights(const std::vector<Vec3>& position, const std::vector<std::uint32_t>& cell,
                               const std::vector<double>& radius, std::size_t cells, const Box& box,
                               Normalisation norm) {
  const std::size_t n = position.size();
  const double reach = n > 0 ? *std::max_element(radius.begin(), radius.end()) : 1.0;
  neighbors::CellGrid grid;
  grid.build(position, box, reach, [](Slot) { return true; });

  // Eq. 23: N_alpha, the contact elements of other cells within reach of alpha.
  std::vector<std::vector<std::uint32_t>> near(n);
  for (std::uint32_t a = 0; a < n; ++a)
    grid.for_each_near(position[a], 1, [&](Slot b) {
      if (cell[b] == cell[a]) return;
      const double r = std::max(radius[a], radius[b]);
      if (norm2(box.minimum_image(position[b] - position[a])) <= r * r) near[a].push_back(b);
    });

  // Eq. 24, each alpha's share n_beta / sum_gamma n_gamma, summed per (i, j); then / A_i.
  std::vector<std::map<std::uint32_t, double>> row(cells);
  std::vector<std::uint32_t> share(cells, 0);  // A_i
  for (std::uint32_t a = 0; a < n; ++a) {
    if (norm == Normalisation::Membrane) ++share[cell[a]];
    if (near[a].empty()) continue;
    double total = 0.0;
    for (std::uint32_t b : near[a]) total += static_cast<double>(near[b].size());
    for (std::uint32_t b : near[a]) row[cell[a]][cell[b]] += static_cast<double>(near[b].size()) / total;
    if (norm == Normalisation::Contacts) ++share[cell[a]];
  }
  ContactWeights w;
  w.start.assign(1, 0);
  for (std::size_t i = 0; i < cells; ++i) {
    for (const auto& [j, sum] : row[i]) {
      w.neighbor.push_back(j);
      w.weight.push_back(sum / static_cast<double>(share[i]));
    }
    w.start.push_back(static_cast<std::uint32_t>(w.neighbor.size()));
  }
  return w;
}

namespace {

// Live SCEs per cell.
std::vector<std::uint32_t> sce_counts(const ElementStore& s, std::size_t cells) {
  std::vector<std::uint32_t> count(cells, 0);
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i) && s.kind[i] == ElementKind::Sce) ++count[s.cell[i]];
  return count;
}

}  // namespace

ContactWeights membrane_contact_weights(const ElementStore& s, std::size_t cells, const Box& box,
                                        const std::vector<double>& radius_per_type, Normalisation norm) {
  const auto sces = sce_counts(s, cells);
  std::vector<Vec3> position;
  std::vector<std::uint32_t> cell;
  std::vector<double> radius;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i) || s.kind[i] != ElementKind::Sce) continue;
    if (!(s.flags[i] & flag::kMembrane) && sces[s.cell[i]] != 1) continue;
    position.push_back(s.position[i]);
    cell.push_back(s.cell[i]);
    radius.push_back(radius_per_type[s.type[i]]);
  }
  return contact_weights(position, cell, radius, cells, box, norm);
}

std::vector<CellId> cells_without_membrane(const ElementStore& s, std::size_t cells) {
  const auto sces = sce_counts(s, cells);
  std::vector<std::uint32_t> membrane(cells, 0);
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i) && s.kind[i] == ElementKind::Sce && (s.flags[i] & flag::kMembrane)) ++membrane[s.cell[i]];
  std::vector<CellId> out;
  for (CellId c = 0; c < cells; ++c)
    if (sces[c] > 1 && membrane[c] == 0) out.push_back(c);
  return out;
}

}  // namespace sempp::signaling
