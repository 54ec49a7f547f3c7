// Physical validation (ctest label "validation"): free diffusion, the size of an equilibrated
// cell, and energy descent without noise.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include "../support/cells.hpp"
#include "sempp/potentials/pair_resolve.hpp"

using namespace sempp;

namespace {

std::map<ElementId, Vec3> positions_by_id(const Engine& e) {
  std::map<ElementId, Vec3> out;
  for (Slot i = 0; i < e.elements.slots(); ++i)
    if (e.elements.alive(i)) out[e.elements.id[i]] = e.elements.position[i];
  return out;
}

double radius_of_gyration(const Engine& e) {
  Vec3 c{};
  std::size_t n = 0;
  for (Slot i = 0; i < e.elements.slots(); ++i)
    if (e.elements.alive(i)) c += e.elements.position[i], ++n;
  c *= 1.0 / static_cast<double>(n);
  double s = 0;
  for (Slot i = 0; i < e.elements.slots(); ++i)
    if (e.elements.alive(i)) s += norm2(e.elements.position[i] - c);
  return std::sqrt(s / static_cast<double>(n));
}

// Number of clusters when elements closer than `link` are joined (union-find).
int clusters(const Engine& e, double link) {
  const std::size_t n = e.elements.slots();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (norm2(e.elements.position[i] - e.elements.position[j]) < link * link) parent[find(i)] = find(j);
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) count += e.elements.alive(static_cast<Slot>(i)) && find(i) == i ? 1 : 0;
  return count;
}

}  // namespace

// MSD of free elements = 2 d D t: mean over M elements has standard deviation sqrt(2d) (2Dt) / sqrt(M)
// for Gaussian steps; accept 4 standard deviations.
TEST(Validation, FreeElementsDiffuseWithMsd2dDt) {
  for (int dim : {2, 3})
    for (auto mode : {Noise::Mode::Temperature, Noise::Mode::Diffusion}) {
      test_support::CellSpec c;
      c.dim = dim;
      EngineConfig cfg = test_support::cell_config(c);
      const potentials::ScaledParams p = test_support::scaled(c);
      cfg.pairs = PairTable({TypeLaws{{0.0, p.r_eq, 2.0, 2.0}, {0.0, p.r_eq, 2.0, 2.0}}});  // no forces
      cfg.noise = {mode, 298.0, 1.6e-13};
      cfg.seed = 99;
      Engine e(cfg);
      const CellId cell = e.add_cell(0);
      const int m = 4000;
      for (int k = 0; k < m; ++k)
        e.add_element({{3.0 * p.r_eq * (k % 64), 3.0 * p.r_eq * (k / 64), 0}, cell, 0, ElementKind::Sce, 0.0, p.eta, 1.0});
      const double D = mode == Noise::Mode::Temperature ? kBoltzmann * 298.0 / p.eta : 1.6e-13;
      const auto start = positions_by_id(e);
      for (int checkpoint : {50, 200, 500}) {
        e.run(static_cast<std::uint64_t>(checkpoint) - e.step_index());
        const auto now = positions_by_id(e);
        double msd = 0;
        for (const auto& [id, x] : now) msd += norm2(x - start.at(id));
        msd /= m;
        const double expected = 2.0 * dim * D * e.time();
        const double sigma = std::sqrt(2.0 * dim) * 2.0 * D * e.time() / std::sqrt(m);
        EXPECT_NEAR(msd, expected, 4.0 * sigma) << dim << "D mode " << static_cast<int>(mode) << " t=" << e.time();
      }
    }
}

// An isolated cell of N = 200 elements at 298 K stays one cluster and settles to a radius of
// gyration within 15 % of that of a uniform ball (sqrt(3/5) R_cell) or disc (R_cell / sqrt 2),
// from a compressed and from an expanded start.
TEST(Validation, IsolatedCellKeepsItsSize) {
  for (int dim : {2, 3}) {
    std::vector<double> settled;
    for (double spacing : {0.8, 1.2}) {
      test_support::CellSpec c;
      c.dim = dim;
      c.elements = 200;
      EngineConfig cfg = test_support::cell_config(c);
      cfg.noise = {Noise::Mode::Temperature, 298.0, 0.0};
      Engine e(cfg);
      const potentials::ScaledParams p = test_support::scaled(c);
      const CellId cell = e.add_cell(0);
      for (const Vec3& x : close_packed_ball(dim, c.elements, spacing * p.r_eq))
        e.add_element({x, cell, 0, ElementKind::Sce, 0.0, p.eta, 1.0});
      const double expected = (dim == 3 ? std::sqrt(3.0 / 5.0) : std::sqrt(0.5)) * c.radius;
      e.run(20000);  // 20 s, many times the cell's relaxation time (~1 s)
      const double rg_a = radius_of_gyration(e);
      e.run(5000);
      const double rg_b = radius_of_gyration(e);
      EXPECT_EQ(clusters(e, 1.5 * p.r_eq), 1) << dim << "D spacing " << spacing;
      EXPECT_NEAR(rg_b / expected, 1.0, 0.15) << dim << "D spacing " << spacing << ": Rg = " << rg_b;
      EXPECT_NEAR(rg_a / rg_b, 1.0, 0.01) << "not settled";
      settled.push_back(rg_b);
      std::printf("%dD start %.1f r_eq: Rg = %.4g m, %.3f of the expected %.4g m\n", dim, spacing, rg_b,
                  rg_b / expected, expected);
    }
    EXPECT_NEAR(settled[0] / settled[1], 1.0, 0.03) << dim << "D: compressed and expanded starts disagree";
  }
}

// Without noise and below the stability bound (forces.hpp: dt < 2 / lambda_max, Gershgorin),
// every Euler step lowers the energy up to round-off (1e-12 of the summed pair energies) plus the
// force jump at the cutoff: a pair crossing r_c may gain at most |F(r_c)| |dr|.
TEST(Validation, EnergyNeverIncreasesBelowStabilityBound) {
  for (int dim : {2, 3}) {
    test_support::CellSpec c;
    c.dim = dim;
    c.elements = 200;
    EngineConfig cfg = test_support::cell_config(c, 1e-3);
    Engine probe(cfg);
    const potentials::ScaledParams p = test_support::scaled(c);
    auto fill = [&](Engine& e) {
      const CellId cell = e.add_cell(0);
      std::vector<Vec3> pts = close_packed_ball(dim, c.elements, 1.15 * p.r_eq);
      jitter(pts, dim, 0.2 * p.r_eq, 3, 0);
      for (const Vec3& x : pts) e.add_element({x, cell, 0, ElementKind::Sce, 0.0, p.eta, 1.0});
    };
    fill(probe);
    const double bound0 = probe.stable_time_step();
    cfg.dt = 0.3 * bound0;  // the cell compacts and stiffens on the way
    Engine e(cfg);
    fill(e);
    const auto& law = cfg.pairs.intra(0);
    const double f_cut = std::abs(law.r_cut * potentials::sem_force_over_r_uncut(law, law.r_cut * law.r_cut, 1.0, false));
    auto distances = [&] {
      std::map<std::pair<ElementId, ElementId>, double> d;
      for (Slot i = 0; i < e.elements.slots(); ++i)
        for (Slot j = i + 1; j < e.elements.slots(); ++j)
          d[{std::min(e.elements.id[i], e.elements.id[j]), std::max(e.elements.id[i], e.elements.id[j])}] =
              norm(e.elements.position[i] - e.elements.position[j]);
      return d;
    };
    double energy = e.potential_energy();
    const double e_start = energy;
    auto r_before = distances();
    int increases_from_cutoff = 0;
    for (int k = 0; k < 1500; ++k) {
      ASSERT_LE(e.dt(), e.stable_time_step()) << "step " << k << " left the stability bound";
      e.step();
      const double next = e.potential_energy();
      const auto r_after = distances();
      double crossing = 0.0;
      for (const auto& [key, r0] : r_before) {
        const double r1 = r_after.at(key);
        if ((r0 < law.r_cut) != (r1 < law.r_cut)) crossing += f_cut * std::abs(r1 - r0);
      }
      const double tol = 1e-12 * std::abs(e_start) + crossing;
      EXPECT_LE(next - energy, tol) << dim << "D step " << k;
      increases_from_cutoff += next > energy ? 1 : 0;
      energy = next;
      r_before = r_after;
    }
    EXPECT_LT(energy, e_start);
    std::printf("%dD: dt = %.3g s (0.3 of the initial bound), energy %.6g -> %.6g J, %d steps rose within the cutoff tolerance\n",
                dim, cfg.dt, e_start, energy, increases_from_cutoff);
  }
}
