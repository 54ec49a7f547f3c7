#pragma once
// Growth of a cell from one element (the authors' initialisation, Sec. 4.1): every T/N one element
// of the cell, chosen uniformly at random, is duplicated at its exact position with phi ramped
// 0 -> 1 over T_p (Eq. 11), until the cell has N elements. Acts on the cells created with
// shape = "grow". Random picks are keyed by (seed, step, cell id): reproducible at any thread count.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>

#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo growth_process_info();

// A [processes.growth] table (validated) of scenario `sc`: event k of a growing cell at
// k T / N_max after the start (N_max: the largest target of the growing cells).
struct GrowthSettings {
  double duration = 0.0;                // T (s): `duration`, else the first stage running growth's
  std::optional<double> ramp;           // T_p (s); default the interval T / N_max
  std::optional<std::uint32_t> target;  // N; default each cell type's elements
  std::uint32_t target_of(const CellTypeDef& type) const {
    return target.value_or(static_cast<std::uint32_t>(type.elements));
  }
};
GrowthSettings growth_settings(const ProcessConfig& c, const Scenario& sc);

}  // namespace sempp
