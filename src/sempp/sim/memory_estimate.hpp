#pragma once
// The peak memory of a run, estimated from its scenario before anything is allocated, so that
// `sempp check` can print it and `sempp run` can refuse what the machine cannot hold.
//
//   bytes = kBaseBytes + elements * bytes_per_element(dim) + cells * kBytesPerCell
//
// with elements and cells at the most the run reaches: the cells and lattices of the scenario
// (a "grow" cell at its type's N), the elements of an [initial] checkpoint, and with a cell cycle
// 2^(T / T_cycle) times the cells (T: the time of the stages that run it, T_cycle: the sum of the
// phases' mean durations), each at twice its type's N. Divisions follow random phase times, so
// that count is an expectation, not a bound (`bounded` false). The constants are measured
// (docs/hardening.md, "Memory").
#include <cstddef>

#include "sempp/sim/scenario.hpp"

namespace sempp {

inline constexpr double kBaseBytes = 20e6;     // a run of a few elements: code, libraries, buffers
inline constexpr double kBytesPerCell = 300.0;  // cell table, per-cell process state
double bytes_per_element(int dimension);        // peak resident bytes per element (lists included)

struct MemoryEstimate {
  double elements = 0;  // most live elements
  double cells = 0;     // most cells
  bool bounded = true;  // false: cells divide, the counts are expected ones at the run's end
  double bytes = 0;
};

// initial_state_bytes: the size of the [initial] checkpoint's state (0: none), whose elements
// start the run beside the scenario's own.
MemoryEstimate estimate_memory(const Scenario& scenario, std::size_t initial_state_bytes = 0);

}  // namespace sempp
