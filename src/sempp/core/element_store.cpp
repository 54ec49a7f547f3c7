#include "sempp/core/element_store.hpp"

#include <algorithm>

namespace sempp {

Slot ElementStore::add(const ElementInit& init) {
  const Slot s = static_cast<Slot>(slots());
  position.push_back(init.position);
  id.push_back(next_id_++);
  cell.push_back(init.cell);
  type.push_back(init.type);
  kind.push_back(init.kind);
  radius.push_back(init.radius);
  drag.push_back(init.drag);
  phi.push_back(init.phi);
  phi_state.push_back(PhiState::Steady);
  ramp_from.push_back(init.phi);
  ramp_to.push_back(init.phi);
  ramp_start.push_back(0.0);
  ramp_duration.push_back(0.0);
  flags.push_back(0);
  normal.push_back(Vec3{});
  polar.push_back(0.0);
  external_force.push_back(Vec3{});
  density_int.push_back(0);
  density_ext.push_back(0);
  return s;
}

void ElementStore::kill(Slot s) {
  if (!alive(s)) return;
  flags[s] |= flag::kDead;
  phi[s] = 0.0;
  phi_state[s] = PhiState::Steady;
  ++dead_;
}

void ElementStore::reorder(const std::vector<Slot>& order) {
  for_each_column([&](auto& column) {
    std::remove_reference_t<decltype(column)> sorted;
    sorted.reserve(order.size());
    for (Slot s : order) sorted.push_back(column[s]);
    column.swap(sorted);
  });
  dead_ = static_cast<std::size_t>(std::count_if(flags.begin(), flags.end(),
                                                 [](std::uint32_t f) { return f & flag::kDead; }));
}

void ElementStore::start_ramp(Slot s, PhiState state, double to, double t_start, double duration) {
  phi_state[s] = state;
  ramp_from[s] = phi[s];
  ramp_to[s] = to;
  ramp_start[s] = t_start;
  ramp_duration[s] = duration;
  if (duration <= 0.0) phi[s] = to;  // an instantaneous ramp; advance_ramps finishes it
}

void ElementStore::advance_ramps(double t, std::vector<Slot>& killed) {
  const std::size_t n = slots();
  for (std::size_t i = 0; i < n; ++i) {
    if (phi_state[i] == PhiState::Steady) continue;
    const RampPoint p = ramp_point(ramp_from[i], ramp_to[i], ramp_start[i], ramp_duration[i], t);
    phi[i] = p.phi;
    if (!p.done) continue;
    const bool removal = phi_state[i] == PhiState::Depolymerizing && ramp_to[i] == 0.0;
    phi_state[i] = PhiState::Steady;
    if (removal) {
      kill(static_cast<Slot>(i));
      killed.push_back(static_cast<Slot>(i));
    }
  }
}

void ElementStore::restore_counters(ElementId next_id) {
  next_id_ = next_id;
  dead_ = static_cast<std::size_t>(std::count_if(flags.begin(), flags.end(),
                                                 [](std::uint32_t f) { return f & flag::kDead; }));
}

}  // namespace sempp
