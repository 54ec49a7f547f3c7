#pragma once
// Cell anatomy processes (Sec. 2.2): membrane detection, density, polarity, and the nucleus
// element. Each recomputes its fields every `interval` seconds of its stages (0: every step).
#include <vector>

#include "sempp/cell/anatomy.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo membrane_process_info();
ProcessInfo density_process_info();
ProcessInfo polarity_process_info();
ProcessInfo nucleus_process_info();

// The detection parameters of a [processes.membrane] table (validated, defaults filled) for cell
// types with the scaled parameters `scaled` (radii in m); InputError naming the key otherwise.
cell::MembraneParams membrane_params(const ProcessConfig& c, const Scenario& sc,
                                     const std::vector<potentials::ScaledParams>& scaled);

}  // namespace sempp
