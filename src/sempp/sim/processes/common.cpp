#include "sempp/sim/processes/common.hpp"

#include <algorithm>

#include "sempp/core/error.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

std::vector<bool> acting_types(const ProcessConfig& c, const Scenario& sc, const std::string& process) {
  std::vector<bool> out(sc.types.size(), true);
  const auto it = c.find("types");
  if (it == c.end()) return out;
  std::fill(out.begin(), out.end(), false);
  for (const std::string& name : std::get<std::vector<std::string>>(it->second)) {
    const int t = sc.type_index(name);
    if (t < 0) throw InputError("processes." + process + ".types: no cell type \"" + name + "\"");
    out[static_cast<std::size_t>(t)] = true;
  }
  return out;
}

KeySpec number_key(std::string name, std::string unit, std::optional<double> def, double lo, double hi,
                   std::string doc, bool lo_open) {
  KeySpec k = key_spec(std::move(name), ValueKind::Number, std::move(unit), std::move(doc));
  if (def) k.default_value = *def;
  k.min = lo, k.max = hi, k.min_exclusive = lo_open;
  return k;
}

std::vector<double> radius_per_type(const Scenario& sc, const std::vector<potentials::ScaledParams>& scaled,
                                    double in_req, const std::string& key) {
  std::vector<double> out;
  for (std::size_t t = 0; t < scaled.size(); ++t) {
    const double cutoff = sc.types[t].cutoff;
    require(in_req <= cutoff, key, "<= the cutoff of cell type " + sc.types[t].name + " (" +
                                       format_double(cutoff) + " r_eq)", in_req);
    out.push_back(in_req * scaled[t].r_eq);
  }
  return out;
}

std::vector<double> radius_per_type(const ProcessContext& sim, double in_req, const std::string& key) {
  return radius_per_type(sim.scenario(), sim.scaled(), in_req, key);
}

void require_companion(const Scenario& sc, const std::string& process, const std::string& needed) {
  for (const StageDef& st : sc.stages) {
    const auto& p = st.processes;
    if (std::find(p.begin(), p.end(), process) != p.end() && std::find(p.begin(), p.end(), needed) == p.end())
      throw InputError("stages." + st.name + ".processes: \"" + process + "\" needs \"" + needed +
                       "\" in the same stage");
  }
}

std::map<CellId, std::vector<Slot>> sce_members(const ElementStore& s, const std::vector<CellId>& wanted,
                                                bool steady_only) {
  std::map<CellId, std::vector<Slot>> out;
  for (CellId c : wanted) out[c];
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i) && s.kind[i] == ElementKind::Sce && (!steady_only || s.phi_state[i] == PhiState::Steady))
      if (auto it = out.find(s.cell[i]); it != out.end()) it->second.push_back(i);
  return out;
}

}  // namespace sempp
