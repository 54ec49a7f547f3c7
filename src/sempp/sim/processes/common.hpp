#pragma once
// Helpers shared by the process modules: which cell types a process acts on, companion checks,
// and the cells' live SCEs.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sempp/core/element_store.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {


// Cell types a process acts on: the names in its `types` key, or all when absent.
std::vector<bool> acting_types(const ProcessConfig& c, const Scenario& sc, const std::string& process);

// A number key of a process table: default (none: optional key), range lo .. hi, lo excluded
// when lo_open.
KeySpec number_key(std::string name, std::string unit, std::optional<double> def, double lo, double hi,
                   std::string doc, bool lo_open = true);

// A radius given in units of r_eq, per cell type in metres; at most the type's cutoff (the neighbour
// lists' reach), else an InputError naming `key`.
std::vector<double> radius_per_type(const ProcessContext& sim, double in_req, const std::string& key);
std::vector<double> radius_per_type(const Scenario& sc, const std::vector<potentials::ScaledParams>& scaled,
                                    double in_req, const std::string& key);

// Every stage that runs `process` also runs `needed` (InputError otherwise).
void require_companion(const Scenario& sc, const std::string& process, const std::string& needed);

// The live SCEs of every cell in `wanted`; with steady_only, those not in a phi ramp.
std::map<CellId, std::vector<Slot>> sce_members(const ElementStore& s, const std::vector<CellId>& wanted,
                                                bool steady_only);

}  // namespace sempp
