#pragma once
// Overdamped Brownian dynamics (Milde et al. 2014, Eq. 5), Euler-Maruyama:
//
//   y_i(t + dt) = y_i(t) + (dt / eta_i) F_i + sqrt(2 D_i dt) xi_i,   xi ~ N(0, 1) per axis,
//
// with either D_i = k_B T / eta_i (temperature) or a fixed D for SCEs (D_i = D eta_SCE / eta_i for
// heavier elements such as the nucleus). The noise is keyed by (seed, step, element id).
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"

namespace sempp {

inline constexpr double kBoltzmann = 1.380649e-23;  // J/K

struct Noise {
  enum class Mode { Off, Temperature, Diffusion } mode = Mode::Off;
  double temperature = 0.0;  // K
  double diffusion = 0.0;    // m^2/s, D of an SCE (Mode::Diffusion)
};

struct StepInfo {
  std::uint64_t seed = 0;
  std::uint64_t step = 0;
  double dt = 0.0;  // s
};

struct StepResult {
  Slot bad = kNoSlot;         // first slot whose new position would not be finite (it keeps its old one)
  double max_displacement = 0;  // largest |y(t + dt) - y(t)| of any element (m)
};

// Advances the positions of all live, non-frozen elements. sce_drag[type] is eta of an SCE of
// that type (used to scale a fixed D).
StepResult brownian_step(ElementStore& s, const std::vector<Vec3>& force, const Box& box, const Noise& noise,
                         const std::vector<double>& sce_drag, const StepInfo& info);

}  // namespace sempp
