#pragma once
// Execution of a scenario: builds the engine and the initial state, then runs the stages in
// order. Output, checkpoints and progress are left to a RunObserver (io/), so nothing here
// touches files.
//
// At a step of a stage, in order: processes, frame and observables if due, checkpoint if due,
// engine step. Frames and observables are due at the first and last step of a stage and every
// interval; checkpoints every interval and at the end of each stage. Before a checkpoint the
// neighbour lists are rebuilt, so a run resumed from it repeats the uninterrupted run exactly.
// The observer may stop the run once a step, between the two halves of the engine step
// (RunObserver::stop).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/engine.hpp"
#include "sempp/sim/process.hpp"
#include "sempp/sim/scenario.hpp"

namespace sempp {

class Simulation;

struct RunObserver {
  virtual ~RunObserver() = default;
  virtual void stage_begin(const Simulation&) {}
  virtual void stage_end(const Simulation&) {}
  virtual void frame(const Simulation&) {}
  virtual void observables(const Simulation&) {}
  virtual void checkpoint(const Simulation&) {}
  virtual void progress(const Simulation&) {}  // every step; cheap
  // Something a process found worth telling the user (a rupture, ...), at the current time.
  virtual void event(const Simulation&, const std::string& /*text*/) {}
  // Polled once a step: true stops the run there, after a checkpoint (Simulation::run returns
  // false). `exact`: a run resumed from that checkpoint repeats the uninterrupted run bit for bit
  // (the lists were just rebuilt in full, or a checkpoint was due at this step anyway); elsewhere
  // the checkpoint's own rebuild of the lists moves the last bits of what follows.
  virtual bool stop(const Simulation&, bool /*exact*/) { return false; }
  virtual void stopped(const Simulation&, bool /*exact*/) {}
};

class Simulation final : public ProcessContext {
 public:
  // initial_state: a saved state (Simulation::save_state) whose elements and cells start the run,
  // before the scenario's own cells are added (the scenario's [initial] checkpoint).
  explicit Simulation(Scenario scenario, std::string_view initial_state = {});

  const Scenario& scenario() const override { return scenario_; }
  Engine& engine() override { return *engine_; }
  const Engine& engine() const override { return *engine_; }
  const std::vector<potentials::ScaledParams>& scaled() const override { return scaled_; }
  const std::vector<CellId>& grow_cells() const override { return grow_cells_; }

  std::size_t stage() const override { return stage_; }
  std::uint64_t stage_step() const override { return stage_step_; }
  std::uint64_t stage_steps(std::size_t k) const override;
  bool finished() const { return stage_ >= scenario_.stages.size(); }
  std::uint64_t frames_written() const { return frames_; }
  bool has_process(const std::string& name) const;
  // True at the steps of the current stage that fall on `interval` (s); every step for 0.
  bool due_now(double interval) const override { return interval <= 0.0 || due(interval, stage_step_); }

  // Runs to the end of the protocol (or from where a loaded state stopped): true; false when the
  // observer stopped it (RunObserver::stop).
  bool run(RunObserver& observer);

  Observation observe() const;

  // Reported to the observer after the processes of the current step ("creep: top layer detached").
  void report_event(std::string text) override { events_.push_back(std::move(text)); }

  // Checks what would fail at the first step (box too small for the cutoff, elements behind a wall
  // of the current stage, a time step far above the stability limit, a state a process cannot
  // start from (Process::check_start, not on resume): InputError) so that it is reported as bad
  // input before a run starts. Returns warnings (a time step above the stability
  // estimate; fully polymerized elements at the same position in a state not resumed).
  std::vector<std::string> check_start();

  // Complete state (engine, clock, stage position, processes) as bytes; load_state restores it.
  std::string save_state() const;
  void load_state(std::string_view bytes);

 private:
  void build_engine();
  void build_initial_state(std::string_view initial_state);
  void read_state(std::string_view bytes, bool elements_only);
  void apply_stage_settings();
  void apply_constraints();
  bool due(double interval, std::uint64_t step) const;

  Scenario scenario_;
  std::vector<potentials::ScaledParams> scaled_;
  std::unique_ptr<Engine> engine_;
  std::vector<std::unique_ptr<Process>> processes_;  // by registry order, one per configured name
  std::vector<std::string> process_names_;
  std::vector<CellId> grow_cells_;
  std::size_t stage_ = 0;
  std::uint64_t stage_step_ = 0;
  std::uint64_t frames_ = 0;
  bool resumed_ = false;
  std::vector<std::string> events_;  // reported, not yet passed to the observer
  std::vector<ElementId> completed_copies_;  // initial state: copies whose insertion ramp read_state completed
};

// Engine parameters a scenario implies (for `sempp check` and tests).
EngineConfig engine_config(const Scenario& s, std::vector<potentials::ScaledParams>& scaled);
std::vector<potentials::ScaledParams> scaled_parameters(const Scenario& s);  // Eq. 6 per cell type
// A wall of the scenario with its law in SI units (epsilon, sigma, cutoff scaled by its reference type).
Wall wall_of(const WallDef& w, const Scenario& s, const std::vector<potentials::ScaledParams>& scaled);
// The pair laws, with the intra- or inter-cell laws switched off (u0 = 0) when asked.
PairTable pair_table(const Scenario& s, const std::vector<potentials::ScaledParams>& scaled, bool intra_on,
                     bool inter_on);

}  // namespace sempp
