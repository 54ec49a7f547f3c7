#pragma once
// Cytoskeleton remodeling processes (Sec. 2.2.3, 4.2): polarity-driven migration (Eq. 17),
// density-aware remodeling, and observables of a pair of cells (circling, Fig. 14).
#include <vector>

#include "sempp/sim/process.hpp"

namespace sempp {

// A [processes.migration] table (validated, defaults filled) of scenario `sc`.
struct MigrationSettings {
  double ramp = 1.0;      // T_p (s) of the inserted and of the removed element
  double interval = 1.0;  // s between a cell's events
  double pi_p = 1.0, pi_dp = 1.0;
  std::vector<bool> types;  // cell type -> migrates
};
MigrationSettings migration_settings(const ProcessConfig& c, const Scenario& sc);

ProcessInfo migration_process_info();
ProcessInfo remodeling_process_info();
ProcessInfo cell_pair_process_info();

}  // namespace sempp
