#pragma once
// The cell cycle (Sec. 4.3, Fig. 15): growth, mitosis and division, the cycle given as data.
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo cell_cycle_process_info();

}  // namespace sempp
