#pragma once
// Overdamped Brownian dynamics (Milde et al. 2014, Eq. 5), Euler-Maruyama:
//
//   y_i(t + dt) = y_i(t) + (dt / eta_i) F_i + sqrt(2 D_i dt) xi_i,   xi ~ N(0, 1) per axis,
//
// with either D_i = k_B T / eta_i (temperature) or a fixed D for SCEs (D_i = D eta_SCE / eta_i for
// heavier elements such as the nucleus). The noise is keyed by (seed, step, element id).
#include <cmath>
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/integrate/rng.hpp"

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

// D of an element of drag eta (m^2/s): k_B T / eta, or a fixed D of an SCE (drag eta_sce) scaled
// by eta_sce / eta; 0 without noise.
inline double diffusion_coefficient(const Noise& noise, double eta, double eta_sce) {
  if (noise.mode == Noise::Mode::Off) return 0.0;
  return noise.mode == Noise::Mode::Temperature ? kBoltzmann * noise.temperature / eta : noise.diffusion * eta_sce / eta;
}

// Eq. 5 for one element: (dt / eta) F + sqrt(2 D dt) xi, xi keyed by (seed, step, id). eta_sce is
// the drag of an SCE of the element's type (a fixed D is that of an SCE: D eta_sce / eta). The
// native engine and fix sem/bd (LAMMPS) both step with this function.
inline Vec3 brownian_displacement(const Vec3& force, double eta, double eta_sce, ElementId id, int dim,
                                  const Noise& noise, const StepInfo& info) {
  Vec3 dx = (info.dt / eta) * force;
  if (noise.mode != Noise::Mode::Off) {
    const double amp = std::sqrt(2.0 * diffusion_coefficient(noise, eta, eta_sce) * info.dt);
    const auto xi = rng::normals({info.seed, rng::Stream::BrownianNoise, info.step, id});
    for (int a = 0; a < dim; ++a) dx[a] += amp * xi[a];
  }
  return dx;
}

// Advances the positions of all live, non-frozen elements; elements flagged kPlate move together
// by the mean of their displacements (a rigid plate). sce_drag[type] is eta of an SCE of that
// type (used to scale a fixed D).
StepResult brownian_step(ElementStore& s, const std::vector<Vec3>& force, const Box& box, const Noise& noise,
                         const std::vector<double>& sce_drag, const StepInfo& info);

}  // namespace sempp
