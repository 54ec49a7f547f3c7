// Neighbour lists against the all-pairs oracle after random moves, insertions and removals,
// periodic and open, 2D and 3D, with nuclei and swollen elements; forces of the pair loop
// against all-pairs forces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "../support/random_system.hpp"
#include "sempp/core/error.hpp"
#include "sempp/neighbors/all_pairs.hpp"
#include "sempp/neighbors/cell_grid.hpp"

using namespace sempp;

namespace {

// Interacting pairs as seen through the engine's lists.
std::vector<std::pair<ElementId, ElementId>> listed_pairs(const Engine& e) {
  const ElementStore& s = e.elements;
  const auto& list = e.neighbor_list();
  const Box& box = e.config().box;
  std::set<std::pair<ElementId, ElementId>> out;
  auto consider = [&](Slot i, Slot j) {
    if (!s.alive(i) || !s.alive(j)) return;
    const double rc = pair_cutoff(resolve_pair(s, e.config().pairs, i, j));
    Vec3 d = box.minimum_image(s.position[i] - s.position[j]);
    if (box.dim == 2) d.z = 0;
    if (norm2(d) < rc * rc) out.emplace(std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j]));
  };
  for (Slot i = 0; i < s.slots(); ++i)
    for (std::uint32_t k = 0; k < list.row_size(i); ++k) consider(i, list.row(i)[k]);
  for (const auto& [a, b] : list.long_pairs()) consider(a, b);
  return {out.begin(), out.end()};
}

void expect_forces_match_oracle(const Engine& e) {
  const auto oracle = neighbors::all_pairs_forces(e.elements, e.config().pairs, e.config().box);
  const auto& f = e.forces();
  double scale = 0.0;
  for (const Vec3& v : oracle) scale = std::max(scale, norm(v));
  for (Slot i = 0; i < e.elements.slots(); ++i) {
    if (!e.elements.alive(i)) continue;
    EXPECT_LE(norm(f[i] - oracle[i]), 1e-12 * (scale + 1.0)) << "slot " << i << " id " << e.elements.id[i];
  }
}

struct Case {
  int dim;
  bool periodic;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.dim << "D " << (c.periodic ? "periodic" : "open"); }
};

class NeighborLists : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(NeighborLists, EqualAllPairsOracleThroughMovesInsertionsRemovals) {
  test_support::RandomSystemSpec spec;
  spec.dim = GetParam().dim;
  spec.periodic = GetParam().periodic;
  spec.elements = spec.dim == 3 ? 1500 : 400;
  spec.density = spec.dim == 3 ? 0.7 : 0.9;
  Engine e(test_support::random_config(spec));
  test_support::fill_random(e, spec);
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double skin = e.config().skin;
  std::size_t incremental_rounds = 0;
  for (int round = 0; round < 40; ++round) {
    // Moves: mostly below skin/2 (lists stay), sometimes beyond (rebuild).
    const double amp = round % 7 == 6 ? 0.8 * skin : 0.12 * skin;
    for (Slot i = 0; i < e.elements.slots(); ++i)
      for (int a = 0; a < spec.dim; ++a) e.elements.position[i][a] += amp * u(gen) / std::sqrt(spec.dim);
    if (round % 7 == 1)  // a few elements jump past skin/2: re-listed one by one
      for (int k = 0; k < 5; ++k) {
        const Slot i = std::uniform_int_distribution<Slot>(0, static_cast<Slot>(e.elements.slots() - 1))(gen);
        e.elements.position[i][0] += 0.8 * skin;
      }
    // Insertions at parents' positions and removals.
    for (int k = 0; k < 6; ++k) {
      const Slot parent = std::uniform_int_distribution<Slot>(0, static_cast<Slot>(e.elements.slots() - 1))(gen);
      if (e.elements.alive(parent)) e.insert_copy(parent, 0.5);
      const Slot victim = std::uniform_int_distribution<Slot>(0, static_cast<Slot>(e.elements.slots() - 1))(gen);
      if (e.elements.alive(victim) && e.elements.kind[victim] == ElementKind::Sce) e.remove_now(victim);
    }
    if (round % 5 == 0 && e.elements.slots() > 0) {  // a second nucleus inserted at a nucleus (mitosis)
      for (Slot i = 0; i < e.elements.slots(); ++i)
        if (e.elements.alive(i) && e.elements.kind[i] == ElementKind::Nucleus) {
          e.insert_copy(i, 0.5);
          break;
        }
    }
    const std::size_t builds_before = e.neighbor_list().builds();
    e.compute_forces();
    incremental_rounds += e.neighbor_list().builds() == builds_before ? 1 : 0;
    const auto oracle = neighbors::all_interacting_pairs(e.elements, e.config().pairs, e.config().box);
    ASSERT_GT(oracle.size(), 100u);
    ASSERT_EQ(listed_pairs(e), oracle) << "round " << round;
    const auto& list = e.neighbor_list();  // symmetric rows (the kernel's row marking relies on it)
    for (Slot i = 0; i < e.elements.slots(); ++i) {
      // The kernel reads whole vectors of up to 8 lanes past a row's end: padding with i itself.
      ASSERT_EQ(list.stride() % 8, 0u) << "round " << round;
      ASSERT_LE(list.row_size(i), list.stride());
      for (std::uint32_t k = list.row_size(i); k < list.stride(); ++k) ASSERT_EQ(list.row(i)[k], i);
    }
    for (Slot i = 0; i < e.elements.slots(); ++i)
      for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
        const Slot j = list.row(i)[k];
        const Slot* rj = list.row(j);
        ASSERT_NE(std::find(rj, rj + list.row_size(j), i), rj + list.row_size(j))
            << "round " << round << ": " << j << " in row " << i << " but not " << i << " in row " << j;
      }
    expect_forces_match_oracle(e);
    // Let ramps advance so phi changes too.
    std::vector<Slot> killed;
    e.elements.advance_ramps(0.05 * (round + 1), killed);
    for (Slot s : killed) --e.cells[e.elements.cell[s]].elements;
  }
  // The point of the exercise: most rounds reused the lists through insertions and removals, and
  // some re-listed the few elements that had moved past skin/2 (relist_moved).
  EXPECT_GE(incremental_rounds, 20u);
  EXPECT_GT(e.neighbor_list().relists(), 0u);
  std::printf("%zu of 40 rounds without a full build, %zu re-listing rounds\n", incremental_rounds,
              e.neighbor_list().relists());
}

INSTANTIATE_TEST_SUITE_P(Boundaries, NeighborLists,
                         ::testing::Values(Case{3, true}, Case{3, false}, Case{2, true}, Case{2, false}),
                         [](const auto& p) {
                           return std::to_string(p.param.dim) + "D_" + (p.param.periodic ? "periodic" : "open");
                         });

TEST(NeighborListsSmallBox, PeriodicBoxMustHoldTwoRanges) {
  test_support::RandomSystemSpec spec;
  spec.elements = 30;
  spec.nuclei = 0;
  Engine e(test_support::random_config(spec));
  test_support::fill_random(e, spec);
  try {
    e.compute_forces();
    FAIL() << "expected an error for a periodic box smaller than twice the range";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("periodic box length along axis x"), std::string::npos) << err.what();
  }
}

TEST(CellGridFarApart, ElementsAnyDistanceApartGetABoundedGridAndValidBins) {
  // Fuzz finding (tests/fuzz/regressions/checkpoint/cell_grid_int_overflow.ckpt): a loaded state
  // with an element 6e252 m away overflowed the bin count's conversion to int.
  for (double far : {6.4e252, 1e308}) {
    Box box;
    box.dim = 3;
    const std::vector<Vec3> pos = {{-far, 0, 0}, {0, 0, 0}, {1e-6, 0, 0}, {far, -far, far}};
    neighbors::CellGrid grid;
    grid.build(pos, box, 1e-6, [](Slot) { return true; });
    EXPECT_EQ(grid.members().size(), pos.size());
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isfinite(grid.bin_width(a))) << far;
    std::set<Slot> near_origin;
    grid.for_each_near(pos[1], 1, [&](Slot s) { near_origin.insert(s); });
    EXPECT_TRUE(near_origin.count(1) && near_origin.count(2)) << far;  // the close pair stays findable
    EXPECT_GE(grid.bin_of(pos[3]), 0);
  }
}
