// Engine: bit-identical results for any thread count, seeds, phi ramps of insertion and removal,
// Newton's third law through the pair loop, non-finite positions stop the run.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "../support/cells.hpp"
#include "../support/random_system.hpp"
#include "sempp/core/error.hpp"
#include "sempp/potentials/pair_resolve.hpp"
#include "sempp/forces/simd.hpp"
#include "sempp/integrate/rng.hpp"

using namespace sempp;

namespace {

// Two adhering cells with noise, growth insertions, removals and a nucleus; positions by id.
std::map<ElementId, Vec3> run_two_cells(int threads, std::uint64_t seed, int dim, int steps = 1000) {
  omp_set_num_threads(threads);
  test_support::CellSpec c;
  c.dim = dim;
  c.elements = 150;
  EngineConfig cfg = test_support::cell_config(c);
  cfg.seed = seed;
  cfg.noise = {Noise::Mode::Temperature, 298.0, 0.0};
  Engine e(cfg);
  const double r_eq = cfg.pairs.intra(0).r_eq;
  const double R = 0.95 * c.radius * (dim == 2 ? 1.0 : 0.95);
  test_support::add_round_cell(e, c, {-R, 0, 0});
  test_support::add_round_cell(e, c, {R, 0, 0});
  ElementInit nucleus;
  nucleus.position = {-R, 0, 0};
  nucleus.cell = 0;
  nucleus.kind = ElementKind::Nucleus;
  nucleus.radius = 2.0 * r_eq;
  nucleus.drag = 50.0 * cfg.sce_drag[0];
  e.add_element(nucleus);
  for (int k = 0; k < steps; ++k) {
    if (k % 20 == 5) e.insert_copy(static_cast<Slot>((k * 7919) % e.elements.slots()), 0.05);
    if (k % 50 == 7) {
      const Slot v = static_cast<Slot>((k * 104729) % e.elements.slots());
      if (e.elements.alive(v) && e.elements.kind[v] == ElementKind::Sce) e.begin_removal(v, 0.03);
    }
    e.step();
  }
  std::map<ElementId, Vec3> out;
  for (Slot i = 0; i < e.elements.slots(); ++i)
    if (e.elements.alive(i)) out[e.elements.id[i]] = e.elements.position[i];
  return out;
}

bool bit_identical(const std::map<ElementId, Vec3>& a, const std::map<ElementId, Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib)
    if (ia->first != ib->first || std::memcmp(&ia->second, &ib->second, sizeof(Vec3)) != 0) return false;
  return true;
}

}  // namespace

TEST(Engine, OneAndTwoThreadsGiveBitIdenticalPositions) {
  for (int dim : {2, 3}) {
    const auto one = run_two_cells(1, 42, dim);
    const auto two = run_two_cells(2, 42, dim);
    EXPECT_GT(one.size(), 290u);
    EXPECT_TRUE(bit_identical(one, two)) << dim << "D";
  }
}

TEST(Engine, SameSeedSameResultDifferentSeedDifferent) {
  const auto a = run_two_cells(2, 7, 3, 200);
  const auto b = run_two_cells(2, 7, 3, 200);
  const auto c = run_two_cells(2, 8, 3, 200);
  EXPECT_TRUE(bit_identical(a, b));
  // Which slot a removal picks depends on the trajectory, so compare the elements both runs have.
  std::size_t common = 0, differ = 0;
  for (const auto& [id, x] : a)
    if (auto it = c.find(id); it != c.end()) {
      ++common;
      differ += norm(x - it->second) > 0.0 ? 1 : 0;
    }
  EXPECT_GT(common, a.size() * 9 / 10);
  EXPECT_EQ(differ, common);
}

TEST(Engine, InsertionRampsPhiFromZeroToOne) {
  test_support::CellSpec c;
  c.elements = 50;
  Engine e(test_support::cell_config(c));
  test_support::add_round_cell(e, c, {0, 0, 0});
  const double Tp = 0.1;  // 100 steps of 1 ms
  const Slot child = e.insert_copy(3, Tp);
  const ElementId child_id = e.elements.id[child];
  EXPECT_EQ(e.elements.phi[child], 0.0);
  EXPECT_EQ(e.elements.position[child], e.elements.position[3]);
  EXPECT_EQ(e.cells[0].elements, 51u);
  auto phi_of = [&](ElementId id) {
    for (Slot i = 0; i < e.elements.slots(); ++i)
      if (e.elements.id[i] == id) return e.elements.phi[i];
    return -1.0;
  };
  e.run(51);  // phi is set for t = 50 ms at the start of step 51
  EXPECT_NEAR(phi_of(child_id), 0.5, 1e-12);
  e.run(60);
  EXPECT_EQ(phi_of(child_id), 1.0);
}

TEST(Engine, RemovalRampsPhiToZeroThenRemoves) {
  test_support::CellSpec c;
  c.elements = 50;
  Engine e(test_support::cell_config(c));
  test_support::add_round_cell(e, c, {0, 0, 0});
  const ElementId victim = e.elements.id[10];
  e.begin_removal(10, 0.02);
  e.run(11);
  bool found = false;
  for (Slot i = 0; i < e.elements.slots(); ++i)
    if (e.elements.id[i] == victim && e.elements.alive(i)) {
      found = true;
      EXPECT_NEAR(e.elements.phi[i], 0.5, 1e-12);
      EXPECT_EQ(e.elements.phi_state[i], PhiState::Depolymerizing);
    }
  EXPECT_TRUE(found);
  e.run(20);
  for (Slot i = 0; i < e.elements.slots(); ++i) EXPECT_FALSE(e.elements.alive(i) && e.elements.id[i] == victim);
  EXPECT_EQ(e.cells[0].elements, 49u);
  EXPECT_EQ(e.elements.live(), 49u);
}

TEST(Engine, PairForcesObeyNewtonsThirdLaw) {
  // Every law (intra, inter, two types, nuclei, F_p1, F_p2, swelling): the internal forces sum to zero.
  for (int dim : {2, 3}) {
    test_support::RandomSystemSpec spec;
    spec.dim = dim;
    spec.periodic = false;
    spec.elements = 600;
    spec.nuclei = 3;
    Engine e(test_support::random_config(spec));
    test_support::fill_random(e, spec);
    e.compute_forces();
    Vec3 total{};
    double magnitude = 0.0;
    for (Slot i = 0; i < e.elements.slots(); ++i) {
      total += e.forces()[i];
      magnitude += norm(e.forces()[i]);
    }
    EXPECT_GT(magnitude, 0.0);
    EXPECT_LE(norm(total), 1e-13 * magnitude) << dim << "D";
  }
}

// Units in the last place between a and the exact value b (both finite, normal).
double ulps(double a, double b) { return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b)); }

TEST(Engine, VectorExpWithinTwoUlpsOfLibm) {
  // The kernel's argument rho (1 - r^2 / r_eq^2) spans [rho - rho (r_c + skin)^2 max(1, phi)^2 / phi^2, rho]:
  // tested from deep underflow to 700. Measured: at most 1 ulp (xsimd 8.1, AVX-512).
  constexpr int W = simd::kLanes;
  double worst = 0.0;
  for (int k = 0; k < 200000; k += W) {
    simd::vd x;
    for (int l = 0; l < W; ++l) x[l] = -740.0 + 1440.0 * (k + l) / 200000.0 + 1e-7 * l;
    const simd::vd e = simd::exp(x);
    for (int l = 0; l < W; ++l) {
      const double ref = std::exp(x[l]);
      if (ref < 1e-300) {  // subnormal range: absolute error
        EXPECT_LE(std::abs(e[l] - ref), 1e-300) << x[l];
        continue;
      }
      worst = std::max(worst, ulps(e[l], ref));
    }
  }
  EXPECT_LE(worst, 2.0);
  // Outside the range (and for non-finite arguments, which a blown-up state can produce before
  // the guards stop it): the limits of exp, without undefined behaviour under UBSan.
  const double inf = std::numeric_limits<double>::infinity();
  for (const double x : {-1e300, -inf, -746.0, 1e300, inf, 710.0}) {
    const double e = simd::exp(simd::broadcast(x))[0];
    EXPECT_EQ(e, x < 0 ? 0.0 : inf) << x;
  }
  EXPECT_TRUE(std::isnan(simd::exp(simd::broadcast(std::nan("")))[0]));
}

TEST(Rng, NormalsAreIndependentStandardNormals) {
  // Each of the four components passes a Kolmogorov-Smirnov test against Phi at the 1 % level
  // (D < 1.63 / sqrt(n)); components are uncorrelated (|r| < 4 / sqrt(n)).
  constexpr std::size_t n = 100000;
  std::array<std::vector<double>, 4> g;
  for (std::uint64_t k = 0; k < n; ++k) {
    const auto x = rng::normals({3, rng::Stream::BrownianNoise, 17, k});
    for (int c = 0; c < 4; ++c) g[c].push_back(x[c]);
  }
  for (int c = 0; c < 4; ++c) {
    std::vector<double> v = g[c];
    std::sort(v.begin(), v.end());
    double d = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double phi = 0.5 * std::erfc(-v[k] / std::sqrt(2.0));
      d = std::max({d, std::abs(phi - static_cast<double>(k) / n), std::abs(phi - static_cast<double>(k + 1) / n)});
    }
    EXPECT_LT(d, 1.63 / std::sqrt(static_cast<double>(n))) << "component " << c;
    for (int c2 = c + 1; c2 < 4; ++c2) {
      double r = 0.0;
      for (std::size_t k = 0; k < n; ++k) r += g[c][k] * g[c2][k];
      EXPECT_LT(std::abs(r / n), 4.0 / std::sqrt(static_cast<double>(n))) << c << " " << c2;
    }
  }
}

TEST(Engine, FastKernelMatchesReferenceKernel) {
  // |F_fast - F_reference| <= 1e-12 sum_j |F_ij| for every element (net forces nearly cancel);
  // phi_variety false: every phi = 1, the kernel's path without the division by phi^2.
  for (int dim : {2, 3})
    for (bool periodic : {false, true})
      for (bool one_type : {true, false})
        for (bool phi_variety : {true, false}) {
        test_support::RandomSystemSpec spec;
        spec.dim = dim;
        spec.periodic = periodic;
        spec.one_type = one_type;
        spec.phi_variety = phi_variety;
        spec.elements = dim == 3 ? 1500 : 500;
        spec.density = dim == 3 ? 0.7 : 0.9;
        Engine e(test_support::random_config(spec));
        test_support::fill_random(e, spec);
        e.compute_forces();
        const std::vector<Vec3> fast = e.forces();
        std::vector<Vec3> reference;
        compute_forces(e.elements, e.neighbor_list(), e.force_field(), e.config().box, reference,
                       ForceKernel::Reference);
        std::vector<double> magnitude(e.elements.slots(), 0.0);
        const auto& s = e.elements;
        for (Slot i = 0; i < s.slots(); ++i)
          for (Slot j = 0; j < s.slots(); ++j) {
            if (i == j) continue;
            Vec3 d = e.config().box.minimum_image(s.position[i] - s.position[j]);
            if (dim == 2) d.z = 0;
            magnitude[i] += std::abs(pair_force_over_r(resolve_pair(s, e.config().pairs, i, j), norm2(d))) * norm(d);
          }
        std::size_t checked = 0;
        for (Slot i = 0; i < s.slots(); ++i) {
          if (!s.alive(i)) continue;
          EXPECT_LE(norm(fast[i] - reference[i]), 1e-12 * magnitude[i])
              << dim << "D periodic=" << periodic << " one_type=" << one_type << " phi_variety=" << phi_variety
              << " slot " << i;
          checked += magnitude[i] > 0 ? 1 : 0;
        }
        EXPECT_GT(checked, s.live() / 2);
      }
}

TEST(Engine, NonFinitePositionStopsWithStepElementAndCell) {
  test_support::CellSpec c;
  c.elements = 30;
  Engine e(test_support::cell_config(c));
  test_support::add_round_cell(e, c, {0, 0, 0});
  e.run(3);
  e.elements.position[7].y = std::numeric_limits<double>::quiet_NaN();
  const ElementId id = e.elements.id[7];
  try {
    e.step();
    FAIL() << "expected a RuntimeError";
  } catch (const RuntimeError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("non-finite position at step 3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("element " + std::to_string(id) + " of cell 0"), std::string::npos) << msg;
  }
}

TEST(Engine, InvalidConfigurationNamesTheParameter) {
  test_support::CellSpec c;
  EngineConfig cfg = test_support::cell_config(c);
  cfg.dt = -1.0;
  EXPECT_THROW({ Engine e(cfg); }, InputError);
  Engine e(test_support::cell_config(c));
  e.add_cell(0);
  ElementInit bad;
  bad.drag = 1.0;
  bad.phi = -0.5;
  try {
    e.add_element(bad);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_EQ(std::string(err.what()), "phi must be >= 0 (got -0.5)");
  }
}
