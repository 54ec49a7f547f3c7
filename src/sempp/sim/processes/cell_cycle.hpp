#pragma once
// The cell cycle (Sec. 4.3, Fig. 15): growth, mitosis and division, the cycle given as data.
#include "sempp/cell/cycle.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo cell_cycle_process_info();

// The cycle model of a [processes.cell_cycle] table (validated, defaults filled): the parallel lists
// phases / actions / mean / sd / next and start. InputError naming the key otherwise.
cell::CycleModel cell_cycle_model(const ProcessConfig& c);

}  // namespace sempp
