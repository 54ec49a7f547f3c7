#pragma once
// Random test systems: elements of several cells and two types in a box, optionally with nuclei,
// polymerizing, depolymerizing and swollen elements. Deterministic for a given seed.
#include <random>

#include "sempp/sim/engine.hpp"

namespace sempp::test_support {

struct RandomSystemSpec {
  int dim = 3;
  bool periodic = true;
  int elements = 400;
  int cells = 4;
  int nuclei = 2;
  double density = 1.0;   // elements per r_eq^dim
  bool phi_variety = true;
  bool one_type = false;  // one cell type (the kernel's fast path) instead of two
  unsigned seed = 7;
};

inline PairTable two_type_table(double r_eq) {
  TypeLaws a;
  a.intra = {1.0, r_eq, 2.0, 2.0};
  a.inter = {0.4, r_eq, 2.0, 3.0};
  TypeLaws b;
  b.intra = {1.5, 1.2 * r_eq, 2.0, 1.5};
  b.inter = {0.3, 1.2 * r_eq, 2.5, 2.0};
  return PairTable({a, b});
}

inline EngineConfig random_config(const RandomSystemSpec& spec, double r_eq = 1.0) {
  EngineConfig c;
  const double L = std::pow(spec.elements / spec.density, 1.0 / spec.dim) * r_eq;
  c.box.dim = spec.dim;
  c.box.lo = {0, 0, 0};
  c.box.hi = {L, L, spec.dim == 3 ? L : 0.0};
  for (int a = 0; a < spec.dim; ++a) c.box.boundary[a] = spec.periodic ? Boundary::Periodic : Boundary::Open;
  c.pairs = two_type_table(r_eq);
  c.sce_drag = {1.0, 2.0};
  if (spec.one_type) {
    TypeLaws t;
    t.intra = {1.0, r_eq, 2.0, 2.5};
    t.inter = {0.4, r_eq, 2.0, 3.0};
    c.pairs = PairTable({t});
    c.sce_drag = {1.0};
  }
  c.dt = 1e-4;
  c.skin = 0.3 * r_eq;
  return c;
}

inline void fill_random(Engine& e, const RandomSystemSpec& spec) {
  std::mt19937_64 gen(spec.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box& box = e.config().box;
  std::vector<CellId> cells;
  for (int c = 0; c < spec.cells; ++c)
    cells.push_back(e.add_cell(static_cast<std::uint16_t>(spec.one_type ? 0 : c % 2)));
  for (int k = 0; k < spec.elements; ++k) {
    ElementInit init;
    for (int a = 0; a < spec.dim; ++a) init.position[a] = box.lo[a] + u(gen) * box.length(a);
    // Cells occupy slabs along x, so there are intra and inter pairs.
    init.cell = cells[std::min<int>(spec.cells - 1, static_cast<int>(init.position.x / box.length(0) * spec.cells))];
    init.drag = 1.0;
    init.phi = 1.0;
    if (k < spec.nuclei) {
      init.kind = ElementKind::Nucleus;
      init.radius = 1.0 + 0.25 * k;
      init.drag = 50.0;
    } else if (spec.phi_variety) {
      const double v = u(gen);
      if (v < 0.1) init.phi = 0.5 * u(gen);
      else if (v < 0.2) init.phi = 1.0 + 0.05 * u(gen);
    }
    const Slot s = e.add_element(init);
    if (spec.phi_variety && k >= spec.nuclei && u(gen) < 0.05) e.begin_removal(s, 1.0);
  }
}

}  // namespace sempp::test_support
