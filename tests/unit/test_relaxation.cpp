// Validation against an analytic result: an overdamped pair displaced from r_eq relaxes as
// exp(-2 k t / eta), k = -dF/dr at r_eq (each element feels F, the separation changes at 2F/eta).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/cells.hpp"

using namespace sempp;

TEST(Relaxation, OverdampedPairRelaxesExponentially) {
  for (double alpha : {1.0, 2.0, 4.0}) {
    test_support::CellSpec c;
    EngineConfig cfg = test_support::cell_config(c, 1e-5);
    const potentials::ScaledParams p = test_support::scaled(c);
    cfg.pairs = PairTable({TypeLaws{{p.u0, p.r_eq, 2.0, alpha}, {p.u0, p.r_eq, 2.0, alpha}}});
    Engine e(cfg);
    const CellId cell = e.add_cell(0);
    const double d0 = 1e-3 * p.r_eq;
    e.add_element({{0, 0, 0}, cell, 0, ElementKind::Sce, 0.0, p.eta, 1.0});
    e.add_element({{p.r_eq + d0, 0, 0}, cell, 0, ElementKind::Sce, 0.0, p.eta, 1.0});
    const double k = -potentials::sem_force_slope_uncut(cfg.pairs.intra(0), p.r_eq * p.r_eq, 1.0, false);
    const double rate = 2.0 * k / p.eta;  // 1/s
    const int steps = static_cast<int>(2.0 / rate / cfg.dt);  // two relaxation times
    e.run(static_cast<std::uint64_t>(steps));
    double x0 = 0, x1 = 0;
    for (Slot i = 0; i < 2; ++i) (e.elements.id[i] == 0 ? x0 : x1) = e.elements.position[i].x;
    const double expected = d0 * std::exp(-rate * e.time());
    // Euler's discretisation error is O(rate dt) = 1e-3 relative per unit time; the nonlinearity O(d0/r_eq).
    EXPECT_NEAR((x1 - x0 - p.r_eq) / expected, 1.0, 0.01) << "alpha=" << alpha;
  }
}
