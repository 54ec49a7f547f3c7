// Creep between plates (Sec. 4.1): projected areas, load rules, layer tagging, connectivity,
// the cylinder wall against finite differences, and the rigid plate of the integrator.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "../support/cells.hpp"
#include "sempp/forces/wall.hpp"
#include "sempp/rheology/plates.hpp"

using namespace sempp;
using namespace sempp::rheology;

namespace {

ElementStore lattice_store(int nx, int ny, int nz, double a) {
  ElementStore s;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        ElementInit init;
        init.position = {i * a, j * a, k * a};
        init.drag = 1.0;
        s.add(init);
      }
  return s;
}

}  // namespace

TEST(CreepGeometry, ConvexHullOfRegularPolygonsAndSquares) {
  // Regular n-gon of radius R: area n/2 R^2 sin(2 pi / n); interior points change nothing.
  for (int n : {3, 4, 7, 50}) {
    std::vector<std::array<double, 2>> p;
    const double R = 2.5;
    for (int k = 0; k < n; ++k) p.push_back({R * std::cos(2 * M_PI * k / n) + 1.0, R * std::sin(2 * M_PI * k / n) - 3.0});
    for (int k = 0; k < 20; ++k) p.push_back({1.0 + 0.3 * std::cos(k), -3.0 + 0.3 * std::sin(k)});
    EXPECT_NEAR(convex_hull_area(p), 0.5 * n * R * R * std::sin(2 * M_PI / n), 1e-12) << n;
  }
  // Unit square with repeated corners and points on its edges.
  EXPECT_NEAR(convex_hull_area({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0}, {1, 0.5}, {0, 0}, {0.5, 0.5}}), 1.0, 1e-15);
  EXPECT_EQ(convex_hull_area({{0, 0}, {1, 1}, {2, 2}, {3, 3}}), 0.0);  // collinear
  EXPECT_EQ(convex_hull_area({{0, 0}, {1, 1}}), 0.0);
  EXPECT_EQ(convex_hull_area({}), 0.0);
}

TEST(CreepGeometry, ProjectedAreaAndLayersOfALattice) {
  const double a = 1e-6;
  ElementStore s = lattice_store(5, 4, 6, a);  // x 0..4a, y 0..3a, z 0..5a
  const Layers l = select_layers(s, 2, 0.5 * a);
  EXPECT_EQ(l.bottom.size(), 20u);
  EXPECT_EQ(l.top.size(), 20u);
  std::vector<Slot> top;
  for (Slot i = 0; i < s.slots(); ++i)
    if (std::binary_search(l.top.begin(), l.top.end(), s.id[i])) {
      top.push_back(i);
      EXPECT_DOUBLE_EQ(s.position[i].z, 5 * a);
    }
  EXPECT_NEAR(projected_area(s, top, 2), 4 * a * 3 * a, 1e-24);
  EXPECT_NEAR(projected_area(s, top, 0), 0.0, 1e-24);  // one row seen along x... a line in (y, z)? no: a plane
  EXPECT_DOUBLE_EQ(mean_coordinate(s, top, 2), 5 * a);
  EXPECT_DOUBLE_EQ(extent(s, 2), 5 * a);  // the authors' L: max z - min z of all elements
  EXPECT_DOUBLE_EQ(extent(s, 0), 4 * a);
  EXPECT_EQ(extent(ElementStore{}, 2), 0.0);
  // A layer one spacing thick takes two planes; a cell thinner than two layers gives its elements
  // to the bottom only, never to both.
  const Layers thick = select_layers(s, 2, 1.01 * a);
  EXPECT_EQ(thick.top.size(), 40u);
  const Layers all = select_layers(s, 2, 10 * a);
  EXPECT_EQ(all.bottom.size(), s.slots());
  EXPECT_TRUE(all.top.empty());
}

TEST(CreepLoad, RulesAndTheAuthorsForce) {
  const double r_eq = 1.8093997905635554e-06;  // N = 1000, R_cell = 10 um (Eq. 6)
  EXPECT_DOUBLE_EQ(load_per_element(LoadRule::Plate, 15.0, 2e-10, 40, r_eq, 0.0), 15.0 * 2e-10 / 40);
  EXPECT_DOUBLE_EQ(load_per_element(LoadRule::Printed, 15.0, 2e-10, 40, r_eq, 0.0), 15.0 * M_PI * r_eq * r_eq);
  EXPECT_DOUBLE_EQ(load_per_element(LoadRule::Force, 15.0, 2e-10, 40, r_eq, 3e-12), 3e-12);
  // Total: the same load on the layer whatever it holds (35 or 62 elements).
  EXPECT_DOUBLE_EQ(load_per_element(LoadRule::Total, 15.0, 2e-10, 35, r_eq, 35 * 3e-12), 3e-12);
  EXPECT_DOUBLE_EQ(62 * load_per_element(LoadRule::Total, 15.0, 2e-10, 62, r_eq, 35 * 3e-12), 35 * 3e-12);
  EXPECT_DOUBLE_EQ(implied_stress(15.0 * 2e-10 / 40, 40, 2e-10), 15.0);
  EXPECT_EQ(implied_stress(1.0, 40, 0.0), 0.0);
  // The authors' "15 Pa" input (15169.35 fN per top element) is about a tenth of the printed rule.
  const double printed = load_per_element(LoadRule::Printed, 15.0, 0.0, 1, r_eq, 0.0);
  EXPECT_NEAR(15169.35e-15 / printed, 0.0983, 5e-4);
}

TEST(CreepGeometry, ConnectivityCountsPiecesAndPlateLinks) {
  test_support::CellSpec c;
  c.elements = 100;
  EngineConfig cfg = test_support::cell_config(c);
  Engine e(cfg);
  const double r_eq = cfg.pairs.intra(0).r_eq;
  test_support::add_round_cell(e, c, {0, 0, 0});
  test_support::add_round_cell(e, c, {0, 0, 40 * r_eq});  // far away: a second piece
  ElementInit lone;                                     // one stray element: below min_piece
  lone.position = {0, 80 * r_eq, 0};
  lone.drag = cfg.sce_drag[0];
  e.add_element(lone);
  const auto& list = e.current_neighbor_list();
  Connectivity k = connectivity(e.elements, list, cfg.box, 1.5 * r_eq, 2);
  EXPECT_EQ(k.pieces, 2u);
  EXPECT_EQ(k.largest, 100u);
  EXPECT_EQ(k.plate_links, 0u);
  // Flag the upper half of the first ball as a plate: links across its boundary, none in the other ball.
  std::size_t expected = 0;
  ElementStore& s = e.elements;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.cell[i] == 0 && s.position[i].z > 0) s.flags[i] |= flag::kPlate;
  for (Slot i = 0; i < s.slots(); ++i)
    for (Slot j = i + 1; j < s.slots(); ++j)
      if (((s.flags[i] ^ s.flags[j]) & flag::kPlate) && norm2(s.position[i] - s.position[j]) < 2.25 * r_eq * r_eq) ++expected;
  k = connectivity(s, list, cfg.box, 1.5 * r_eq, 2);
  EXPECT_GT(expected, 10u);
  EXPECT_EQ(k.plate_links, expected);
  EXPECT_EQ(connectivity(s, list, cfg.box, 1.5 * r_eq, 1).pieces, 3u);  // the stray element counts now
}

TEST(CylinderWall, ForceIsMinusTheGradientAndPointsInward) {
  Wall w;
  w.shape = Wall::Shape::Cylinder;
  w.axis = 2;
  w.center = {1.0, -2.0, 5.0};
  w.radius = 4.0;
  w.law = {potentials::Lj93Form::Lammps, 0.3, 0.6, 2.5};
  const double h = 1e-6;
  for (const Vec3 x : {Vec3{3.5, -2.0, 0.0}, Vec3{1.0, 1.2, 7.0}, Vec3{-1.2, -4.1, -3.0}, Vec3{2.0, 0.5, 1.0}}) {
    EXPECT_NEAR(w.distance(x), 4.0 - std::hypot(x.x - 1.0, x.y + 2.0), 1e-15);
    const Vec3 f = w.force(x);
    for (int a = 0; a < 3; ++a) {
      Vec3 xp = x, xm = x;
      xp[a] += h, xm[a] -= h;
      EXPECT_NEAR(f[a], -(w.energy(xp) - w.energy(xm)) / (2 * h), 1e-6 * (std::abs(f[a]) + 1e-3)) << a;
    }
    EXPECT_EQ(f.z, 0.0);
    // Inward (towards the axis) where the law repels, r below the minimum 0.858 sigma.
    if (w.distance(x) < 0.858 * 0.6) {
      EXPECT_LT(dot(f, w.radial(x)), 0.0);
    }
  }
  EXPECT_EQ(norm2(w.force({1.0, -2.0, 3.0})), 0.0);  // on the axis: no direction, far beyond the cutoff
  // A plane wall keeps its law: F along its normal only.
  Wall p;
  p.axis = 1, p.position = 2.0, p.side = -1, p.law = w.law;
  const Vec3 fp = p.force({0.3, 1.7, 9.0});
  EXPECT_EQ(fp.x, 0.0);
  EXPECT_EQ(fp.z, 0.0);
  EXPECT_NEAR(fp.y, -potentials::wall_force(p.law, 0.3), 1e-12 * std::abs(fp.y));
}

namespace {

struct PlateRun {
  std::map<ElementId, Vec3> start, end;  // positions by id
  std::map<ElementId, std::uint32_t> flags;
  Vec3 first_expected{};  // dt/eta times the plate members' mean force at the first step (noise off)
};

// A ball with its top cap flagged as a plate (each member loaded with `load`) and its bottom cap frozen.
PlateRun run_plate(int threads, bool noise, int steps, Vec3 load) {
  omp_set_num_threads(threads);
  test_support::CellSpec c;
  c.elements = 300;
  EngineConfig cfg = test_support::cell_config(c, 1e-4);
  if (noise) cfg.noise = {Noise::Mode::Diffusion, 0.0, 1.6e-13};
  Engine e(cfg);
  const double r_eq = cfg.pairs.intra(0).r_eq;
  test_support::add_round_cell(e, c, {0, 0, 0});
  e.compute_forces();  // builds (and sorts) first: the slots below stay valid for this step
  ElementStore& s = e.elements;
  PlateRun out;
  Vec3 mean{};
  std::size_t n = 0;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (s.position[i].z > 2.0 * r_eq) s.flags[i] |= flag::kPlate, e.set_external_force(i, load);
    if (s.position[i].z < -2.0 * r_eq) s.flags[i] |= flag::kFrozen;
    if (s.flags[i] & flag::kPlate) mean += e.forces()[i] + load, ++n;
    out.start[s.id[i]] = s.position[i];
    out.flags[s.id[i]] = s.flags[i];
  }
  out.first_expected = (cfg.dt / cfg.sce_drag[0] / static_cast<double>(n)) * mean;
  e.run(static_cast<std::uint64_t>(steps));
  for (Slot i = 0; i < s.slots(); ++i) out.end[s.id[i]] = s.position[i];
  return out;
}

}  // namespace

TEST(RigidPlate, MembersMoveTogetherWithTheMeanForce) {
  const PlateRun r = run_plate(1, false, 1, {0, 0, 50e-12});
  std::size_t members = 0, frozen_still = 0, free_moved = 0;
  for (const auto& [id, x0] : r.start) {
    const Vec3 d = r.end.at(id) - x0;
    const std::uint32_t f = r.flags.at(id);
    if (f & flag::kPlate) {
      ++members;
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(d[a], r.first_expected[a], 1e-12 * norm(r.first_expected) + 1e-20) << id;  // + round-off of |x| ~ 1e-5 m
    } else if (f & flag::kFrozen) {
      frozen_still += norm2(d) == 0.0;
    } else {
      free_moved += norm2(d) > 0.0;
    }
  }
  EXPECT_GT(members, 20u);
  EXPECT_GT(frozen_still, 20u);
  EXPECT_GT(free_moved, 100u);
  EXPECT_GT(r.first_expected.z, 0.0);  // 50 pN per member outweighs the cap's mean cohesive pull
}

TEST(RigidPlate, StaysRigidUnderNoiseAndIsIdenticalAtAnyThreadCount) {
  const PlateRun one = run_plate(1, true, 400, {0, 0, 1e-12});
  const PlateRun two = run_plate(2, true, 400, {0, 0, 1e-12});
  ASSERT_EQ(one.end.size(), two.end.size());
  for (auto a = one.end.begin(), b = two.end.begin(); a != one.end.end(); ++a, ++b)
    ASSERT_EQ(std::memcmp(&a->second, &b->second, sizeof(Vec3)), 0) << a->first;
  // Rigid: every member shifted by the same vector (pairwise distances kept), frozen ones not at all.
  const double r_eq = test_support::scaled({}).r_eq * std::cbrt(200.0 / 300.0);
  std::optional<Vec3> shift;
  std::size_t members = 0;
  for (const auto& [id, x0] : one.start) {
    const Vec3 d = one.end.at(id) - x0;
    if (one.flags.at(id) & flag::kFrozen) {
      EXPECT_EQ(norm2(d), 0.0);
    }
    if (!(one.flags.at(id) & flag::kPlate)) continue;
    ++members;
    if (!shift) shift = d;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(d[a], (*shift)[a], 1e-9 * r_eq);
  }
  EXPECT_GT(members, 20u);
  EXPECT_GT(norm(*shift), 1e-3 * r_eq);
}
