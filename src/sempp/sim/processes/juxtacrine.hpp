#pragma once
// Juxtacrine signaling (Sec. 4.4, Figs. 16-18): the ligand-receptor ODEs of every cell, coupled
// through contact weights of the membrane elements, and the patterning intensity.
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo juxtacrine_process_info();

}  // namespace sempp
