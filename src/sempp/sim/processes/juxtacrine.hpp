#pragma once
// Juxtacrine signaling (Sec. 4.4, Figs. 16-18): the ligand-receptor ODEs of every cell, coupled
// through contact weights of the membrane elements, and the patterning intensity.
#include <cstdint>
#include <vector>

#include "sempp/potentials/scaling.hpp"
#include "sempp/signaling/juxtacrine.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo juxtacrine_process_info();

// The settings of a [processes.juxtacrine] table (validated, defaults filled; InputError naming
// the key otherwise), r_m per cell type in m for types with the scaled parameters `scaled`.
struct JuxtacrineSettings {
  signaling::JuxtacrineParams kinetics;
  signaling::Species initial{};
  double noise = 0.0;       // eps of the initial multiplicative noise
  double dt = 0.0;          // RK4 step, s of signaling time
  double time_scale = 0.0;  // signaling time per mechanics time
  std::vector<double> contact_radius;  // r_m per cell type (m)
  signaling::Normalisation normalisation = signaling::Normalisation::Contacts;
};
JuxtacrineSettings juxtacrine_settings(const ProcessConfig& c, const Scenario& sc,
                                       const std::vector<potentials::ScaledParams>& scaled);

// The species cell `cell` starts from: initial (1 + eps U(-1, 1)) for a, f and b independently,
// keyed by (seed, signaling stream, cell).
signaling::Species initial_species(const JuxtacrineSettings& s, std::uint64_t seed, std::uint64_t cell);

}  // namespace sempp
