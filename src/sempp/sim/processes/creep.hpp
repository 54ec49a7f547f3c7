#pragma once
// The creep test between two plates (Sec. 4.1, Figs. 9-11): when the first stage listing `creep`
// starts, the SCEs within `layer` of the lowest and of the highest one along `axis` are tagged;
// in every stage listing it the bottom layer is held fixed and the top layer moves as one rigid
// plate (flag::kPlate: each element with the mean force f^ plus its load share), loaded with the
// stress `stress` in the `loaded_stages` and unloaded otherwise. Observables: strain (from the
// height when the load is first applied), height, layer positions, stress, load, rupture.
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo creep_process_info();

}  // namespace sempp
