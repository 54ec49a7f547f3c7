// Cell cycle (Sec. 4.3, Fig. 15): the cycle as data, duration draws, division by nearest nucleus,
// and colonies from the scenario files: conservation and connectivity at every division, cycle
// times against the configured distribution, cell counts against a branching process.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <omp.h>
#include <random>
#include <set>

#include "../support/scenario_run.hpp"
#include "sempp/cell/cycle.hpp"
#include "sempp/cell/growth.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;
using namespace sempp::test_support;

namespace {

cell::CycleModel standard(double sd = 1.0) {
  cell::CycleModel m;
  m.phases = {{"G0", cell::PhaseAction::Rest, 20, 4 * sd, 1},
              {"I", cell::PhaseAction::Grow, 60, 6 * sd, 2},
              {"M1", cell::PhaseAction::Mitosis, 20, 2 * sd, 3},
              {"M2", cell::PhaseAction::Cytokinesis, 10, 1 * sd, 0}};
  return m;
}

std::string error_of(const cell::CycleModel& m) {
  try {
    cell::validate(m, "processes.cell_cycle");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---------------------------------------------------------------- the cycle as data

TEST(CycleModel, ValidatesTheTransitions) {
  EXPECT_EQ(error_of(standard()), "");
  auto m = standard();
  m.phases[2].next = 0;  // M1 -> G0
  EXPECT_NE(error_of(m).find("\"M1\" (mitosis) must be followed by a cytokinesis phase"), std::string::npos);
  m = standard();
  m.phases[1].next = 3;  // I -> M2
  EXPECT_NE(error_of(m).find("\"M2\" (cytokinesis) must follow a mitosis phase, not \"I\""), std::string::npos);
  m = standard();
  m.phases[1].name = "G0";
  EXPECT_NE(error_of(m).find("listed twice"), std::string::npos);
  m = standard();
  m.phases[0].mean = 0;
  EXPECT_NE(error_of(m).find("mean duration must be > 0"), std::string::npos);
  m = standard();
  m.start = 3;
  EXPECT_NE(error_of(m).find("cannot start in cytokinesis"), std::string::npos);
  // Another cycle model is a change of data: G1 -> S -> G2 -> M1 -> M2, growth in S.
  cell::CycleModel five;
  five.phases = {{"G1", cell::PhaseAction::Rest, 10, 1, 1},
                 {"S", cell::PhaseAction::Grow, 30, 3, 2},
                 {"G2", cell::PhaseAction::Rest, 5, 1, 3},
                 {"M1", cell::PhaseAction::Mitosis, 10, 1, 4},
                 {"M2", cell::PhaseAction::Cytokinesis, 5, 1, 0}};
  EXPECT_EQ(error_of(five), "");
}

TEST(CycleModel, ScenarioErrorsNameTheKey) {
  try {
    load("colony_2d", {"processes.cell_cycle.sd=[1.0, 2.0]"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("processes.cell_cycle.sd: 2 entries, one per phase (4) expected"),
              std::string::npos)
        << e.what();
  }
  try {
    load("colony_2d", {R"(processes.cell_cycle.next=["I", "M1", "M2", "G1"])"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("processes.cell_cycle.next: \"G1\" is not one of the phases"),
              std::string::npos)
        << e.what();
  }
}

TEST(DrawDuration, TruncatedNormalMomentsAndKeys) {
  // N(mu, sd^2) conditioned on > 0: mean mu + sd lambda, lambda = phi(a) / (1 - Phi(a)), a = -mu/sd.
  const cell::CyclePhase p{"X", cell::PhaseAction::Rest, 1.0, 2.0, 0};
  const double a = -p.mean / p.sd;
  const double pdf = std::exp(-0.5 * a * a) / std::sqrt(2 * std::numbers::pi), tail = 0.5 * std::erfc(a / std::sqrt(2.0));
  const double lambda = pdf / tail;
  const double mean = p.mean + p.sd * lambda, var = p.sd * p.sd * (1 + a * lambda - lambda * lambda);
  double sum = 0, sum2 = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    const double d = cell::draw_duration(p, {5, rng::Stream::CellCycle, static_cast<std::uint64_t>(k), 7});
    ASSERT_GT(d, 0.0);
    sum += d, sum2 += d * d;
  }
  const double m = sum / n, v = sum2 / n - m * m;
  EXPECT_NEAR(m, mean, 4 * std::sqrt(var / n));
  EXPECT_NEAR(v, var, 0.03 * var);
  // Same key, same draw; another cell, another draw.
  const rng::Key key{5, rng::Stream::CellCycle, 3, 7};
  EXPECT_EQ(cell::draw_duration(p, key), cell::draw_duration(p, key));
  EXPECT_NE(cell::draw_duration(p, key), cell::draw_duration(p, {5, rng::Stream::CellCycle, 3, 8}));
  EXPECT_EQ(cell::draw_duration({"Y", cell::PhaseAction::Rest, 3.5, 0.0, 0}, key), 3.5);
}

// ---------------------------------------------------------------- the cycle's rules (both executors)

TEST(CycleRules, PhaseEntryFollowsTheModelDrawsKeyedDurationsAndReleasesTheSpindle) {
  const cell::CycleModel m = standard();
  cell::CycleTimer tr;  // not begun: the start phase comes first
  const std::uint64_t seed = 9, c = 4;
  std::vector<int> phases;
  for (int k = 0; k < 6; ++k) {
    const double t = 10.0 * k;
    const cell::PhaseEntry entry = cell::enter_next_phase(m, tr, t, seed, c);
    phases.push_back(tr.phase);
    EXPECT_EQ(entry.action, m.phases[tr.phase].action);
    EXPECT_EQ(tr.entries, static_cast<std::uint32_t>(k + 1));
    EXPECT_EQ(tr.start, t);
    // The k-th entry's duration is the draw keyed by k (independent of everything else).
    EXPECT_EQ(tr.duration, cell::draw_duration(m.phases[tr.phase], {seed, rng::Stream::CellCycle,
                                                                    static_cast<std::uint64_t>(k), c}));
    EXPECT_EQ(cell::phase_end(tr), t + tr.duration);
    EXPECT_EQ(entry.released, (std::array<ElementId, 2>{0, 0}));
  }
  EXPECT_EQ(phases, (std::vector<int>{0, 1, 2, 3, 0, 1}));
  // Leaving cytokinesis with both poles releases them; leaving it without poles releases nothing.
  tr.phase = 3, tr.first_nucleus = 11, tr.second_nucleus = 12;
  EXPECT_EQ(cell::enter_next_phase(m, tr, 70.0, seed, c).released, (std::array<ElementId, 2>{11, 12}));
  EXPECT_EQ(tr.first_nucleus, 0u);
  EXPECT_EQ(tr.second_nucleus, 0u);
  tr.phase = 2, tr.first_nucleus = 11, tr.second_nucleus = 12;  // leaving mitosis: the spindle stays
  EXPECT_EQ(cell::enter_next_phase(m, tr, 80.0, seed, c).released, (std::array<ElementId, 2>{0, 0}));
  EXPECT_EQ(tr.second_nucleus, 12u);
}

TEST(CycleRules, GrowthDoublesOrReachesTheTypeTargetOnAFixedSchedule) {
  const cell::CycleModel m = standard();
  cell::CycleTimer tr;
  tr.phase = 1, tr.start = 100.0, tr.duration = 60.0;  // grow
  cell::start_growth(tr, 30, 50, false);                // double: as many as it has
  EXPECT_EQ(tr.insertions, 30u);
  EXPECT_EQ(tr.grown, 0u);
  cell::start_growth(tr, 30, 50, true);  // twice the type's 50
  EXPECT_EQ(tr.insertions, 70u);
  cell::start_growth(tr, 120, 50, true);  // already larger: none
  EXPECT_EQ(tr.insertions, 0u);
  EXPECT_EQ(cell::next_copy(m, tr), std::numeric_limits<double>::infinity());
  cell::start_growth(tr, 30, 50, false);
  EXPECT_DOUBLE_EQ(cell::copy_interval(tr), 2.0);  // T_I / n
  for (std::uint32_t k = 0; k < tr.insertions; ++k) {
    tr.grown = k;
    EXPECT_EQ(cell::next_copy(m, tr), 100.0 + k * 2.0);
  }
  tr.grown = tr.insertions;  // all made
  EXPECT_EQ(cell::next_copy(m, tr), std::numeric_limits<double>::infinity());
  tr.grown = 0, tr.phase = 0;  // outside grow
  EXPECT_EQ(cell::next_copy(m, tr), std::numeric_limits<double>::infinity());
  // An event is due from 1e-9 s before its time on.
  EXPECT_TRUE(cell::due(5.0, 5.0 - 0.5e-9));
  EXPECT_FALSE(cell::due(5.0, 5.0 - 2e-9));
}

TEST(CycleRules, SpindleAxisFollowsTheLongAxisOfAnElongatedCellElseAKeyedRandomDirection) {
  cell::CycleTimer tr;
  tr.entries = 3;
  cell::Shape elongated;
  elongated.elongation = 1.2, elongated.major = {0.0, 2.0, 0.0};
  EXPECT_EQ(cell::spindle_axis(elongated, 3, 1, tr, 5), (Vec3{0.0, 1.0, 0.0}));
  cell::Shape round;
  round.elongation = 1.04, round.major = {0.0, 1.0, 0.0};  // below 1.05: random
  const Vec3 a = cell::spindle_axis(round, 3, 1, tr, 5);
  EXPECT_NEAR(norm(a), 1.0, 1e-15);
  EXPECT_EQ(a, cell::spindle_axis(round, 3, 1, tr, 5));     // keyed: the same again
  EXPECT_NE(a, cell::spindle_axis(round, 3, 1, tr, 6));     // another cell
  EXPECT_NE(a, cell::spindle_axis(round, 3, 2, tr, 5));     // another seed
  const auto g = rng::normals({1, rng::Stream::CellCycle, 3, 5}, std::uint64_t{1} << 32);
  const Vec3 expected = Vec3{g[0], g[1], g[2]} * (1.0 / std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
  EXPECT_NEAR(norm(a - expected), 0.0, 1e-15);
  const Vec3 flat = cell::spindle_axis(round, 2, 1, tr, 5);  // 2D: in the plane
  EXPECT_EQ(flat.z, 0.0);
  EXPECT_NEAR(norm(flat), 1.0, 1e-15);
}

TEST(CycleRules, DivisionMovesTheMothersClockOnAndGivesTheDaughterItsOwnDraws) {
  const cell::CycleModel m = standard();
  cell::CycleTimer mother;
  mother.phase = 3, mother.entries = 9, mother.start = 50.0, mother.duration = 10.0;
  mother.first_nucleus = 7, mother.second_nucleus = 8, mother.generation = 2, mother.born = 1.0;
  EXPECT_TRUE(cell::spindle_drives(m, mother));
  const cell::CycleTimer daughter = cell::divide(mother, 50.0);
  EXPECT_EQ(mother.generation, 3u);
  EXPECT_EQ(mother.born, 50.0);
  EXPECT_EQ(mother.entries, 9u);
  EXPECT_EQ(mother.second_nucleus, 8u);  // the mother drives the spindle until cytokinesis ends
  EXPECT_EQ(daughter.phase, 3);
  EXPECT_EQ(daughter.start, 50.0);
  EXPECT_EQ(daughter.duration, 10.0);
  EXPECT_EQ(daughter.generation, 3u);
  EXPECT_EQ(daughter.born, 50.0);
  EXPECT_EQ(daughter.entries, 1u);
  EXPECT_EQ(daughter.second_nucleus, 0u);
  EXPECT_FALSE(cell::spindle_drives(m, daughter));
  // The spindle drives in M1 and M2 only, and only with its second pole.
  cell::CycleTimer tr = mother;
  tr.phase = 2;
  EXPECT_TRUE(cell::spindle_drives(m, tr));
  tr.phase = 0;
  EXPECT_FALSE(cell::spindle_drives(m, tr));
  tr.phase = -1;
  EXPECT_FALSE(cell::spindle_drives(m, tr));
  EXPECT_DOUBLE_EQ(cell::division_link(1.1, 2e-6), 1.5 * 1.21 * 2e-6);
}

TEST(GrowthPick, UniformOverTheCandidatesAndKeyedBySeedStepAndCell) {
  const std::size_t n = 7;
  const int draws = 70000;
  std::vector<int> count(n, 0);
  for (int step = 0; step < draws; ++step) {
    const std::size_t k = cell::growth_pick(3, static_cast<std::uint64_t>(step), 2, n);
    ASSERT_LT(k, n);
    ++count[k];
  }
  // Each index: binomial(draws, 1/n), 5 standard deviations.
  const double mean = draws / static_cast<double>(n), sd = std::sqrt(draws * (1.0 / n) * (1.0 - 1.0 / n));
  for (int c : count) EXPECT_NEAR(c, mean, 5 * sd);
  EXPECT_EQ(cell::growth_pick(3, 10, 2, n), cell::growth_pick(3, 10, 2, n));
  EXPECT_EQ(cell::growth_pick(3, 10, 2, 1), 0u);
  // The key is (seed, Growth, step, cell): the first uniform scaled to n.
  const double u = rng::uniforms({3, rng::Stream::Growth, 10, 2})[0];
  EXPECT_EQ(cell::growth_pick(3, 10, 2, n), std::min(n - 1, static_cast<std::size_t>(u * n)));
}

TEST(Division, FragmentsJoinTheOtherSide) {
  // Side 0: a pair at x = 0, 1 and a lone element at x = 10 next to side 1's pair at 9, 11.
  std::vector<Vec3> x{{0, 0, 0}, {1, 0, 0}, {10, 0, 0}, {9, 0, 0}, {11, 0, 0}};
  std::vector<std::uint8_t> side{0, 0, 0, 1, 1};
  cell::join_fragments(x, side, 1.5);
  EXPECT_EQ(side, (std::vector<std::uint8_t>{0, 0, 1, 1, 1}));
  // Side 1: a lone element at 0 touching side 0 (1, 2) and a larger piece apart (10..13). By size
  // the lone element is the fragment; anchored at it (the SCE nearest side 1's nucleus), it stays.
  const std::vector<Vec3> y{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {10, 0, 0}, {11, 0, 0}, {12, 0, 0}, {13, 0, 0}};
  const std::vector<std::uint8_t> split{1, 0, 0, 1, 1, 1, 1};
  std::vector<std::uint8_t> by_size = split, anchored = split;
  cell::join_fragments(y, by_size, 1.5);
  cell::join_fragments(y, anchored, 1.5, {1, 0});
  EXPECT_EQ(by_size, (std::vector<std::uint8_t>{0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(anchored, split);
}

TEST(Division, SplitsAlongTheCellAndGiveEachDaughterAtLeastTheMinimumFraction) {
  // Ten SCEs on a line at x = 0..9, linked to their neighbours (link 1.5). Nuclei a at 0 and b at 8:
  // each gets five (the tie at 4 stays with a), left as it is. Nuclei at 0 and 2: b's side is
  // x >= 2 (8 SCEs), a keeps 2; with 0.4, a gets the 4 nearest it.
  auto split = [](double xa, double xb, double f, const std::vector<Vec3>& x) {
    std::vector<Vec3> to_a, to_b;
    for (const Vec3& p : x) to_a.push_back(p - Vec3{xa, 0, 0}), to_b.push_back(p - Vec3{xb, 0, 0});
    return cell::split_along_cell(to_a, to_b, 1.5, f);
  };
  std::vector<Vec3> line;
  for (int k = 0; k < 10; ++k) line.push_back({static_cast<double>(k), 0, 0});
  using S = std::vector<std::uint8_t>;
  EXPECT_EQ(split(0, 8, 0.4, line), (S{0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(split(0, 2, 0.0, line), (S{0, 0, 1, 1, 1, 1, 1, 1, 1, 1}));  // 1 is a tie: stays with a
  EXPECT_EQ(split(0, 2, 0.4, line), (S{0, 0, 0, 0, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(split(9, 7, 0.4, line), (S{1, 1, 1, 1, 1, 1, 0, 0, 0, 0}));  // mirrored: a is the small side
  EXPECT_EQ(split(0, 2, 0.5, line), (S{0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  // The line and a piece apart from it at x = -22..-20 (no path reaches it; nearer a in a straight
  // line): 13 SCEs, a needs ceil(0.4 * 13) = 6 and has the piece's 3, so it takes 3 of the line.
  std::vector<Vec3> with_piece = line;
  for (int k = 20; k <= 22; ++k) with_piece.push_back({-static_cast<double>(k), 0, 0});
  EXPECT_EQ(split(0, 2, 0.4, with_piece), (S{0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0}));
  // A piece apart that straddles the nuclei's bisector (x = 2..6 at y = 30, nuclei at 0 and 9) goes
  // whole to a, nearer its centroid (x = 4); b, left with 5 of 15, takes 6 (x >= 4) of the line.
  std::vector<Vec3> straddling = line;
  for (int k = 2; k <= 6; ++k) straddling.push_back({static_cast<double>(k), 30, 0});
  EXPECT_EQ(split(0, 9, 0.4, straddling), (S{0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0}));
  // A U-shaped cell, links 1.2 (no diagonals): left arm x = 0 (y = 0..6), base y = 0 (x = 1..3),
  // right arm x = 4 (y = 0..6). Nucleus a at the left arm's foot (0, 0), b at the right arm's top
  // (4, 6). In a straight line the left arm's top (y > 4.33) is nearer b, a piece cut off from b's
  // side; along the cell it is 6 from a and 16 from b. Along the cell b gets (4, y) for y >= 2
  // (g = 2y - 2 > 0; y = 1 is a tie and stays with a).
  std::vector<Vec3> u;
  for (int y = 0; y <= 6; ++y) u.push_back({0, static_cast<double>(y), 0});
  for (int x = 1; x <= 3; ++x) u.push_back({static_cast<double>(x), 0, 0});
  for (int y = 0; y <= 6; ++y) u.push_back({4, static_cast<double>(y), 0});
  std::vector<Vec3> to_a, to_b;
  for (const Vec3& p : u) to_a.push_back(p - Vec3{0, 0, 0}), to_b.push_back(p - Vec3{4, 6, 0});
  EXPECT_EQ(cell::nearer_to_b(to_a, to_b), (S{0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(cell::split_along_cell(to_a, to_b, 1.2, 0.0), (S{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  // The mother's split: nearest nucleus, the cut-off top of the left arm rejoining a: b keeps 5 of
  // 17. Enough for min_fraction 0.25 (5 >= ceil(4.25)); for 0.4 (7) the split along the cell gives b
  // the whole right arm.
  EXPECT_EQ(cell::split_mother(to_a, to_b, 1.2, 0.25), (S{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(cell::split_mother(to_a, to_b, 1.2, 0.4), (S{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1}));
}

TEST(Division, NearerNucleusAndInheritance) {
  EXPECT_EQ(cell::nearer_to_b({{1, 0, 0}, {3, 0, 0}, {2, 0, 0}}, {{-3, 0, 0}, {-1, 0, 0}, {-2, 0, 0}}),
            (std::vector<std::uint8_t>{0, 1, 0}));  // a tie stays with a
  Cell mother;
  mother.type = 3, mother.elements = 200, mother.polarity = {0, 1, 0}, mother.elongation = 1.7, mother.phase = 3;
  const Cell d = cell::daughter_of(mother);
  EXPECT_EQ(d.type, 3);
  EXPECT_EQ(d.elements, 0u);
  EXPECT_EQ(d.polarity.y, 1.0);
  EXPECT_EQ(d.elongation, 0.0);
  EXPECT_EQ(d.phase, 3);
  EXPECT_TRUE(d.alive);
}

// ---------------------------------------------------------------- divisions

namespace {

struct DivisionRecord {
  std::size_t mother_sces = 0, a = 0, b = 0;
  bool conserved = false;
  int clusters_mother = 0, clusters_a = 0, clusters_b = 0, nuclei_a = 0, nuclei_b = 0;
};

// Runs a scenario and inspects every division in the step it happens: the mother's SCE ids of the
// step before against the two cells' ids after. Linked: within 1.5 r_eq times the swollen pair
// factor phi_s^2 (phi_s = 1.1 in the scenarios).
std::vector<DivisionRecord> divisions(Simulation& sim, double link_r_eq = 1.5 * 1.1 * 1.1,
                                       std::function<void(const Simulation&)> also = {}) {
  std::vector<DivisionRecord> out;
  std::map<CellId, std::set<ElementId>> before;
  std::map<ElementId, Vec3> before_position;
  std::size_t cells_before = sim.engine().cells.size();
  run_each_step(sim, [&](const Simulation& s) {
    if (also) also(s);
    const Engine& e = s.engine();
    const ElementStore& st = e.elements;
    if (e.cells.size() != cells_before) {  // new cells appeared: compare with their mothers
      std::map<CellId, std::set<ElementId>> now;
      std::map<CellId, int> nuclei;
      for (Slot i = 0; i < st.slots(); ++i)
        if (st.alive(i)) {
          if (st.kind[i] == ElementKind::Sce) now[st.cell[i]].insert(st.id[i]);
          else ++nuclei[st.cell[i]];
        }
      for (CellId d = static_cast<CellId>(cells_before); d < e.cells.size(); ++d) {
        // The mother: the cell whose SCEs of the step before contain the daughter's first SCE.
        const ElementId first = *now[d].begin();
        CellId m = 0;
        for (const auto& [c, ids] : before)
          if (ids.count(first)) m = c;
        DivisionRecord r;
        r.mother_sces = before[m].size();
        r.a = now[m].size(), r.b = now[d].size();
        std::set<ElementId> both = now[m];
        both.insert(now[d].begin(), now[d].end());
        r.conserved = both == before[m];
        const double link = link_r_eq * s.scaled()[e.cells[m].type].r_eq;
        r.clusters_a = clusters(e, m, link), r.clusters_b = clusters(e, d, link);
        std::vector<Vec3> mother;
        for (ElementId id : before[m]) mother.push_back(before_position[id]);
        r.clusters_mother = pieces(mother, link);
        r.nuclei_a = nuclei[m], r.nuclei_b = nuclei[d];
        out.push_back(r);
      }
      cells_before = e.cells.size();
    }
    before.clear();
    for (Slot i = 0; i < st.slots(); ++i)
      if (st.alive(i) && st.kind[i] == ElementKind::Sce) before[st.cell[i]].insert(st.id[i]), before_position[st.id[i]] = st.position[i];
  });
  return out;
}

void expect_clean_divisions(const std::vector<DivisionRecord>& records, const std::string& what) {
  std::vector<double> ratio;
  std::size_t detached = 0;
  for (const DivisionRecord& r : records) {
    EXPECT_TRUE(r.conserved) << what;
    EXPECT_EQ(r.a + r.b, r.mother_sces) << what;
    // The split makes no new pieces: two connected daughters, unless the mother already had a piece
    // detached before it (an element squeezed off between neighbours in a crowd), which stays so.
    EXPECT_EQ(r.clusters_a + r.clusters_b, r.clusters_mother + 1) << what;
    if (r.clusters_mother == 1) {
      EXPECT_EQ(r.clusters_a, 1) << what;
      EXPECT_EQ(r.clusters_b, 1) << what;
    }
    detached += r.clusters_mother > 1;
    EXPECT_EQ(r.nuclei_a, 1) << what;
    EXPECT_EQ(r.nuclei_b, 1) << what;
    ratio.push_back(static_cast<double>(std::min(r.a, r.b)) / static_cast<double>(std::max(r.a, r.b)));
  }
  std::sort(ratio.begin(), ratio.end());
  if (ratio.empty()) return;
  std::printf("%s: %zu divisions (%zu of mothers with a detached piece), daughters' size ratio (smaller / larger) "
              "min %.2f, median %.2f, max %.2f\n",
              what.c_str(), ratio.size(), detached, ratio.front(), ratio[ratio.size() / 2], ratio.back());
}

}  // namespace

TEST(Division, ProliferationIn3DConservesElementsAndMakesTwoConnectedCells) {
  std::vector<DivisionRecord> all;
  for (int seed : {1, 2, 3, 4}) {
    auto sim = load("proliferation_3d", {"system.seed=" + std::to_string(seed), "stages.cycle.duration=92"});
    const auto r = divisions(*sim);
    EXPECT_EQ(r.size(), 1u) << "seed " << seed;
    for (const DivisionRecord& d : r) EXPECT_EQ(d.mother_sces, 2u * 190u);  // 200 - 10 for the nucleus, doubled in I
    all.insert(all.end(), r.begin(), r.end());
  }
  expect_clean_divisions(all, "proliferation_3d, 4 seeds");
}

namespace {

struct SizeRecord {
  std::vector<DivisionRecord> divisions;
  double n = 0, smallest = 0, largest = 0, average = 0, start = 0;
};

// colony_2d for 250 s (three generations): divisions and the SCEs per cell every 1000 steps.
SizeRecord colony_2d_sizes(int seed) {
  auto sim = load("colony_2d", {"stages.proliferate.duration=250", "system.seed=" + std::to_string(seed)});
  SizeRecord out;
  out.n = sim->scenario().types[0].elements;  // N, the nucleus included
  std::vector<double> lo, hi, mean;
  out.divisions = divisions(*sim, 1.5 * 1.1 * 1.1, [&](const Simulation& s) {
    if (s.stage() != 1 || s.stage_step() % 1000 != 0) return;
    const Observation o = s.observe();
    lo.push_back(value_of(o, "sce_per_cell_min")), hi.push_back(value_of(o, "sce_per_cell_max"));
    mean.push_back(value_of(o, "sce_per_cell_mean"));
  });
  out.smallest = *std::min_element(lo.begin(), lo.end()), out.largest = *std::max_element(hi.begin(), hi.end());
  out.average = std::accumulate(mean.begin(), mean.end(), 0.0) / static_cast<double>(mean.size());
  out.start = mean.front();
  std::printf("colony_2d seed %d: SCEs per cell over the run: %.0f to %.0f (%.2f N to %.2f N, N = %.0f), mean over "
              "time %.2f N (%.0f at the start)\n",
              seed, out.smallest, out.largest, out.smallest / out.n, out.largest / out.n, out.n, out.average / out.n,
              out.start);
  return out;
}

}  // namespace

TEST(Division, ColonyIn2DEveryDivisionIsCleanAndCellsAverageNTo2N) {
  // The scenario grows with growth_target = type: with the paper's doubling a daughter of an unequal
  // split doubles its own count and the extremes drift (measured: 228 SCEs = 2.07 N after a 0.80 split).
  const SizeRecord r = colony_2d_sizes(1);
  EXPECT_GE(r.divisions.size(), 7u);  // three generations
  expect_clean_divisions(r.divisions, "colony_2d, 250 s");
  // Over the cycles the count averages between the SCEs a cell starts with (N less those the nucleus
  // displaced) and twice that.
  EXPECT_GE(r.average, r.start);
  EXPECT_LE(r.average, 2.0 * r.start);
}

// Validation (label "validation", four seeds): every cell stays within [0.7 N, 2 N]. By nearest
// nucleus alone (min_daughter_fraction = 0) seed 1 reached 0.66 N after a 0.54 split at 8 cells;
// measured with the default 0.4: smallest cells 0.76, 0.87, 0.84, 0.88 N (seeds 1-4).
TEST(ColonySize, ElementsPerCellStayWithin07NAnd2N) {
  for (int seed : {1, 2, 3, 4}) {
    const SizeRecord r = colony_2d_sizes(seed);
    EXPECT_GE(r.smallest, 0.7 * r.n) << "seed " << seed;
    EXPECT_LE(r.largest, 2.0 * r.n) << "seed " << seed;
  }
}

// ---------------------------------------------------------------- colonies

namespace {

double cell_column(const Observation& o, const Observation::CellRow& row, const std::string& name) {
  for (std::size_t k = 0; k < o.cell_columns.size(); ++k)
    if (o.cell_columns[k] == name) return row.extra[k];
  ADD_FAILURE() << "no cell column " << name;
  return 0.0;
}

// The phases' durations of the statistics colony: a 27.5 s cycle with a variable G0 (mean, sd in s).
constexpr double kMean[4] = {5.0, 15.0, 5.0, 2.5}, kSd[4] = {2.5, 1.5, 0.5, 0.25};

// Expected number of cells over time (step 1 s) of the branching process with these phase
// durations, by Monte Carlo of the timers alone (std::mt19937_64, independent of sempp's
// generator): the founder runs G0, I, M1 and divides; at a division both daughters share the M2
// just drawn, then each draws its own G0, I, M1 before dividing again.
std::vector<double> branching_expectation(double t_end, int runs) {
  std::mt19937_64 gen(12345);
  std::normal_distribution<double> g(0.0, 1.0);
  auto draw = [&](int k) {
    for (;;)
      if (const double d = kMean[k] + kSd[k] * g(gen); d > 0) return d;
  };
  const auto bins = static_cast<std::size_t>(t_end) + 1;
  std::vector<double> mean(bins, 0.0);
  for (int r = 0; r < runs; ++r) {
    std::vector<double> births;                          // division times
    std::vector<double> pending{draw(0) + draw(1) + draw(2)};  // next division of each cell
    while (!pending.empty()) {
      const double t = pending.back();
      pending.pop_back();
      if (t > t_end) continue;
      births.push_back(t);
      const double m2 = draw(3);
      for (int daughter = 0; daughter < 2; ++daughter) pending.push_back(t + m2 + draw(0) + draw(1) + draw(2));
    }
    for (std::size_t b = 0; b < bins; ++b)
      mean[b] += 1.0 + static_cast<double>(std::count_if(births.begin(), births.end(),
                                                         [&](double t) { return t <= static_cast<double>(b); }));
  }
  for (double& m : mean) m /= runs;
  return mean;
}

}  // namespace

TEST(Colony, CycleTimesAndCellCountFollowTheConfiguredDistributions) {
  // Small cells (38 SCEs) so that 64 cells and more are reached in a few minutes of CPU; the
  // timers do not depend on the cells' size.
  auto fmt = [](const double* v) {
    return "[" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + ", " +
           std::to_string(v[3]) + "]";
  };
  const double t_end = 190.0;
  auto sim = load("colony_2d", {"cell_types.cell.elements=40", "stages.proliferate.duration=" + std::to_string(t_end),
                                "processes.cell_cycle.mean=" + fmt(kMean), "processes.cell_cycle.sd=" + fmt(kSd)});
  std::map<CellId, double> born;
  std::vector<double> cycle, count;
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage() != 1 || s.stage_step() % 1000 != 0) return;  // every second of the cycle stage
    const Observation o = s.observe();
    count.push_back(value_of(o, "cells"));
    for (const auto& row : o.cells) {
      const double b = cell_column(o, row, "born"), gen = cell_column(o, row, "generation");
      const auto it = born.find(row.cell);
      if (it != born.end() && b != it->second && gen >= 2) cycle.push_back(b - it->second);  // a full cycle
      born[row.cell] = b;
    }
  });
  // Cycle time: M2 + G0 + I + M1, each truncated normal (truncation shifts G0 by < 0.3 %).
  double mu = 0, var = 0;
  for (int k = 0; k < 4; ++k) mu += kMean[k], var += kSd[k] * kSd[k];
  const double m = std::accumulate(cycle.begin(), cycle.end(), 0.0) / static_cast<double>(cycle.size());
  double v = 0;
  for (double c : cycle) v += (c - m) * (c - m);
  const double sd = std::sqrt(v / static_cast<double>(cycle.size() - 1));
  std::printf("%zu cycles: mean %.2f s (configured %.2f), sd %.2f s (configured %.2f)\n", cycle.size(), m, mu, sd,
              std::sqrt(var));
  ASSERT_GE(cycle.size(), 40u);
  EXPECT_NEAR(m, mu, 0.05 * mu);
  EXPECT_NEAR(sd, std::sqrt(var), 0.25 * std::sqrt(var));
  // Cell count against the branching process, from 8 expected cells to the end.
  const auto expected = branching_expectation(t_end, 4000);
  double sum2 = 0, worst = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < count.size() && k < expected.size(); ++k) {
    if (expected[k] < 8) continue;
    const double rel = count[k] / expected[k] - 1.0;
    sum2 += rel * rel, worst = std::max(worst, std::abs(rel)), ++n;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(n));
  std::printf("cells at the end %.0f (expected %.1f); from 8 expected cells on, %zu s compared: rms deviation %.1f %%, "
              "largest %.1f %%\n",
              count.back(), expected[count.size() - 1], n, 100 * rms, 100 * worst);
  EXPECT_GE(count.back(), 64.0);
  EXPECT_LE(worst, 0.15);
}

TEST(Colony, SameRunAtAnyThreadCountAndAfterAResume) {
  // The fast small-cell colony, 60 s (divisions, spindles, growth), checkpoints every 20 s.
  auto fmt = [](const double* v) {
    return "[" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + ", " +
           std::to_string(v[3]) + "]";
  };
  const std::vector<std::string> o = {"cell_types.cell.elements=40", "stages.proliferate.duration=60",
                                      "processes.cell_cycle.mean=" + fmt(kMean), "processes.cell_cycle.sd=" + fmt(kSd),
                                      "output.checkpoint_interval=20"};
  auto final_state = [&](int threads, bool resume) {
    omp_set_num_threads(threads);
    auto sim = load("colony_2d", o);
    if (resume) {
      struct Cut : RunObserver {
        std::string saved;
        void checkpoint(const Simulation& s) override {
          if (s.stage() == 1 && s.stage_step() == 40000) saved = s.save_state();
        }
      } cut;
      sim->run(cut);
      auto again = load("colony_2d", o);
      again->load_state(cut.saved);
      RunObserver none;
      again->run(none);
      sim = std::move(again);
    } else {
      RunObserver none;
      sim->run(none);
    }
    std::map<ElementId, std::pair<Vec3, CellId>> out;
    const ElementStore& st = sim->engine().elements;
    for (Slot i = 0; i < st.slots(); ++i)
      if (st.alive(i)) out[st.id[i]] = {st.position[i], st.cell[i]};
    return std::pair{out, sim->engine().cells.size()};
  };
  const auto one = final_state(1, false), two = final_state(2, false), resumed = final_state(2, true);
  omp_set_num_threads(omp_get_num_procs());
  std::printf("%zu cells, %zu elements after 60 s\n", one.second, one.first.size());
  EXPECT_GE(one.second, 4u);
  EXPECT_TRUE(one == two) << "1 vs 2 threads";
  EXPECT_TRUE(one == resumed) << "resumed at 40 s";
}
