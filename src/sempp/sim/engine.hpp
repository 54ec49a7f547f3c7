#pragma once
// The engine: the state of a system (elements, cells, box) and the step that advances it.
//
// One step at time t:  phi ramps set for t  ->  neighbour lists rebuilt if needed  ->  forces at t
//                      ->  Brownian step (Eq. 5)  ->  t + dt.
// Time is t = t_0 + (step - step_0) dt, computed from integers, so a resumed run sees the same
// times. Slots change when the store is compacted and sorted at a rebuild: hold element ids, not
// slots, across steps.
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/cell_table.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/forces/forces.hpp"
#include "sempp/potentials/pair_table.hpp"
#include "sempp/forces/wall.hpp"
#include "sempp/integrate/brownian.hpp"
#include "sempp/neighbors/verlet_list.hpp"

namespace sempp {

struct EngineConfig {
  Box box{};
  PairTable pairs{};
  std::vector<double> sce_drag;  // eta of an SCE, per cell type (N s/m)
  std::vector<Wall> walls;
  Noise noise{};
  double dt = 1e-3;    // s
  double skin = 0.0;   // m, Verlet skin (0.3 r_eq is a good default)
  std::uint64_t seed = 1;
  // m: a step in which an element moves farther throws GuardError (0: unchecked). In units of r_eq
  // this is the scenario's system.max_step_displacement.
  double max_step = 0.0;
};

class Engine {
 public:
  explicit Engine(EngineConfig config);

  ElementStore elements;
  CellTable cells;

  // --- building and changing the system ---
  CellId add_cell(std::uint16_t type);
  // An element at an arbitrary position (forces a neighbour-list rebuild).
  Slot add_element(const ElementInit& init);
  // Polymerization (Eq. 11): a copy of `parent` at its exact position, phi ramped 0 -> 1 over
  // ramp_duration (T_p). Cheap: the neighbour list is updated in place.
  Slot insert_copy(Slot parent, double ramp_duration);
  // Depolymerization: phi ramped to 0 over ramp_duration with F_p2 (Eq. 14), then removed.
  void begin_removal(Slot s, double ramp_duration);
  void remove_now(Slot s);
  // Reassigns an element to another cell (division); the lists are rebuilt (intra/inter laws change).
  void move_to_cell(Slot s, CellId c);
  // A force added to the pair forces of element s (N) until set again (ElementStore::external_force).
  void set_external_force(Slot s, const Vec3& f);
  // After the store was loaded from a checkpoint: whether any external force is set.
  void rescan_external_forces();
  // Zeroes every external force (a stage starts: its processes set their own).
  void clear_external_forces();

  // --- running ---
  // Throws GuardError when a position would become non-finite or an element moves more than
  // config().max_step, unless a fresh insertion explains the move (sim/guards.hpp); the state is
  // then that after the step (non-finite moves not applied). step() = begin_step(), end_step().
  void step();
  // The first half of a step: phi ramps to the step's time, then the lists refreshed for the
  // current positions. True when that compacted, sorted and rebuilt them in full: the state is
  // then the one a checkpoint saves (rebuild_now), so a run may stop here and resume exactly.
  bool begin_step();
  // The second half: forces, the Brownian step, the guards.
  void end_step();
  // A step in which nothing moves (no forces, no noise); phi ramps follow the clock.
  void hold_step();
  void run(std::uint64_t steps);

  double time() const { return time_origin_ + static_cast<double>(step_ - step_origin_) * config_.dt; }
  std::uint64_t step_index() const { return step_; }
  double dt() const { return config_.dt; }
  void set_dt(double dt);

  const EngineConfig& config() const { return config_; }
  Noise& noise() { return config_.noise; }
  std::vector<Wall>& walls() { return config_.walls; }
  // Replaces the pair laws (same cell types); the lists are rebuilt when a reach changed.
  void set_pair_table(PairTable pairs);
  ForceField force_field() const { return {&config_.pairs, &config_.walls}; }

  // Forces of the last step (N), by slot; refreshed by compute_forces().
  const std::vector<Vec3>& forces() const { return force_; }
  void compute_forces();
  double potential_energy();
  double stable_time_step();  // see forces.hpp

  const neighbors::VerletList& neighbor_list() const { return list_; }
  // Largest displacement of any element in the last step (m).
  double last_max_displacement() const { return last_max_displacement_; }
  // Steps so far in which some element moved (a hold_step moves nothing): the positions changed
  // since a caller last looked when this count did.
  std::uint64_t moving_steps() const { return moving_steps_; }
  // The lists, valid for the current positions (rebuilt first if needed): for processes that
  // visit neighbours.
  const neighbors::VerletList& current_neighbor_list() {
    refresh_lists();
    return list_;
  }
  void request_rebuild() { rebuild_requested_ = true; }
  // Compacts, sorts and rebuilds the neighbour lists now (before a checkpoint).
  void rebuild_now() { full_rebuild(); }

  // Restores the clock (checkpoints).
  void restore_clock(std::uint64_t step, std::uint64_t step_origin, double time_origin, double dt);
  std::uint64_t step_origin() const { return step_origin_; }
  double time_origin() const { return time_origin_; }

 private:
  void refresh_lists();
  void full_rebuild();
  void pair_forces();  // the forces for the current lists, external forces added
  void check_box() const;
  double smallest_r_eq() const;

  EngineConfig config_;
  neighbors::VerletList list_;
  std::vector<Vec3> force_;
  ForceWorkspace force_work_;
  std::vector<Slot> killed_;
  std::uint64_t step_ = 0, step_origin_ = 0;
  double time_origin_ = 0.0;
  bool rebuild_requested_ = true;
  double last_max_displacement_ = 0.0;
  std::uint64_t moving_steps_ = 0;
  std::vector<Vec3> before_;  // positions before the step (step-displacement guard)
  bool has_external_force_ = false;  // once any was set (then every force evaluation adds the column)
};

}  // namespace sempp
