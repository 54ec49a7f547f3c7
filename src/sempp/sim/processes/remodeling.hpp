#pragma once
// Cytoskeleton remodeling processes (Sec. 2.2.3, 4.2): polarity-driven migration (Eq. 17),
// density-aware remodeling, and observables of a pair of cells (circling, Fig. 14).
#include <vector>

#include "sempp/sim/process.hpp"

namespace sempp {

// A [processes.migration] table (validated, defaults filled) of scenario `sc`.
struct MigrationSettings {
  double ramp = 0.0;      // T_p (s) of the inserted and of the removed element
  double interval = 0.0;  // s between a cell's events
  double pi_p = 0.0, pi_dp = 0.0;
  std::vector<bool> types;  // cell type -> migrates
};
MigrationSettings migration_settings(const ProcessConfig& c, const Scenario& sc);

// A [processes.remodeling] table (validated, defaults filled; a preset resolved) of scenario `sc`.
struct RemodelingSettings {
  double ramp = 0.0, interval = 0.0;  // s
  enum class Metric { Total, Internal, External } metric = Metric::Total;  // d, d_int, d_ext
  enum class Where { All, Membrane, Interior } where = Where::All;
  bool low_to_high = true;  // copy where the density is highest, remove where it is lowest
  std::vector<bool> types;  // cell type -> remodels
};
RemodelingSettings remodeling_settings(const ProcessConfig& c, const Scenario& sc);
// Whether an SCE (a membrane one or not) takes part in the events; the density it is ranked by.
bool remodels_at(const RemodelingSettings& s, bool membrane);
double remodeling_density(const RemodelingSettings& s, double d_int, double d_ext);

ProcessInfo migration_process_info();
ProcessInfo remodeling_process_info();
ProcessInfo cell_pair_process_info();

}  // namespace sempp
