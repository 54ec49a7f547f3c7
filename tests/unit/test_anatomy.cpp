// Cell anatomy (Sec. 2.2): membrane detection on synthetic shapes and equilibrated cells, touching
// cells, shape fit and polarity, nucleus insertion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <map>
#include <set>

#include "../support/cells.hpp"
#include "../support/random_system.hpp"
#include "sempp/cell/anatomy.hpp"
#include "sempp/core/error.hpp"
#include "sempp/potentials/pair_resolve.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

namespace {

// Default detection parameters of the membrane process, in units of r_eq.
cell::MembraneParams membrane_params(int dim, double r_eq) {
  cell::MembraneParams p;
  p.radius = {(dim == 2 ? 1.4 : 1.45) * r_eq};
  p.normal_radius = {2.0 * r_eq};
  p.r_eq = {r_eq};
  p.bulk_density = {cell::bulk_density_3d(r_eq)};
  p.beta_threshold = 100.0 * std::numbers::pi / 180.0;
  p.n_int_threshold = 17;
  p.n_ext_threshold = 0;
  return p;
}

// An engine holding the given points as one cell (no dynamics), lists built.
std::unique_ptr<Engine> static_cell(int dim, const std::vector<Vec3>& pts, double r_eq) {
  test_support::CellSpec c;
  c.dim = dim;
  auto cfg = test_support::cell_config(c);
  cfg.pairs = PairTable({TypeLaws{{1.0, r_eq, 2.0, 2.0}, {0.4, r_eq, 2.0, 2.0}}});
  cfg.skin = 0.3 * r_eq;
  auto e = std::make_unique<Engine>(cfg);
  add_cell_at(*e, 0, {0, 0, 0}, pts, 1.0);
  e->compute_forces();
  return e;
}

struct Misclassified {
  std::size_t wrong = 0, total = 0, membrane = 0, normals_ok = 0;
};

// Synthetic lattice shapes: the outer layer is the set of points with fewer than 6 (2D) or 12 (3D)
// nearest lattice neighbours inside the shape.
Misclassified check_lattice(int dim, int n, double spacing, double r_eq) {
  const auto pts = close_packed_ball(dim, n, spacing);
  auto e = static_cell(dim, pts, r_eq);
  cell::detect_membrane(e->elements, e->neighbor_list(), e->config().box, membrane_params(dim, r_eq));
  Misclassified m;
  const ElementStore& s = e->elements;
  for (Slot i = 0; i < s.slots(); ++i) {
    int nn = 0;
    for (Slot j = 0; j < s.slots(); ++j)
      if (j != i && norm(s.position[j] - s.position[i]) < 1.01 * spacing) ++nn;
    const bool outer = nn < (dim == 2 ? 6 : 12);
    const bool flagged = s.flags[i] & flag::kMembrane;
    m.wrong += outer != flagged ? 1 : 0;
    ++m.total;
    if (flagged) {
      ++m.membrane;
      const Vec3 radial = s.position[i] * (1.0 / norm(s.position[i]));
      m.normals_ok += dot(radial, s.normal[i]) > std::cos(30.0 * std::numbers::pi / 180.0) ? 1 : 0;
    }
  }
  return m;
}

}  // namespace

TEST(Membrane, SyntheticShapesOuterLayerAndNormals) {
  // Spacings around the law's equilibrium (0.982 r_eq hexagonal, 0.917 r_eq fcc) and r_eq itself.
  for (int dim : {2, 3})
    for (int n : {100, 1000, 4000})
      for (double spacing : {dim == 2 ? 0.98 : 0.917, 1.0}) {
        if (dim == 2 && n == 4000) continue;
        const Misclassified m = check_lattice(dim, n, spacing, 1.0);
        std::printf("%dD N=%d spacing %.3f: %zu/%zu misclassified, %zu membrane, %zu normals within 30 deg\n", dim, n,
                    spacing, m.wrong, m.total, m.membrane, m.normals_ok);
        EXPECT_LE(m.wrong, m.total / 20) << dim << "D N=" << n << " spacing " << spacing;
        EXPECT_GE(m.normals_ok * 10, m.membrane * 9) << dim << "D N=" << n << " spacing " << spacing;
      }
}

namespace {

struct Bins {
  int theta, phi;  // 3D: theta bands of equal cos(theta) (equal solid angle), 2D: phi only
  int of(const Vec3& d, int dim) const {
    const double ph = std::atan2(d.y, d.x) + std::numbers::pi;
    const int bp = std::min(phi - 1, static_cast<int>(ph / (2 * std::numbers::pi) * phi));
    if (dim == 2) return bp;
    const double ct = d.z / norm(d);
    const int bt = std::min(theta - 1, static_cast<int>((ct + 1.0) / 2.0 * theta));
    return bt * phi + bp;
  }
};

struct ClosedLayer {
  std::size_t bins = 0, outermost_missed = 0, deep_flagged = 0, membrane = 0, exposed = 0, exposed_missed = 0;
  double missed_depth = 0.0;  // largest depth below the cell's outer radius of a missed outermost element (r_eq)
  int ring_components = 0;
  std::size_t ring_degree_below_2 = 0;
};

// The acceptance criteria of a closed membrane: 2D, the membrane elements linked within R_2d form
// one ring (connected, every element with >= 2 membrane neighbours); 3D, in each of 120 equal
// solid-angle bins (seen from the centroid) the outermost element is membrane; both, no element
// more than 2 r_eq inside the outermost element of its bin is membrane.
ClosedLayer check_closed(const Engine& e, double r_eq, double link) {
  const ElementStore& s = e.elements;
  const int dim = e.config().box.dim;
  const auto shape = cell::fit_shapes(s, e.cells.size(), e.config().box);
  ClosedLayer out;
  for (CellId c = 0; c < e.cells.size(); ++c) {
    const Bins bins{dim == 3 ? 10 : 1, dim == 3 ? 12 : 36};
    std::map<int, std::pair<double, Slot>> outer;
    std::vector<Slot> members;
    for (Slot i = 0; i < s.slots(); ++i) {
      if (!s.alive(i) || s.cell[i] != c || s.kind[i] != ElementKind::Sce) continue;
      members.push_back(i);
      const Vec3 d = s.position[i] - shape[c].centroid;
      auto& o = outer[bins.of(d, dim)];
      if (norm(d) > o.first) o = {norm(d), i};
    }
    out.bins += outer.size();
    double r_out = 0.0;
    for (const auto& [b, o] : outer) r_out = std::max(r_out, o.first);
    for (const auto& [b, o] : outer)
      if (!(s.flags[o.second] & flag::kMembrane)) {
        ++out.outermost_missed;
        out.missed_depth = std::max(out.missed_depth, (r_out - o.first) / r_eq);
      }
    // Exposed elements: no element of the cell lies farther out within the cone that an element
    // of diameter r_eq subtends at this one's distance from the centroid.
    for (Slot i : members) {
      const Vec3 di = s.position[i] - shape[c].centroid;
      const double ri = norm(di);
      const double cos_cone = std::cos(std::asin(std::min(1.0, 0.5 * r_eq / ri)));
      bool exposed = true;
      for (Slot j : members) {
        const Vec3 dj = s.position[j] - shape[c].centroid;
        if (norm(dj) > ri && dot(di, dj) > cos_cone * ri * norm(dj)) {
          exposed = false;
          break;
        }
      }
      if (exposed) ++out.exposed, out.exposed_missed += (s.flags[i] & flag::kMembrane) ? 0 : 1;

    }
    std::vector<Slot> ring;
    for (Slot i : members) {
      const Vec3 d = s.position[i] - shape[c].centroid;
      const bool flagged = s.flags[i] & flag::kMembrane;
      if (flagged) ring.push_back(i), ++out.membrane;
      if (flagged && outer[bins.of(d, dim)].first - norm(d) > 2.0 * r_eq) ++out.deep_flagged;
    }
    if (dim == 2) {
      std::vector<std::size_t> parent(ring.size());
      std::iota(parent.begin(), parent.end(), 0);
      auto find = [&](std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
      };
      for (std::size_t a = 0; a < ring.size(); ++a) {
        int degree = 0;
        for (std::size_t b = 0; b < ring.size(); ++b)
          if (a != b && norm(s.position[ring[a]] - s.position[ring[b]]) < link) ++degree, parent[find(a)] = find(b);
        out.ring_degree_below_2 += degree < 2 ? 1 : 0;
      }
      for (std::size_t a = 0; a < ring.size(); ++a) out.ring_components += find(a) == a ? 1 : 0;
    }
  }
  return out;
}

std::unique_ptr<Engine> equilibrated_cell(int dim, int n, std::uint64_t steps, int cells = 1) {
  test_support::CellSpec c;
  c.dim = dim;
  c.elements = n;
  EngineConfig cfg = test_support::cell_config(c);
  cfg.noise = {Noise::Mode::Temperature, 298.0, 0.0};
  auto e = std::make_unique<Engine>(cfg);
  const double R = 0.93 * c.radius;
  for (int k = 0; k < cells; ++k) test_support::add_round_cell(*e, c, {(2 * k - (cells - 1)) * R, 0, 0});
  e->run(steps);
  return e;
}

}  // namespace

TEST(Membrane, EquilibratedCellsHaveOneClosedLayer) {
  for (int dim : {2, 3})
    for (int n : {100, 1000}) {
      auto e = equilibrated_cell(dim, n, n >= 1000 ? 8000 : 4000);
      const double r_eq = e->config().pairs.intra(0).r_eq;
      auto p = membrane_params(dim, r_eq);
      cell::detect_membrane(e->elements, e->current_neighbor_list(), e->config().box, p);
      const ClosedLayer m = check_closed(*e, r_eq, p.radius[0]);
      std::printf("%dD N=%d: %zu membrane, %zu bins, %zu outermost missed (deepest %.2f r_eq below the outer radius), "
                  "%zu/%zu exposed missed, %zu flagged deeper than 2 r_eq, ring components %d, ring elements with < 2 "
                  "links %zu\n",
                  dim, n, m.membrane, m.bins, m.outermost_missed, m.missed_depth, m.exposed_missed, m.exposed,
                  m.deep_flagged, m.ring_components, m.ring_degree_below_2);
      EXPECT_EQ(m.deep_flagged, 0u) << dim << "D N=" << n;
      EXPECT_EQ(m.exposed_missed, 0u) << dim << "D N=" << n;
      if (dim == 2) {
        EXPECT_EQ(m.ring_components, 1) << "N=" << n;
        EXPECT_EQ(m.ring_degree_below_2, 0u) << "N=" << n;
      } else if (n >= 1000) {
        // 120 bins of equal solid angle. At N = 100 most of them hold no surface element at all
        // (the outermost element of such a bin lies inside): the exposed-element test above is
        // the same criterion at the resolution of the elements.
        EXPECT_GE(m.bins, 100u);
        EXPECT_EQ(m.outermost_missed, 0u) << "N=" << n;
      }
    }
}

TEST(Membrane, ContactRegionIsMembraneOnBothSides) {
  for (int dim : {2, 3}) {
    auto e = equilibrated_cell(dim, 300, 6000, 2);
    const double r_eq = e->config().pairs.intra(0).r_eq;
    auto p = membrane_params(dim, r_eq);
    cell::detect_membrane(e->elements, e->current_neighbor_list(), e->config().box, p);
    const ElementStore& s = e->elements;
    std::size_t contact = 0, contact_membrane = 0;
    std::set<CellId> sides;
    for (Slot i = 0; i < s.slots(); ++i) {
      bool touches = false;
      for (Slot j = 0; j < s.slots() && !touches; ++j)
        touches = s.cell[j] != s.cell[i] && norm(s.position[j] - s.position[i]) < 1.2 * r_eq;
      if (!touches) continue;
      ++contact;
      sides.insert(s.cell[i]);
      contact_membrane += (s.flags[i] & flag::kMembrane) ? 1 : 0;
    }
    std::printf("%dD: %zu contact elements, %zu of them membrane\n", dim, contact, contact_membrane);
    EXPECT_EQ(sides.size(), 2u) << "the cells must touch";
    EXPECT_GE(contact, 6u);
    EXPECT_EQ(contact_membrane, contact) << dim << "D";
  }
}

TEST(Shape, EllipseAndEllipsoidOfKnownAxes) {
  // Points uniform in an ellipse (a, b) = (2, 1) rotated by 30 degrees, and in an ellipsoid (3, 2, 1).
  for (int dim : {2, 3}) {
    ElementStore s;
    const double angle = 30.0 * std::numbers::pi / 180.0;
    const Vec3 axis{std::cos(angle), std::sin(angle), 0.0};
    std::size_t n = 0;
    for (std::uint64_t k = 0; n < 20000; ++k) {
      const auto u = rng::uniforms({5, rng::Stream::Initialization, k, 0});
      const Vec3 q{2 * u[0] - 1, 2 * u[1] - 1, dim == 3 ? 2 * u[2] - 1 : 0.0};
      if (norm2(q) > 1.0) continue;
      const Vec3 r{(dim == 3 ? 3.0 : 2.0) * q.x, (dim == 3 ? 2.0 : 1.0) * q.y, q.z};  // axes before rotation
      ElementInit init;
      init.position = {axis.x * r.x - axis.y * r.y + 5.0, axis.y * r.x + axis.x * r.y - 2.0, r.z};
      init.drag = 1.0;
      s.add(init);
      ++n;
    }
    Box box;
    box.dim = dim;
    const auto shapes = cell::fit_shapes(s, 1, box);
    EXPECT_NEAR(shapes[0].centroid.x, 5.0, 0.05);
    EXPECT_NEAR(std::abs(dot(shapes[0].major, axis)), 1.0, 1e-4) << dim << "D";
    EXPECT_NEAR(shapes[0].elongation, dim == 3 ? 3.0 : 2.0, 0.03) << dim << "D";
  }
}

TEST(Shape, MergedPartialSumsFitTheSameShape) {
  // A cell's positions split among three holders (as MPI ranks hold them), each summed about its
  // own first position, merged: the same centroid, axis and elongation as one pass over them all,
  // in a periodic box too (the cell straddles its boundary).
  for (int dim : {2, 3}) {
    Box box;
    box.dim = dim;
    box.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Periodic};
    box.lo = {0.0, 0.0, 0.0}, box.hi = {40.0, 40.0, 40.0};
    std::vector<Vec3> all;
    for (std::uint64_t k = 0; k < 300; ++k) {
      const auto u = rng::normals({9, rng::Stream::Initialization, k, 1});
      all.push_back(box.wrap(Vec3{39.5 + 2.0 * u[0], 3.0 + 0.7 * u[1] + 0.4 * u[0], dim == 3 ? 1.2 * u[2] : 0.0}));
    }
    cell::ShapeSums parts[3], merged;
    for (std::size_t k = 0; k < all.size(); ++k) parts[(k * 7) % 3].add(box, all[k]);
    for (const auto& p : parts) merged.merge(box, p);
    const cell::Shape one = cell::fit_shape(all, box), two = merged.shape(box);
    EXPECT_EQ(two.elements, one.elements);
    EXPECT_LT(norm(box.minimum_image(two.centroid - one.centroid)), 1e-12) << dim << "D";
    EXPECT_NEAR(std::abs(dot(two.major, one.major)), 1.0, 1e-12) << dim << "D";
    EXPECT_NEAR(two.elongation, one.elongation, 1e-12 * one.elongation) << dim << "D";
    EXPECT_GT(one.elongation, 1.5);  // a clearly oriented shape: the axis test means something
  }
}

TEST(Shape, StretchedCellPolarityFollowsTheStretch) {
  auto e = equilibrated_cell(3, 400, 3000);
  ElementStore& s = e->elements;
  const Vec3 u = Vec3{1.0, 1.0, 0.5} * (1.0 / std::sqrt(2.25));
  const auto before = cell::fit_shapes(s, 1, e->config().box);
  for (Slot i = 0; i < s.slots(); ++i) {  // affine stretch by 1.3 along u about the centroid
    const Vec3 d = s.position[i] - before[0].centroid;
    s.position[i] += 0.3 * dot(d, u) * u;
  }
  const auto after = cell::fit_shapes(s, 1, e->config().box);
  EXPECT_LT(before[0].elongation, 1.15);
  EXPECT_NEAR(after[0].elongation, 1.3, 0.1);
  EXPECT_GT(std::abs(dot(after[0].major, u)), 0.99);
}

TEST(Shape, PolarityKeepsItsSignWhileTheShapeTurns) {
  // An ellipse turning by 5 degrees per evaluation: the raw eigenvector sign is arbitrary, the
  // oriented polarity turns smoothly.
  Vec3 polarity{};
  int raw_flips = 0;
  Vec3 previous_raw{};
  for (int k = 0; k <= 72; ++k) {
    const double a = k * 5.0 * std::numbers::pi / 180.0;
    ElementStore s;
    for (int m = 0; m < 400; ++m) {
      const double t = 2 * std::numbers::pi * m / 400.0, rr = std::sqrt((m % 7 + 1) / 7.0);
      ElementInit init;
      const double x = 2.0 * rr * std::cos(t), y = rr * std::sin(t);
      init.position = {std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y, 0.0};
      init.drag = 1.0;
      s.add(init);
    }
    Box box;
    box.dim = 2;
    const Vec3 raw = cell::fit_shapes(s, 1, box)[0].major;
    if (k > 0 && dot(raw, previous_raw) < 0) ++raw_flips;
    previous_raw = raw;
    const Vec3 next = cell::orient_like(raw, polarity);
    if (k > 0) {
      EXPECT_GT(dot(next, polarity), std::cos(6.0 * std::numbers::pi / 180.0)) << "step " << k;
    }
    polarity = next;
    if (k == 36) {
      EXPECT_NEAR(polarity.x, -1.0, 1e-6);  // half a turn: it followed, not snapped back
    }
  }
  EXPECT_NEAR(polarity.x, 1.0, 1e-6);  // a full turn
  EXPECT_GT(raw_flips, 0);               // the raw axis did flip: the test means something
  std::printf("raw eigenvector sign flips: %d\n", raw_flips);
}

namespace {

Scenario one_cell_scenario(int dim, int n) {
  Scenario sc;
  sc.system.dimension = dim;
  sc.system.box.dim = dim;
  sc.system.noise.temperature = 298.0;
  CellTypeDef t;
  t.name = "cell";
  t.elements = n;
  sc.types = {t};
  CellDef c;
  c.type = "cell";
  sc.cells = {c};
  sc.output.frames = false;
  return sc;
}

StageDef stage(std::string name, double duration, std::vector<std::string> processes = {}) {
  StageDef s;
  s.name = std::move(name);
  s.duration = duration;
  s.dt = 1e-3;
  s.processes = std::move(processes);
  return s;
}

}  // namespace

// nucleus_strength scales u0 of the nucleus law with the elements of its own cell only: the force
// at every distance is that factor times the strength-1 force (reference: the law evaluated
// directly with u0 scaled), and a nucleus meets other cells by the unchanged inter-cell law.
TEST(Nucleus, StrengthScalesTheLawWithinItsCellOnly) {
  const double r_eq = 1e-6, radius = 3e-6;
  TypeLaws base{{1e-18, r_eq, 2.0, 2.0}, {0.4e-18, r_eq, 2.0, 2.0}};
  TypeLaws strong = base;
  strong.nucleus_strength = 3.0;
  const PairTable one({base}), three({strong});
  const PairMember nucleus{0, 0, ElementKind::Nucleus, 1.0, PhiState::Steady, radius};
  const PairMember own{0, 0, ElementKind::Sce, 1.0, PhiState::Steady, 0.0};
  const PairMember other{1, 0, ElementKind::Sce, 1.0, PhiState::Steady, 0.0};
  potentials::MorseParams scaled = base.intra;
  scaled.u0 *= 3.0;
  const potentials::MorseLaw reference = potentials::MorseLaw::from(scaled);
  const potentials::NucleusShift shift{radius - r_eq, 0.5 * r_eq};
  for (double r = radius - 0.8 * r_eq; r < radius + 2.4 * r_eq; r += 0.05 * r_eq) {
    const double f1 = pair_force_over_r(resolve_pair(one, nucleus, own), r * r);
    const double f3 = pair_force_over_r(resolve_pair(three, nucleus, own), r * r);
    EXPECT_NEAR(f3, potentials::nucleus_force_over_r(reference, shift, r * r, 1.0), 1e-12 * std::abs(f3)) << r;
    EXPECT_NEAR(f3, 3.0 * f1, 1e-12 * std::abs(f3)) << r;
    EXPECT_EQ(pair_force_over_r(resolve_pair(three, nucleus, other), r * r),
              pair_force_over_r(resolve_pair(one, nucleus, other), r * r)) << r;
  }
  EXPECT_EQ(pair_cutoff(resolve_pair(three, nucleus, own)), pair_cutoff(resolve_pair(one, nucleus, own)));
  TypeLaws bad = base;
  bad.nucleus_strength = 0.0;
  EXPECT_THROW(PairTable({bad}), InputError);
}

TEST(Nucleus, InsertedNucleusKeepsElementsOutAndTheyGatherAtItsRadius) {
  for (auto [dim, fraction] : {std::pair{2, 0.05}, std::pair{2, 0.1}, std::pair{2, 0.2}, std::pair{3, 0.1},
                                std::pair{3, 0.2}}) {
    Scenario sc = one_cell_scenario(dim, dim == 3 ? 1000 : 300);
    sc.stages = {stage("relax", 2.0), stage("insert", 4.0, {"nucleus"}), stage("settle", 4.0)};
    sc.processes["nucleus"] = {{"volume_fraction", fraction}, {"ramp", 3.0}};
    Simulation sim(sc);
    RunObserver quiet;
    sim.run(quiet);
    const ElementStore& s = sim.engine().elements;
    const double r_eq = sim.scaled()[0].r_eq;
    Slot nucleus = kNoSlot;
    std::size_t sce = 0;
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i)) (s.kind[i] == ElementKind::Nucleus ? nucleus = i : ++sce);
    ASSERT_NE(nucleus, kNoSlot);
    EXPECT_EQ(s.phi[nucleus], 1.0);
    EXPECT_EQ(sce, static_cast<std::size_t>(std::llround((1.0 - fraction) * (dim == 3 ? 1000 : 300))));
    const double R = s.radius[nucleus];
    double closest = 1e300;
    std::vector<int> histogram(40, 0);  // bins of r_eq / 4 from the nucleus centre
    for (Slot i = 0; i < s.slots(); ++i) {
      if (!s.alive(i) || i == nucleus) continue;
      const double r = norm(s.position[i] - s.position[nucleus]);
      closest = std::min(closest, r);
      histogram[std::min<std::size_t>(39, static_cast<std::size_t>(r / (0.25 * r_eq)))]++;
    }
    // Number density of elements in shells about the nucleus: counts / r^(d-1).
    std::vector<double> density(histogram.size());
    for (std::size_t b = 0; b < histogram.size(); ++b)
      density[b] = histogram[b] / std::pow((static_cast<double>(b) + 0.5) * 0.25, dim - 1);
    // The first maximum: elements layer against the nucleus as against a wall, and the first layer
    // is the one the shifted law places at R_nuc (further layers follow about r_eq apart).
    std::size_t peak = 0;
    while (peak + 1 < density.size() && (density[peak] == 0.0 || density[peak + 1] > density[peak])) ++peak;
    const double peak_r = (static_cast<double>(peak) + 0.5) * 0.25 * r_eq;
    std::printf("%dD f = %.2f: R_nuc = %.3f r_eq, closest element %.3f r_eq, first peak of the element density "
                "about the nucleus at %.3f r_eq\n", dim, fraction, R / r_eq, closest / r_eq, peak_r / r_eq);
    EXPECT_GE(closest, R - 0.5 * r_eq) << dim << "D";
    EXPECT_NEAR(peak_r, R, 0.5 * r_eq) << dim << "D";
    // The membrane with a nucleus inside: a closed outer layer, nothing deep flagged.
    ElementStore& store = sim.engine().elements;
    cell::detect_membrane(store, sim.engine().current_neighbor_list(), sim.engine().config().box,
                          membrane_params(dim, r_eq));
    const ClosedLayer m = check_closed(sim.engine(), r_eq, membrane_params(dim, r_eq).radius[0]);
    std::printf("   membrane: %zu flagged deeper than 2 r_eq, %zu/%zu exposed elements missed\n", m.deep_flagged,
                m.exposed_missed, m.exposed);
    EXPECT_EQ(m.deep_flagged, 0u) << dim << "D";
    // At most 5 %: the exposed-element test also catches the bottoms of pits in the surface left
    // by removing the central elements (9 of 394 in 3D even without the nucleus's neighbour credit).
    EXPECT_LE(m.exposed_missed * 20, m.exposed) << dim << "D";
  }
}

TEST(Membrane, OwnNucleusIsNotABoundary) {
  // A lattice ball (disc) with its central 10 % replaced by a nucleus: the elements around the
  // nucleus stay interior, the outer layer is membrane.
  for (int dim : {2, 3}) {
    const int n = dim == 3 ? 3000 : 1000;
    const double spacing = dim == 3 ? 0.917 : 0.98;
    auto pts = close_packed_ball(dim, n, spacing);
    double r_out = 0.0;
    for (const Vec3& x : pts) r_out = std::max(r_out, norm(x));
    const std::size_t removed = n / 10;
    pts.erase(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(removed));  // nearest the centre first
    const double r_hole = norm(pts.front());
    auto e = static_cell(dim, pts, 1.0);
    ElementInit nucleus;
    nucleus.cell = 0;
    nucleus.kind = ElementKind::Nucleus;
    nucleus.radius = r_hole;  // element centres sit at R_nuc
    nucleus.drag = 50.0;
    e->add_element(nucleus);
    const auto& list = e->current_neighbor_list();
    cell::detect_membrane(e->elements, list, e->config().box, membrane_params(dim, 1.0));
    const ElementStore& s = e->elements;
    std::size_t around = 0, around_flagged = 0, outer = 0, outer_missed = 0;
    for (Slot i = 0; i < s.slots(); ++i) {
      if (s.kind[i] != ElementKind::Sce) continue;
      const double r = norm(s.position[i]);
      const bool flagged = s.flags[i] & flag::kMembrane;
      if (r < r_hole + 1.0) ++around, around_flagged += flagged ? 1 : 0;
      if (r > r_out - 0.5) ++outer, outer_missed += flagged ? 0 : 1;
    }
    std::printf("%dD: %zu/%zu elements around the nucleus flagged, %zu/%zu outer elements missed\n", dim,
                around_flagged, around, outer_missed, outer);
    EXPECT_GT(around, 20u);
    EXPECT_EQ(around_flagged, 0u) << dim << "D";
    EXPECT_EQ(outer_missed, 0u) << dim << "D";
  }
}

TEST(Density, CountsEqualBruteForce) {
  for (bool periodic : {false, true}) {
    test_support::RandomSystemSpec spec;
    spec.periodic = periodic;
    spec.elements = 1500;
    spec.density = 0.7;
    spec.nuclei = 0;
    Engine e(test_support::random_config(spec));
    test_support::fill_random(e, spec);
    const std::vector<double> radius = {1.5, 1.8};  // per type (r_eq = 1 and 1.2)
    cell::count_density(e.elements, e.current_neighbor_list(), e.config().box, radius);
    const ElementStore& s = e.elements;
    std::size_t checked = 0;
    for (Slot i = 0; i < s.slots(); ++i) {
      if (!s.alive(i)) continue;
      int d_int = 0, d_ext = 0;
      for (Slot j = 0; j < s.slots(); ++j)
        if (j != i && s.alive(j) && norm(e.config().box.minimum_image(s.position[j] - s.position[i])) < radius[s.type[i]])
          (s.cell[j] == s.cell[i] ? d_int : d_ext)++;
      EXPECT_EQ(s.density_int[i], d_int) << "slot " << i;
      EXPECT_EQ(s.density_ext[i], d_ext) << "slot " << i;
      checked += d_ext > 0 ? 1 : 0;
    }
    EXPECT_GT(checked, 100u);
  }
}

TEST(Polarity, ImposedPolarityDiffusesRotationally) {
  // <p(t) . p(0)> = exp(-(d - 1) D_r t) for rotational diffusion in d dimensions.
  for (int dim : {2, 3}) {
    Scenario sc;
    sc.system.dimension = dim;
    sc.system.box.dim = dim;
    sc.system.noise.temperature = 0.0;
    CellTypeDef t;
    t.name = "cell";
    t.elements = 1;
    sc.types = {t};
    LatticeDef l;
    l.type = "cell";
    l.kind = dim == 2 ? "square" : "cubic";
    l.count = {20, 20, dim == 3 ? 2 : 1};
    l.spacing = 100e-6;  // far beyond the cutoff
    l.shape = CellShape::Element;
    sc.lattices = {l};
    sc.stages = {stage("turn", 0.5, {"polarity"})};
    const double D_r = 1.0;
    sc.processes["polarity"] = {{"mode", std::string("imposed")},
                                {"direction", std::vector<double>{0.0, 1.0, 0.0}},
                                {"rotational_diffusion", D_r},
                                {"interval", 0.0}};
    sc.output.frames = false;
    Simulation sim(sc);
    RunObserver quiet;
    sim.run(quiet);
    double mean = 0.0;
    std::size_t n = 0;
    for (const Cell& c : sim.engine().cells.rows) {
      EXPECT_NEAR(norm(c.polarity), 1.0, 1e-9);
      mean += c.polarity.y, ++n;
    }
    mean /= static_cast<double>(n);
    const double expected = std::exp(-(dim - 1) * D_r * 0.5);
    std::printf("%dD: <p(t).p(0)> = %.3f, expected %.3f (%zu cells)\n", dim, mean, expected, n);
    EXPECT_EQ(n, dim == 3 ? 800u : 400u);
    EXPECT_NEAR(mean, expected, 0.08) << dim << "D";  // about 3 standard errors
  }
}
