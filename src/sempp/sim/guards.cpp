#include "sempp/sim/guards.hpp"

#include <cmath>
#include <sstream>

#include "sempp/core/error.hpp"

namespace sempp {

StepVerdict judge_time_step(double dt, const TimeStepLimits& limits) {
  if (dt > limits.pair) return StepVerdict::Refuse;
  if (dt > limits.packed) return StepVerdict::Warn;
  return StepVerdict::Ok;
}

std::string time_step_message(const std::string& where, double dt, const TimeStepLimits& l,
                              const std::vector<std::string>& type_names) {
  std::ostringstream law;
  if (l.intra) law << "intra-cell law of \"" << type_names[l.type_a] << "\"";
  else law << "inter-cell law \"" << type_names[l.type_a] << "\"-\"" << type_names[l.type_b] << "\"";
  law << ": k = |dF/dr|(r_eq) = " << format_double(l.stiffness) << " N/m, 1/eta_a + 1/eta_b = "
      << format_double(l.mobility) << " m/(N s)";
  std::ostringstream o;
  o << where << " = " << format_double(dt) << " s is ";
  if (judge_time_step(dt, l) == StepVerdict::Refuse)
    o << "far above the stable time step: an isolated pair of elements at r_eq already diverges for dt > 2 / (k (1/eta_a "
         "+ 1/eta_b)) = "
      << format_double(l.pair) << " s (" << law.str() << "); the estimate for close-packed elements is "
      << format_double(l.packed) << " s";
  else
    o << "above the estimated stable time step " << format_double(l.packed) << " s of close-packed elements ("
      << law.str() << "; an isolated pair diverges above " << format_double(l.pair)
      << " s); the run may become unstable";
  return o.str();
}

std::vector<std::pair<Slot, Slot>> coincident_pairs(const ElementStore& s, const neighbors::VerletList& list,
                                                    const Box& box, double tolerance) {
  auto settled = [&](Slot i) { return s.alive(i) && s.phi_state[i] == PhiState::Steady && s.phi[i] >= 1.0; };
  auto close = [&](Slot i, Slot j) { return norm2(box.minimum_image(s.position[i] - s.position[j])) <= tolerance * tolerance; };
  std::vector<std::pair<Slot, Slot>> out;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!settled(i)) continue;
    const Slot* row = list.row(i);
    for (std::uint32_t k = 0; k < list.row_size(i); ++k)
      if (const Slot j = row[k]; j > i && settled(j) && close(i, j)) out.emplace_back(i, j);
  }
  for (const auto& [a, b] : list.long_pairs())
    if (settled(a) && settled(b) && close(a, b)) out.emplace_back(std::min(a, b), std::max(a, b));
  return out;
}

Move longest_unexplained_move(const ElementStore& s, const std::vector<Vec3>& before, const neighbors::VerletList& list,
                              const Box& box, double limit, double overlap, double t, double dt) {
  auto fresh_copy = [&](Slot j) {
    return s.alive(j) && s.ramp_from[j] == 0.0 && s.ramp_to[j] > 0.0 &&
           t - s.ramp_start[j] < s.ramp_duration[j] + kInsertionSettleSteps * dt;
  };
  auto explained = [&](Slot i) {
    const Slot* row = list.row(i);
    for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
      const Slot j = row[k];
      if ((fresh_copy(i) || fresh_copy(j)) && norm2(box.minimum_image(before[i] - before[j])) < overlap * overlap)
        return true;
    }
    return false;
  };
  Move out;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i)) continue;
    const double d = norm(box.minimum_image(s.position[i] - before[i]));
    if (d > limit && d > out.distance && !explained(i)) out = {i, d};
  }
  return out;
}

std::string invalid_state(const ElementStore& s, const CellTable& cells, std::size_t types) {
  auto finite = [](double v) { return std::isfinite(v); };
  for (std::size_t i = 0; i < s.slots(); ++i) {
    std::ostringstream who;
    who << "element " << s.id[i] << " (slot " << i << ", cell " << s.cell[i] << ")";
    auto bad = [&](const std::string& what) { return who.str() + ": " + what; };
    if (s.cell[i] >= cells.size()) return bad("its cell does not exist (" + std::to_string(cells.size()) + " cells)");
    if (s.type[i] >= types) return bad("cell type index " + std::to_string(s.type[i]) + " does not exist");
    if (s.id[i] >= s.next_id()) return bad("id not below the next id " + std::to_string(s.next_id()));
    if (static_cast<unsigned>(s.kind[i]) > static_cast<unsigned>(ElementKind::Nucleus)) return bad("invalid kind");
    if (static_cast<unsigned>(s.phi_state[i]) > static_cast<unsigned>(PhiState::Depolymerizing))
      return bad("invalid polymerization state");
    if ((s.flags[i] & flag::kDead) != 0) continue;  // dead slots are dropped at the next rebuild
    if (!is_finite(s.position[i])) return bad("non-finite position");
    if (!(finite(s.drag[i]) && s.drag[i] > 0.0)) return bad("drag must be finite and > 0");
    if (!(finite(s.radius[i]) && s.radius[i] >= 0.0)) return bad("radius must be finite and >= 0");
    if (!(finite(s.phi[i]) && s.phi[i] >= 0.0)) return bad("phi must be finite and >= 0");
    if (!(finite(s.ramp_from[i]) && finite(s.ramp_to[i]) && s.ramp_to[i] >= 0.0 && finite(s.ramp_start[i]) &&
          finite(s.ramp_duration[i]) && s.ramp_duration[i] >= 0.0))
      return bad("invalid phi ramp");
    if (!is_finite(s.normal[i]) || !finite(s.polar[i]) || !is_finite(s.external_force[i]))
      return bad("non-finite anatomy or external force");
  }
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const Cell& row = cells.rows[c];
    if (row.type >= types) return "cell " + std::to_string(c) + ": cell type index " + std::to_string(row.type) + " does not exist";
    if (!is_finite(row.polarity) || !std::isfinite(row.elongation) || !finite(row.signal[0]) || !finite(row.signal[1]) ||
        !finite(row.signal[2]))
      return "cell " + std::to_string(c) + ": non-finite polarity, elongation or signal";
  }
  return "";
}

}  // namespace sempp
