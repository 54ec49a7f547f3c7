#include "sempp/sim/process.hpp"

#include "sempp/core/error.hpp"
#include "sempp/sim/processes/anatomy.hpp"
#include "sempp/sim/processes/cell_cycle.hpp"
#include "sempp/sim/processes/creep.hpp"
#include "sempp/sim/processes/growth.hpp"
#include "sempp/sim/processes/juxtacrine.hpp"
#include "sempp/sim/processes/remodeling.hpp"

namespace sempp {

const std::vector<ProcessInfo>& process_registry() {
  static const std::vector<ProcessInfo> registry = {
      growth_process_info(),
      nucleus_process_info(),
      membrane_process_info(),
      density_process_info(),
      polarity_process_info(),
      migration_process_info(),
      remodeling_process_info(),
      cell_pair_process_info(),
      cell_cycle_process_info(),
      juxtacrine_process_info(),
      creep_process_info(),
  };
  return registry;
}

const ProcessInfo* find_process(const std::string& name) {
  for (const ProcessInfo& p : process_registry())
    if (p.name == name) return &p;
  return nullptr;
}

ProcessConfig with_defaults(const ProcessInfo& info, ProcessConfig c) {
  for (const KeySpec& k : info.keys)
    if (k.default_value && !c.count(k.path)) c.emplace(k.path, *k.default_value);
  return c;
}

bool config_has(const ProcessConfig& c, const std::string& key) { return c.count(key) > 0; }

std::optional<double> config_optional(const ProcessConfig& c, const std::string& key) {
  const auto it = c.find(key);
  if (it == c.end()) return std::nullopt;
  if (const auto* d = std::get_if<double>(&it->second)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*i);
  throw RuntimeError("process key " + key + " is not a number");
}

double config_number(const ProcessConfig& c, const std::string& key) {
  const std::optional<double> v = config_optional(c, key);
  if (!v) throw RuntimeError("process key " + key + " is missing (its table was not filled with its defaults)");
  return *v;
}

std::int64_t config_integer(const ProcessConfig& c, const std::string& key) {
  const auto it = c.find(key);
  if (it == c.end()) throw RuntimeError("process key " + key + " is missing (its table was not filled with its defaults)");
  if (const auto* i = std::get_if<std::int64_t>(&it->second)) return *i;
  throw RuntimeError("process key " + key + " is not an integer");
}

}  // namespace sempp
