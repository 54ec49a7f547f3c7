#pragma once
// Round cells from the Eq. 6 scaling, for engine and validation tests.
#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/engine.hpp"
#include "sempp/sim/initial_state.hpp"

namespace sempp::test_support {

struct CellSpec {
  int dim = 3;
  int elements = 200;
  double radius = 10e-6;     // m
  double stiffness = 5e-3;   // N/m
  double viscosity = 5e-3;   // N s/m
  double inter_strength = 0.4;
};

inline potentials::ScaledParams scaled(const CellSpec& c) {
  return potentials::scale_parameters({c.dim, c.radius, c.elements, c.stiffness, c.viscosity, 2.0, 0.75});
}

// Engine config for one cell type with open boundaries and the authors' rho = alpha = 2.
inline EngineConfig cell_config(const CellSpec& c, double dt = 1e-3) {
  const potentials::ScaledParams p = scaled(c);
  TypeLaws t;
  t.intra = {p.u0, p.r_eq, 2.0, 2.0};
  t.inter = {c.inter_strength * p.u0, p.r_eq, 2.0, 2.0};
  EngineConfig e;
  e.box.dim = c.dim;
  e.pairs = PairTable({t});
  e.sce_drag = {p.eta};
  e.dt = dt;
  e.skin = 0.3 * p.r_eq;
  return e;
}

// Adds a round cell of c.elements elements centred at `centre` (close-packed at 0.95 r_eq).
inline CellId add_round_cell(Engine& e, const CellSpec& c, const Vec3& centre, std::uint64_t seed = 1) {
  const potentials::ScaledParams p = scaled(c);
  std::vector<Vec3> pts = close_packed_ball(c.dim, c.elements, 0.95 * p.r_eq);
  jitter(pts, c.dim, 0.05 * p.r_eq, seed, e.cells.size());
  return add_cell_at(e, 0, centre, pts, p.eta);
}

}  // namespace sempp::test_support
