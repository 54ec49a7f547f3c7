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

#include "sempp/sim/scenario.hpp"
#include "sempp/sim/schema.hpp"

namespace sempp {

class Simulation;
struct Observation;

class Process {
 public:
  virtual ~Process() = default;
  // At the start of a stage that lists the process (not when a run resumes mid-stage).
  virtual void begin_stage(Simulation&) {}
  // Before every step of such a stage.
  virtual void step(Simulation& sim) = 0;
  // Complete state, for exact checkpoints.
  virtual std::string save() const { return {}; }
  virtual void load(std::string_view) {}
  // Extra columns for observables.csv and cells.csv (Observation::add_*); the names must not
  // change during a run.
  virtual void observe(const Simulation&, Observation&) const {}
};

struct ProcessInfo {
  std::string name;
  std::string doc;
  std::vector<KeySpec> keys;  // paths relative to [processes.NAME]
  std::unique_ptr<Process> (*make)(const ProcessConfig& config, Simulation& sim);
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
