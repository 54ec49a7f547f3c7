#pragma once
// Cytoskeleton remodeling processes (Sec. 2.2.3, 4.2): polarity-driven migration (Eq. 17),
// density-aware remodeling, and observables of a pair of cells (circling, Fig. 14).
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo migration_process_info();
ProcessInfo remodeling_process_info();
ProcessInfo cell_pair_process_info();

}  // namespace sempp
