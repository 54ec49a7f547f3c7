#pragma once
// The cell cycle (Sec. 4.3, Fig. 15): growth, mitosis and division, the cycle given as data.
#include "sempp/cell/cycle.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo cell_cycle_process_info();

// A [processes.cell_cycle] table (validated, defaults filled), as the native process and fix
// sem/cycle read it: the cycle model from the parallel lists phases / actions / mean / sd / next
// and start (InputError naming the key otherwise), and the scalar keys. The defaults are the keys' (cell_cycle_process_info), none here.
struct CycleSettings {
  cell::CycleModel model;
  double swelling = 0.0;                // phi_s
  double growth_centre_fraction = 0.0;
  double spindle_force = 0.0;           // f_s (u0/r_eq)
  double centering_force = 0.0;         // f_c (u0/r_eq)
  double min_daughter_fraction = 0.0;
  bool to_type = false;                 // growth_target = "type"
};
CycleSettings cell_cycle_settings(const ProcessConfig& c);

}  // namespace sempp
