#pragma once
// Cell anatomy processes (Sec. 2.2): membrane detection, density, polarity, and the nucleus
// element. Each recomputes its fields every `interval` seconds of its stages (0: every step).
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo membrane_process_info();
ProcessInfo density_process_info();
ProcessInfo polarity_process_info();
ProcessInfo nucleus_process_info();

}  // namespace sempp
