#pragma once
// Cell processes: small modules with one interface, registered by name. A stage lists the
// processes that run during it; each process has its own table [processes.NAME] in the scenario,
// declared by its keys here, so adding a process is one module plus one registry line.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/engine.hpp"
#include "sempp/sim/scenario.hpp"
#include "sempp/sim/schema.hpp"

namespace sempp {

// Whole-system and per-cell observables (built-in columns first, then the processes').
struct Observation {
  std::vector<std::pair<std::string, double>> system;  // time, stage, cells, elements, mean_rg, ...
  struct CellRow {
    CellId cell;
    int type;
    std::uint32_t elements;
    Vec3 centroid;
    double rg;
    double phi_sum;  // sum of phi over the cell's elements (element count, counting ramps)
    std::vector<double> extra;  // values of cell_columns
  };
  std::vector<CellRow> cells;
  std::vector<std::string> cell_columns;  // extra per-cell columns, from processes

  void add_system(std::string name, double value) { system.emplace_back(std::move(name), value); }
  template <class F>  // value(CellId) for every row
  void add_cell_column(std::string name, F value) {
    cell_columns.push_back(std::move(name));
    for (CellRow& r : cells) r.extra.push_back(value(r.cell));
  }
};

// What a process sees of its run (Simulation provides it): the engine with its operations, the
// scenario as data, the scaled parameters (Eq. 6, per cell type), the clock of the current stage
// and the event log; not the run loop, the observers or the saved state.
class ProcessContext {
 public:
  virtual ~ProcessContext() = default;
  virtual Engine& engine() = 0;
  virtual const Engine& engine() const = 0;
  virtual const Scenario& scenario() const = 0;
  virtual const std::vector<potentials::ScaledParams>& scaled() const = 0;
  virtual const std::vector<CellId>& grow_cells() const = 0;  // cells created with shape = "grow"
  virtual std::size_t stage() const = 0;                      // index of the current stage
  virtual std::uint64_t stage_step() const = 0;               // steps taken in it
  virtual std::uint64_t stage_steps(std::size_t k) const = 0;  // steps of stage k
  // True at the steps of the current stage that fall on `interval` (s); every step for 0.
  virtual bool due_now(double interval) const = 0;
  // Told to the user after the processes of the current step ("creep: top layer detached").
  virtual void report_event(std::string text) = 0;
};

class Process {
 public:
  virtual ~Process() = default;
  // Before a fresh run starts (Simulation::check_start, not on resume): InputError for a state
  // the process cannot work from (cell_cycle: a cell without a nucleus).
  virtual void check_start(const ProcessContext&) const {}
  // At the start of a stage that lists the process (not when a run resumes mid-stage).
  virtual void begin_stage(ProcessContext&) {}
  // Before every step of such a stage.
  virtual void step(ProcessContext& sim) = 0;
  // Complete state, for exact checkpoints.
  virtual std::string save() const { return {}; }
  virtual void load(std::string_view) {}
  // Extra columns for observables.csv and cells.csv (Observation::add_*); the names must not
  // change during a run.
  virtual void observe(const ProcessContext&, Observation&) const {}
};

struct ProcessInfo {
  std::string name;
  std::string doc;
  std::vector<KeySpec> keys;  // paths relative to [processes.NAME]
  std::unique_ptr<Process> (*make)(const ProcessConfig& config, ProcessContext& sim);
};

// Every process sempp knows, in a fixed order.
const std::vector<ProcessInfo>& process_registry();
const ProcessInfo* find_process(const std::string& name);

// `c` with every key of `info` it lacks set to the key's declared default; keys declared without a
// default stay absent. The scenario reader fills defaults the same way; Simulation applies this to
// every process's table (also to a Scenario built in code).
ProcessConfig with_defaults(const ProcessInfo& info, ProcessConfig c);

// Typed access to a validated ProcessConfig with its defaults (the schema guarantees kinds). A key
// declared with a default is always there: config_number and config_integer throw RuntimeError
// naming the key when it is not. A key declared without one may be absent: config_optional.
double config_number(const ProcessConfig& c, const std::string& key);
std::optional<double> config_optional(const ProcessConfig& c, const std::string& key);
std::int64_t config_integer(const ProcessConfig& c, const std::string& key);
bool config_has(const ProcessConfig& c, const std::string& key);

}  // namespace sempp
