// libFuzzer target: scenario text -> TOML parser -> schema validation and resolution -> derived
// engine parameters and pre-run checks, as `sempp check` runs them. Bad input must end in
// InputError or RuntimeError (a one-line message); anything else (another exception, a crash, a
// sanitizer report) is a finding. A scenario that resolves must resolve to itself again from its
// resolved TOML (what a run writes as scenario.toml and `sempp run` reads back).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sempp/core/error.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

namespace {
// Large systems are valid input but not what this target explores: keep each case cheap.
int elements_of(const Scenario& s, const std::string& type, const std::optional<int>& n) {
  for (const CellTypeDef& t : s.types)
    if (t.name == type) return n.value_or(t.elements);
  return 0;
}
bool small(const Scenario& s) {
  double elements = 0;
  for (const CellDef& c : s.cells) elements += elements_of(s, c.type, c.elements);
  for (const LatticeDef& l : s.lattices)
    elements += double(l.count[0]) * l.count[1] * l.count[2] * elements_of(s, l.type, l.elements);
  return elements <= 2000;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const io::LoadedScenario loaded = io::resolve_scenario(io::parse_toml(text, "fuzz.toml"), "fuzz.toml");
    const std::string again = io::to_toml_text(loaded.resolved);
    const io::LoadedScenario reread = io::resolve_scenario(io::parse_toml(again, "resolved.toml"), "resolved.toml");
    if (io::to_json_text(reread.resolved) != io::to_json_text(loaded.resolved)) __builtin_trap();
    if (!small(loaded.scenario) || loaded.scenario.initial_checkpoint) return 0;
    std::vector<potentials::ScaledParams> scaled;
    (void)engine_config(loaded.scenario, scaled);
    Simulation sim(loaded.scenario);
    (void)sim.check_start();
  } catch (const InputError&) {
  } catch (const RuntimeError&) {
  }
  return 0;
}
