#pragma once
// The Brownian dynamics (Eq. 5) a sempp scenario sets, as fix sem/bd and fix sem/plate step it:
// noise (temperature or fixed D), seed, dimension, and the drag of an SCE and of a nucleus per
// cell type (atom type - 1).
#include <cstdint>
#include <vector>

#include "sempp/integrate/brownian.hpp"
#include "sempp/sim/scenario.hpp"

namespace sempp::lammps {

struct ScenarioDynamics {
  Noise noise{};
  std::uint64_t seed = 1;
  int dim = 3;
  std::vector<double> sce_drag;      // N s/m
  std::vector<double> nucleus_drag;  // nucleus_drag x eta

  explicit ScenarioDynamics(const Scenario& sc);

  // One atom's step (SCE unless nucleus): y += (dt / eta) F + sqrt(2 D dt) xi, noise keyed by
  // (seed, step, atom id - 1).
  Vec3 displacement(const Vec3& force, int type, bool nucleus, long long tag, const StepInfo& info) const {
    return brownian_displacement(force, nucleus ? nucleus_drag[type] : sce_drag[type], sce_drag[type],
                                 static_cast<ElementId>(tag - 1), dim, noise, info);
  }
};

}  // namespace sempp::lammps
