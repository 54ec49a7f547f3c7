#include "sempp/sim/process.hpp"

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

bool config_has(const ProcessConfig& c, const std::string& key) { return c.count(key) > 0; }

double config_number(const ProcessConfig& c, const std::string& key, double fallback) {
  auto it = c.find(key);
  if (it == c.end()) return fallback;
  if (const auto* d = std::get_if<double>(&it->second)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*i);
  return fallback;
}

std::int64_t config_integer(const ProcessConfig& c, const std::string& key, std::int64_t fallback) {
  auto it = c.find(key);
  if (it == c.end()) return fallback;
  if (const auto* i = std::get_if<std::int64_t>(&it->second)) return *i;
  return fallback;
}

}  // namespace sempp
