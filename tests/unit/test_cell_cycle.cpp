// Cell cycle (Sec. 4.3, Fig. 15): the cycle as data, duration draws, division by nearest nucleus,
// and colonies from the scenario files: conservation and connectivity at every division, cycle
// times against the configured distribution, cell counts against a branching process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <omp.h>
#include <random>
#include <set>

#include "sempp/cell/cycle.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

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

std::unique_ptr<Simulation> load(const std::string& name, const std::vector<std::string>& overrides = {}) {
  auto loaded = io::load_scenario(std::string(SEMPP_SOURCE_DIR) + "/scenarios/" + name + ".toml", overrides);
  auto sim = std::make_unique<Simulation>(loaded.scenario);
  sim->check_start();
  return sim;
}

struct EachStep : RunObserver {
  std::function<void(const Simulation&)> each;
  void progress(const Simulation& s) override { each(s); }
};

void run_each_step(Simulation& sim, std::function<void(const Simulation&)> each) {
  EachStep o;
  o.each = std::move(each);
  sim.run(o);
}

// Pieces of a point set linked within `link` (open boundaries).
int pieces(const std::vector<Vec3>& x, double link) {
  std::vector<std::size_t> root(x.size());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](std::size_t a) {
    while (root[a] != a) a = root[a] = root[root[a]];
    return a;
  };
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = a + 1; b < x.size(); ++b)
      if (norm(x[a] - x[b]) < link) root[find(a)] = find(b);
  int n = 0;
  for (std::size_t a = 0; a < x.size(); ++a) n += find(a) == a ? 1 : 0;
  return n;
}

// Pieces of cell c's SCEs.
int clusters(const Engine& e, CellId c, double link) {
  const ElementStore& s = e.elements;
  std::vector<Vec3> x;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i) && s.cell[i] == c && s.kind[i] == ElementKind::Sce) x.push_back(s.position[i]);
  return pieces(x, link);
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

TEST(Division, FragmentsJoinTheOtherSide) {
  // Side 0: a pair at x = 0, 1 and a lone element at x = 10 next to side 1's pair at 9, 11.
  std::vector<Vec3> x{{0, 0, 0}, {1, 0, 0}, {10, 0, 0}, {9, 0, 0}, {11, 0, 0}};
  std::vector<std::uint8_t> side{0, 0, 0, 1, 1};
  cell::join_fragments(x, side, 1.5);
  EXPECT_EQ(side, (std::vector<std::uint8_t>{0, 0, 1, 1, 1}));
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
std::vector<DivisionRecord> divisions(Simulation& sim, double link_r_eq = 1.5 * 1.1 * 1.1) {
  std::vector<DivisionRecord> out;
  std::map<CellId, std::set<ElementId>> before;
  std::map<ElementId, Vec3> before_position;
  std::size_t cells_before = sim.engine().cells.size();
  run_each_step(sim, [&](const Simulation& s) {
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
  for (const DivisionRecord& r : records) {
    EXPECT_EQ(r.clusters_mother, 1) << what << ": the mother was in pieces already";
    EXPECT_TRUE(r.conserved) << what;
    EXPECT_EQ(r.a + r.b, r.mother_sces) << what;
    EXPECT_EQ(r.clusters_a, 1) << what;
    EXPECT_EQ(r.clusters_b, 1) << what;
    EXPECT_EQ(r.nuclei_a, 1) << what;
    EXPECT_EQ(r.nuclei_b, 1) << what;
    ratio.push_back(static_cast<double>(std::min(r.a, r.b)) / static_cast<double>(std::max(r.a, r.b)));
  }
  std::sort(ratio.begin(), ratio.end());
  if (ratio.empty()) return;
  std::printf("%s: %zu divisions, daughters' size ratio (smaller / larger) min %.2f, median %.2f, max %.2f\n",
              what.c_str(), ratio.size(), ratio.front(), ratio[ratio.size() / 2], ratio.back());
}

}  // namespace

TEST(Division, ProliferationIn3DConservesElementsAndMakesTwoConnectedCells) {
  std::vector<DivisionRecord> all;
  for (int seed : {1, 2, 3, 4}) {
    auto sim = load("proliferation_3d", {"system.seed=" + std::to_string(seed), "stages.cycle.duration=92"});
    const auto r = divisions(*sim);
    EXPECT_EQ(r.size(), 1u) << "seed " << seed;
    all.insert(all.end(), r.begin(), r.end());
  }
  expect_clean_divisions(all, "proliferation_3d, 4 seeds");
}

TEST(Division, ColonyIn2DEveryDivisionIsClean) {
  auto sim = load("colony_2d", {"stages.proliferate.duration=350"});
  const auto r = divisions(*sim);
  EXPECT_GE(r.size(), 7u);  // three generations
  expect_clean_divisions(r, "colony_2d, 350 s");
}
