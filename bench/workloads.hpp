#pragma once
// Benchmark workloads of ../shared/bench/README.md: a periodic fcc box at nearest-neighbour
// distance r_eq = 1, every element displaced uniformly by up to 0.02 r_eq per axis, the SEM law
// with rho = alpha = 2, u0 = 1, cutoff 2.5 r_eq, skin 0.3 r_eq, Brownian dynamics with D = 0.01,
// eta = 1, dt = 1e-3. Either one cell, or cubic blocks of about 1,000 elements as separate cells
// (intra u0 = 1, inter u0 = 0.4).
#include <cmath>
#include <memory>

#include "sempp/sim/engine.hpp"
#include "sempp/sim/initial_state.hpp"

namespace sempp::bench {

// L conventional fcc cells per axis: 4 L^3 elements (L = 20: 32,000; L = 40: 256,000).
inline std::unique_ptr<Engine> fcc_workload(int L, bool split_into_cells, std::uint64_t seed = 4928459) {
  const double a = std::sqrt(2.0);  // cubic period for nearest-neighbour distance 1
  EngineConfig cfg;
  cfg.box.dim = 3;
  cfg.box.lo = {0, 0, 0};
  cfg.box.hi = {L * a, L * a, L * a};
  cfg.box.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Periodic};
  TypeLaws t;
  t.intra = {1.0, 1.0, 2.0, 2.0};
  t.inter = {split_into_cells ? 0.4 : 1.0, 1.0, 2.0, 2.0};
  cfg.pairs = PairTable({t});
  cfg.sce_drag = {1.0};
  cfg.noise = {Noise::Mode::Diffusion, 0.0, 0.01};
  cfg.dt = 1e-3;
  cfg.skin = 0.3;
  cfg.seed = seed;
  auto e = std::make_unique<Engine>(cfg);
  std::vector<Vec3> pts = close_packed_box(3, cfg.box.lo, cfg.box.hi, 1.0);
  jitter(pts, 3, 0.02, seed, 0);
  const double block = std::cbrt(1000.0 / std::sqrt(2.0));  // edge of a ~1,000-element cube
  const int k = split_into_cells ? std::max(1, static_cast<int>(std::lround(L * a / block))) : 1;
  for (int c = 0; c < k * k * k; ++c) e->add_cell(0);
  for (const Vec3& x : pts) {
    auto bin = [&](double v) { return std::min(k - 1, static_cast<int>(v / (L * a) * k)); };
    ElementInit init;
    init.position = x;
    init.cell = static_cast<CellId>((bin(x.x) * k + bin(x.y)) * k + bin(x.z));
    init.drag = 1.0;
    e->add_element(init);
  }
  return e;
}

}  // namespace sempp::bench
