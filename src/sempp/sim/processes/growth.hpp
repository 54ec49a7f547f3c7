#pragma once
// Growth of a cell from one element (the authors' initialisation, Sec. 4.1): every T/N one element
// of the cell, chosen uniformly at random, is duplicated at its exact position with phi ramped
// 0 -> 1 over T_p (Eq. 11), until the cell has N elements. Acts on the cells created with
// shape = "grow". Random picks are keyed by (seed, step, cell id): reproducible at any thread count.
#include <map>
#include <memory>

#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo growth_process_info();

}  // namespace sempp
