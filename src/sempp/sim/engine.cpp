#include "sempp/sim/engine.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <utility>

#include "sempp/core/error.hpp"
#include "sempp/neighbors/cell_grid.hpp"
#include "sempp/sim/guards.hpp"

namespace sempp {

Engine::Engine(EngineConfig config) : config_(std::move(config)), list_(config_.skin) {
  require(config_.dt > 0.0, "dt", "> 0 s", config_.dt);
  require(config_.skin >= 0.0, "skin", ">= 0 m", config_.skin);
  require(config_.max_step >= 0.0, "largest step displacement", ">= 0 m", config_.max_step);
  require(static_cast<int>(config_.sce_drag.size()) == config_.pairs.types(), "number of SCE drag values",
          "equal to the number of cell types", static_cast<double>(config_.sce_drag.size()));
  for (double eta : config_.sce_drag) require(eta > 0.0, "drag", "> 0 N s/m", eta);
}

CellId Engine::add_cell(std::uint16_t type) {
  require(type < config_.pairs.types(), "cell type index", "< number of types", type);
  return cells.create(type);
}

Slot Engine::add_element(const ElementInit& init) {
  require(init.cell < cells.size(), "cell id", "an existing cell", init.cell);
  require(init.drag > 0.0, "element drag", "> 0 N s/m", init.drag);
  require(init.phi >= 0.0, "phi", ">= 0", init.phi);
  ElementInit e = init;
  e.type = cells[init.cell].type;
  const Slot s = elements.add(e);
  ++cells[init.cell].elements;
  rebuild_requested_ = true;
  return s;
}

Slot Engine::insert_copy(Slot parent, double ramp_duration) {
  require(elements.alive(parent), "parent element", "a live element", parent);
  ElementInit e;
  e.position = elements.position[parent];
  e.cell = elements.cell[parent];
  e.type = elements.type[parent];
  e.kind = elements.kind[parent];
  e.radius = elements.radius[parent];
  e.drag = elements.drag[parent];
  e.phi = 0.0;
  const Slot child = elements.add(e);
  elements.flags[child] = elements.flags[parent] & ~flag::kDead;
  elements.normal[child] = elements.normal[parent];
  elements.polar[child] = elements.polar[parent];
  elements.density_int[child] = elements.density_int[parent];
  elements.density_ext[child] = elements.density_ext[parent];
  elements.start_ramp(child, PhiState::Polymerizing, 1.0, time(), ramp_duration);
  ++cells[e.cell].elements;
  if (!rebuild_requested_ && !list_.add_copy(parent, child, elements, config_.pairs)) rebuild_requested_ = true;
  return child;
}

void Engine::begin_removal(Slot s, double ramp_duration) {
  require(elements.alive(s), "element to remove", "a live element", s);
  elements.start_ramp(s, PhiState::Depolymerizing, 0.0, time(), ramp_duration);
}

void Engine::remove_now(Slot s) {
  if (!elements.alive(s)) return;
  elements.kill(s);
  --cells[elements.cell[s]].elements;
}

void Engine::move_to_cell(Slot s, CellId c) {
  require(elements.alive(s), "element to move", "a live element", s);
  require(c < cells.size() && cells[c].alive, "cell id", "a live cell", c);
  require(cells[c].type == elements.type[s], "cell of the element", "a cell of the element's type", c);
  --cells[elements.cell[s]].elements;
  ++cells[c].elements;
  elements.cell[s] = c;
  rebuild_requested_ = true;
}

void Engine::set_pair_table(PairTable pairs) {
  require(pairs.types() == config_.pairs.types(), "number of cell types of the new pair table",
          "the engine's number of types", pairs.types());
  bool same_reach = true;
  for (int a = 0; a < pairs.types(); ++a)
    for (int b = 0; b < pairs.types(); ++b) same_reach = same_reach && pairs.reach(a, b) == config_.pairs.reach(a, b);
  config_.pairs = std::move(pairs);
  if (!same_reach) rebuild_requested_ = true;
}

void Engine::set_dt(double dt) {
  require(dt > 0.0, "dt", "> 0 s", dt);
  if (dt == config_.dt) return;  // keep the clock's origin: t is then the same in a resumed run
  time_origin_ = time();
  step_origin_ = step_;
  config_.dt = dt;
}

void Engine::restore_clock(std::uint64_t step, std::uint64_t step_origin, double time_origin, double dt) {
  require(dt > 0.0, "dt", "> 0 s", dt);
  config_.dt = dt;
  step_ = step;
  step_origin_ = step_origin;
  time_origin_ = time_origin;
}

void Engine::check_box() const {
  const Box& box = config_.box;
  for (int a = 0; a < box.dim; ++a) {
    if (!box.periodic(a)) continue;
    double cap = 1.0, radius = 0.0;
    for (std::size_t i = 0; i < elements.slots(); ++i) {
      if (!elements.alive(static_cast<Slot>(i))) continue;
      cap = std::max(cap, neighbors::phi_cap(elements.phi[i]));
      if (elements.kind[i] == ElementKind::Nucleus) radius = std::max(radius, elements.radius[i]);
    }
    const double range = 2.0 * radius + config_.pairs.max_reach() * cap * cap + config_.skin;
    if (box.length(a) < 2.0 * range) {
      std::ostringstream msg;
      msg << "periodic box length along axis " << "xyz"[a] << " (" << box.length(a)
          << " m) must be at least twice the interaction range plus skin (" << 2.0 * range << " m)";
      throw InputError(msg.str());
    }
  }
}

void Engine::full_rebuild() {
  const Box& box = config_.box;
  for (auto& x : elements.position) x = box.wrap(x);
  // Compact (drop dead slots) and sort by bin, so neighbours sit close in memory.
  neighbors::CellGrid grid;
  grid.build(elements.position, box, config_.pairs.max_reach() + config_.skin,
             [&](Slot i) { return elements.alive(i); });
  elements.reorder(grid.members());
  check_box();
  list_.build(elements, config_.pairs, box);
  rebuild_requested_ = false;
}

void Engine::refresh_lists() {
  const bool too_many_dead = elements.dead() > elements.slots() / 10;
  // Up to 1 % of the elements re-listed one by one (insertions included) before a full rebuild
  // compacts and sorts the store again.
  const std::size_t max_off_grid = elements.slots() / 100 + 16;
  if (rebuild_requested_ || too_many_dead ||
      (list_.needs_rebuild(elements) && !list_.relist_moved(elements, config_.pairs, config_.box, max_off_grid)))
    full_rebuild();
  else if (list_.long_dirty())
    list_.build_long(elements, config_.pairs, config_.box);
}

void Engine::compute_forces() {
  refresh_lists();
  pair_forces();
}

void Engine::pair_forces() {
  sempp::compute_forces(elements, list_, force_field(), config_.box, force_, force_work_);
  if (has_external_force_)
    for (Slot i = 0; i < elements.slots(); ++i) force_[i] += elements.external_force[i];
}

void Engine::rescan_external_forces() {
  has_external_force_ = false;
  for (const Vec3& f : elements.external_force) has_external_force_ = has_external_force_ || norm2(f) > 0.0;
}

void Engine::clear_external_forces() {
  std::fill(elements.external_force.begin(), elements.external_force.end(), Vec3{});
  has_external_force_ = false;
}

void Engine::set_external_force(Slot s, const Vec3& f) {
  elements.external_force[s] = f;
  if (norm2(f) > 0.0) has_external_force_ = true;
}

double Engine::potential_energy() {
  refresh_lists();
  return sempp::potential_energy(elements, list_, force_field(), config_.box);
}

double Engine::stable_time_step() {
  refresh_lists();
  return sempp::stable_time_step(elements, list_, force_field(), config_.box);
}

void Engine::step() {
  begin_step();
  end_step();
}

bool Engine::begin_step() {
  killed_.clear();
  elements.advance_ramps(time(), killed_);
  for (Slot s : killed_) --cells[elements.cell[s]].elements;
  const std::size_t builds = list_.builds();
  refresh_lists();
  return list_.builds() != builds;
}

void Engine::end_step() {
  pair_forces();
  const bool judge_moves = config_.max_step > 0.0;
  if (judge_moves) before_ = elements.position;  // the step-displacement guard compares with these
  const StepResult moved = brownian_step(elements, force_, config_.box, config_.noise, config_.sce_drag,
                                         {config_.seed, step_, config_.dt});
  last_max_displacement_ = moved.max_displacement;
  if (moved.max_displacement > 0.0) ++moving_steps_;
  const Slot bad = moved.bad;
  if (bad != kNoSlot) {
    // An element that already had a non-finite position (corrupted input) spreads NaN forces to its
    // neighbours: name it rather than the first neighbour.
    Slot culprit = bad;
    for (Slot i = 0; i < elements.slots(); ++i)
      if (elements.alive(i) && !is_finite(elements.position[i])) {
        culprit = i;
        break;
      }
    const Vec3 x = elements.position[culprit], f = force_[culprit];
    std::ostringstream msg;
    msg << "non-finite position at step " << step_ << " (t = " << time() << " s): element " << elements.id[culprit]
        << " of cell " << elements.cell[culprit] << " at (" << x.x << ", " << x.y << ", " << x.z << ") m, force ("
        << f.x << ", " << f.y << ", " << f.z << ") N";
    throw GuardError(msg.str());
  }
  ++step_;
  if (judge_moves && moved.max_displacement > config_.max_step) {
    const Move m = longest_unexplained_move(elements, before_, list_, config_.box, config_.max_step,
                                            0.5 * smallest_r_eq(), time() - config_.dt,
                                            config_.dt);
    if (m.slot == kNoSlot) return;  // copies separating from their parents
    const Slot i = m.slot;
    const double r_eq = config_.pairs.intra(elements.type[i]).r_eq;
    std::ostringstream msg;
    msg << "element " << elements.id[i] << " of cell " << elements.cell[i] << " moved " << m.distance
        << " m (" << m.distance / r_eq << " r_eq) in step " << step_ - 1 << " (t = " << time() - config_.dt
        << " s): more than the largest step allowed, " << config_.max_step << " m (system.max_step_displacement); dt = "
        << config_.dt << " s is too large for ";
    // Which moved it: the drift (dt / eta) |F| or the noise, rms sqrt(2 d D dt) (Eq. 5).
    const double eta = elements.drag[i];
    const double D = diffusion_coefficient(config_.noise, eta, config_.sce_drag[elements.type[i]]);
    const double noise_step = std::sqrt(2.0 * config_.box.dim * D * config_.dt);
    if (noise_step > config_.dt / eta * norm(force_[i]))
      msg << "the noise there: its rms step sqrt(2 d D dt) = " << noise_step << " m (D = " << D
          << " m^2/s) outweighs the forces' (lower the temperature or diffusion, or dt)";
    else
      msg << "the forces there";
    throw GuardError(msg.str());
  }
}

double Engine::smallest_r_eq() const {
  double r = std::numeric_limits<double>::infinity();
  for (int t = 0; t < config_.pairs.types(); ++t) r = std::min(r, config_.pairs.intra(t).r_eq);
  return r;
}

void Engine::hold_step() {
  killed_.clear();
  elements.advance_ramps(time(), killed_);
  for (Slot s : killed_) --cells[elements.cell[s]].elements;
  last_max_displacement_ = 0.0;
  ++step_;
}

void Engine::run(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) step();
}

}  // namespace sempp
