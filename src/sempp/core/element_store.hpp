#pragma once
// Element store: structure of arrays, one column per field, all indexed by slot.
//
// Insertion appends a slot (amortised O(1)); removal marks the slot dead (O(1)) and leaves it
// in place, so every index held by the neighbour list stays valid between rebuilds. Dead slots
// exert no force (phi = 0) and are dropped when the store is compacted, which happens only at a
// neighbour-list rebuild, together with spatial sorting. Element ids are stable and never reused.
//
// Polymerization factor (Eq. 11): phi ramps linearly from its current value to a target over a
// duration T: phi(t) = from + (to - from) min(1, (t - t0)/T). Insertion ramps 0 -> 1 over T_p,
// removal 1 -> 0 (the element is then dead), swelling 1 -> phi_s > 1.
#include <cstdint>
#include <vector>

#include "sempp/core/ids.hpp"
#include "sempp/core/vec.hpp"

namespace sempp {

// phi of a linear ramp (Eq. 11) from `from` to `to` over [start, start + duration] at time t, and
// whether it has ended (a ramp of duration 0 ends at once). Shared by the native engine and
// sempp-lammps's fix sem/ramp.
struct RampPoint {
  double phi;
  bool done;
};
inline RampPoint ramp_point(double from, double to, double start, double duration, double t) {
  const double u = duration > 0.0 ? (t - start) / duration : 1.0;
  if (u >= 1.0) return {to, true};
  return {from + (to - from) * (u > 0.0 ? u : 0.0), false};
}

struct ElementInit {
  Vec3 position{};
  CellId cell = 0;
  std::uint16_t type = 0;  // cell type index (copy of the cell's type)
  ElementKind kind = ElementKind::Sce;
  double radius = 0.0;  // nucleus radius R_nuc in m (0 for an SCE)
  double drag = 0.0;    // eta_i, N s/m
  double phi = 1.0;
};

class ElementStore {
 public:
  // Columns (plain data; every column has slots() entries).
  std::vector<Vec3> position;
  std::vector<ElementId> id;
  std::vector<CellId> cell;
  std::vector<std::uint16_t> type;
  std::vector<ElementKind> kind;
  std::vector<double> radius;
  std::vector<double> drag;
  std::vector<double> phi;
  std::vector<PhiState> phi_state;
  std::vector<double> ramp_from, ramp_to, ramp_start, ramp_duration;
  std::vector<std::uint32_t> flags;
  // Cell anatomy (Sec. 2.2), as last computed by its processes: outward normal estimate (unit or
  // 0), polar distance p (Eq. 10, m), neighbour counts within R_dens (same cell, other cells).
  std::vector<Vec3> normal;
  std::vector<double> polar;
  std::vector<std::uint16_t> density_int, density_ext;
  // A force set by a process and added to the pair forces (N): the mitotic spindle (Sec. 4.3).
  std::vector<Vec3> external_force;

  // Applies f to every column, in a fixed order (permutation, resize, serialisation).
  template <class F>
  void for_each_column(F&& f) {
    f(position), f(id), f(cell), f(type), f(kind), f(radius), f(drag), f(phi), f(phi_state);
    f(ramp_from), f(ramp_to), f(ramp_start), f(ramp_duration), f(flags);
    f(normal), f(polar), f(density_int), f(density_ext), f(external_force);
  }
  template <class F>
  void for_each_column(F&& f) const {
    const_cast<ElementStore*>(this)->for_each_column([&](const auto& column) { f(column); });
  }

  std::size_t slots() const { return id.size(); }
  std::size_t live() const { return slots() - dead_; }
  std::size_t dead() const { return dead_; }
  bool alive(Slot s) const { return (flags[s] & flag::kDead) == 0; }
  ElementId next_id() const { return next_id_; }

  Slot add(const ElementInit& init);  // a new element with a fresh id
  void kill(Slot s);                  // marks dead; phi = 0 so it exerts no force

  // Keeps the listed live slots in the given order (new slot k = old slot order[k]) and drops
  // every other slot.
  void reorder(const std::vector<Slot>& order);

  // Starts a linear ramp of phi from its current value to `to` over `duration` seconds.
  void start_ramp(Slot s, PhiState state, double to, double t_start, double duration);

  // Sets phi of every ramping element for time t. Steady afterwards when the ramp is complete;
  // elements whose depolymerization ramp has reached phi = 0 are killed and appended to `killed`.
  void advance_ramps(double t, std::vector<Slot>& killed);

  // Restores the id counter and dead count after columns were loaded from a checkpoint.
  void restore_counters(ElementId next_id);

 private:
  ElementId next_id_ = 0;
  std::size_t dead_ = 0;
};

}  // namespace sempp
