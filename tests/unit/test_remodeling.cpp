// Cytoskeleton remodeling (Sec. 2.2.3, 4.2): the selection rules (Eq. 17), the coupled
// polymerization events, migration in 2D and 3D (Figs. 12, 13) and two-cell circling (Fig. 14),
// run from the scenario files in scenarios/.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <omp.h>
#include <memory>
#include <numeric>
#include <ranges>
#include <set>

#include "../support/scenario_run.hpp"
#include "sempp/cell/anatomy.hpp"
#include "sempp/cell/remodeling.hpp"
#include "sempp/core/error.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;
using namespace sempp::test_support;

namespace {

double cell_column(const Observation& o, CellId c, const std::string& name) {
  for (std::size_t k = 0; k < o.cell_columns.size(); ++k)
    if (o.cell_columns[k] == name)
      for (const auto& row : o.cells)
        if (row.cell == c) return row.extra[k];
  ADD_FAILURE() << "no cell column " << name;
  return 0.0;
}

Vec3 centroid(const Simulation& sim, CellId c) {
  for (const auto& row : sim.observe().cells)
    if (row.cell == c) return row.centroid;
  return {};
}

double r_eq(const Simulation& sim, CellId c) { return sim.scaled()[sim.engine().cells[c].type].r_eq; }

}  // namespace

// ---------------------------------------------------------------- selection rules

TEST(PolarThresholds, MeanAndSampleDeviation) {
  // p = 1..5: mu 3, sample variance 10/4, sigma sqrt(2.5).
  const auto t = cell::polar_thresholds({1, 2, 3, 4, 5}, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(t.mu, 3.0);
  EXPECT_DOUBLE_EQ(t.sigma, std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(t.front, 3.0 + std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(t.rear, 3.0 - 2.0 * std::sqrt(2.5));
}

TEST(PolarThresholds, TailFractionsOfANormalSample) {
  // Polar distances drawn from N(2, 3^2): the front set p >= mu + pi sigma holds 1 - Phi(pi) of them.
  std::vector<double> p;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    const auto g = rng::normals({11, rng::Stream::Remodeling, 0, k});
    p.push_back(2.0 + 3.0 * g[0]);
  }
  for (double pi : {0.0, 1.0, 2.0}) {
    const auto t = cell::polar_thresholds(p, pi, pi);
    std::size_t front = 0, rear = 0;
    for (double x : p) front += x >= t.front, rear += x <= t.rear;
    const double expected = 0.5 * std::erfc(pi / std::sqrt(2.0));
    const double tol = 4.0 * std::sqrt(expected * (1 - expected) / static_cast<double>(p.size())) + 0.005;
    const double size = static_cast<double>(p.size());
    EXPECT_NEAR(static_cast<double>(front) / size, expected, tol) << "pi " << pi;
    EXPECT_NEAR(static_cast<double>(rear) / size, expected, tol) << "pi " << pi;
  }
}

TEST(Pick, UniformOverCandidatesAndInRange) {
  EXPECT_EQ(cell::pick(7, 1.0), 6u);
  EXPECT_EQ(cell::pick(7, 1e-300), 0u);
  const std::size_t n = 10, draws = 50000;
  std::vector<double> hits(n, 0.0);
  for (std::uint64_t k = 0; k < draws; ++k) ++hits[cell::pick(n, rng::uniforms({3, rng::Stream::Remodeling, k, 0})[0])];
  double chi2 = 0.0;
  for (double h : hits) chi2 += (h - draws / n) * (h - draws / n) / (draws / n);
  EXPECT_LT(chi2, 27.9);  // chi^2, 9 degrees of freedom, p = 0.001
}

TEST(Extremes, AllTiesOfTheLargestOrSmallest) {
  const std::vector<double> d{3, 1, 4, 1, 4, 2};
  EXPECT_EQ(cell::extremes(d, true), (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(cell::extremes(d, false), (std::vector<std::size_t>{1, 3}));
  EXPECT_TRUE(cell::extremes({}, true).empty());
}

// ---------------------------------------------------------------- event machinery

namespace {

// Migration in 2D with an imposed constant polarity, `seconds` long.
std::unique_ptr<Simulation> imposed_2d(double seconds, bool migrate = true, std::vector<std::string> extra = {}) {
  std::vector<std::string> o = extra;
  o.insert(o.end(), {"stages.relax.duration=2.0", "stages.migrate.duration=" + std::to_string(seconds),
                                "processes.polarity.mode=imposed", "processes.polarity.direction=[1.0, 0.0]"});
  if (!migrate) o.push_back(R"(stages.migrate.processes=["membrane", "polarity"])");
  return load("migration_2d", o);
}

struct Snapshot {
  std::map<ElementId, Vec3> position;  // steady SCEs of cell 0
  std::map<ElementId, double> p;       // their polar distance
  cell::PolarThresholds t;
};

// What the migration process computes from the state it is handed.
Snapshot snapshot(const Engine& e) {
  Snapshot sn;
  const ElementStore& s = e.elements;
  const Box& box = e.config().box;
  const Vec3 c = cell::fit_shapes(s, e.cells.size(), box)[0].centroid, pol = e.cells[0].polarity;
  std::vector<double> p;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i) && s.kind[i] == ElementKind::Sce && s.phi_state[i] == PhiState::Steady) {
      sn.position[s.id[i]] = s.position[i];
      sn.p[s.id[i]] = dot(box.minimum_image(s.position[i] - c), pol);
      p.push_back(sn.p[s.id[i]]);
    }
  sn.t = cell::polar_thresholds(p, 1.0, 1.0);
  return sn;
}

}  // namespace

TEST(MigrationEvents, CountsPhiAndPicksFollowTheThresholds) {
  auto sim = imposed_2d(20.2);  // events at 0.5, 1.0, ..., 20.0 s
  const std::uint32_t n = 100;
  std::size_t inserted = 0, removed = 0, front_ok = 0, rear_ok = 0, mismatches = 0;
  double worst_phi = 0.0;
  Snapshot before;
  std::set<ElementId> seen;
  // The state after each step, and the final one: the process acts on the state it is handed, so a
  // new polymerizing or depolymerizing element was picked from the snapshot of the previous call.
  auto check = [&](const Simulation& s) {
    const Engine& e = s.engine();
    const ElementStore& st = e.elements;
    std::uint32_t count = 0, growing = 0, shrinking = 0;
    double phi = 0.0;
    for (Slot i = 0; i < st.slots(); ++i) {
      if (!st.alive(i)) continue;
      ++count, phi += st.phi[i];
      growing += st.phi_state[i] == PhiState::Polymerizing, shrinking += st.phi_state[i] == PhiState::Depolymerizing;
      const bool is_new = seen.insert(st.id[i]).second;
      if (s.stage() != 1 || before.position.empty()) continue;
      if (is_new) {  // its parent: the nearest steady element of the snapshot
        ++inserted;
        ElementId parent = 0;
        double best = INFINITY;
        for (const auto& [id, y] : before.position)
          if (const double d = norm(y - st.position[i]); d < best) best = d, parent = id;
        front_ok += before.p.at(parent) >= before.t.front;
      }
      if (st.phi_state[i] == PhiState::Depolymerizing && before.position.count(st.id[i])) {
        ++removed;
        rear_ok += before.p.at(st.id[i]) <= before.t.rear;
      }
    }
    worst_phi = std::max(worst_phi, std::abs(phi - n));
    // Each event adds one element for its ramp and takes one away at its end: count = N + events in flight.
    mismatches += count != n + growing || growing != shrinking;
    before = snapshot(e);
  };
  for (const ElementStore& st = sim->engine().elements; Slot i : std::views::iota(Slot{0}, st.slots()))
    if (st.alive(i)) seen.insert(st.id[i]);
  run_each_step(*sim, check);
  check(*sim);
  std::printf("%zu insertions, %zu removals, |sum phi - N| <= %.3g\n", inserted, removed, worst_phi);
  EXPECT_EQ(inserted, 40u);  // one event per 0.5 s over 20 s
  EXPECT_EQ(removed, 40u);
  EXPECT_EQ(front_ok, inserted);
  EXPECT_EQ(rear_ok, removed);
  EXPECT_EQ(mismatches, 0u);
  EXPECT_LE(worst_phi, 1e-9);  // the two ramps are complementary: sum phi = N throughout
}

namespace {

// Largest per-step displacement of any element over a 40 s migration stage with imposed polarity.
double largest_step(bool migrate, const std::string& ramp, const std::string& interval) {
  auto sim = imposed_2d(40.0, migrate, {"processes.migration.ramp=" + ramp, "processes.migration.interval=" + interval});
  double largest = 0.0;
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage() == 1) largest = std::max(largest, s.engine().last_max_displacement());
  });
  return largest;
}

}  // namespace

TEST(MigrationEvents, RampsRemoveTheJolt) {
  // Isolated events (one per T_p = 4 s) against the same run without events (Brownian steps only)
  // and against events without ramps (phi jumps within one step). With ramps the largest step is
  // set by the pull of F_p2 (a = alpha + 8 (1 - phi)) on the removed element's neighbours, about
  // a velocity f r_eq / eta whatever T_p (docs/model.md), a few ordinary steps; without ramps
  // it is tens of them.
  const double ordinary = largest_step(false, "4.0", "4.0"), ramped = largest_step(true, "4.0", "4.0");
  const double instant = largest_step(true, "1e-3", "4.0");
  std::printf("largest step: %.3g m without events, %.3g m with T_p = 4 s ramps (%.2f x), %.3g m without ramps "
              "(%.1f x)\n",
              ordinary, ramped, ramped / ordinary, instant, instant / ordinary);
  EXPECT_LE(ramped, 4.0 * ordinary);
  EXPECT_GE(instant, 10.0 * ordinary);
}

TEST(MigrationEvents, SameRunAtAnyThreadCountAndAfterAResume) {
  // Circling (b) has both event processes; 5 s of its migration stage, on 1 and 2 threads, and
  // once more from its checkpoint half-way (checkpoints every 2.5 s in all three runs).
  const std::vector<std::string> short_run = {"stages.adhere.duration=1.0", "stages.migrate.duration=5.0",
                                              "output.checkpoint_interval=2.5"};
  auto final_state = [&](int threads, bool resume) {
    omp_set_num_threads(threads);
    auto sim = load("circling_b", short_run);
    if (resume) {
      struct Cut : RunObserver {
        std::string saved;
        void checkpoint(const Simulation& s) override {
          if (s.stage() == 1 && saved.empty()) saved = s.save_state();
        }
      } cut;
      sim->run(cut);
      auto again = load("circling_b", short_run);
      again->load_state(cut.saved);
      RunObserver none;
      again->run(none);
      sim = std::move(again);
    } else {
      RunObserver none;
      sim->run(none);
    }
    std::map<ElementId, Vec3> out;
    const ElementStore& st = sim->engine().elements;
    for (Slot i = 0; i < st.slots(); ++i)
      if (st.alive(i)) out[st.id[i]] = st.position[i];
    return out;
  };
  const auto one = final_state(1, false), two = final_state(2, false), resumed = final_state(2, true);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  EXPECT_GT(one.rbegin()->first, 200u);  // events happened: ids beyond the initial 200
  EXPECT_TRUE(one == two) << "1 vs 2 threads";
  EXPECT_TRUE(one == resumed) << "resumed half-way";
}

TEST(MigrationEvents, ResumedRunHasTheOriginalsSlotsAndPositionsAtEveryStep) {
  // Events every 0.5 s with 1 s ramps: removals end at event times, the checkpoint at 2.5 s of the
  // migration stage among them, so elements die in the first step after it. The run that wrote the
  // checkpoint keeps their slots listed until its next rebuild; the resumed run must too (it once
  // rebuilt after that step's ramps and dropped them: the forces differed in the last bits for a
  // few hundred steps, and in a Debug build up to the end).
  omp_set_num_threads(1);
  const std::vector<std::string> short_run = {"stages.adhere.duration=1.0", "stages.migrate.duration=3.0",
                                              "output.checkpoint_interval=2.5"};
  struct Columns {
    std::vector<ElementId> id;
    std::vector<Vec3> position;
    std::vector<double> phi;
    bool operator==(const Columns&) const = default;
  };
  auto columns = [](const Simulation& s) {
    const ElementStore& st = s.engine().elements;
    return Columns{st.id, st.position, st.phi};
  };
  struct Original : RunObserver {
    std::function<Columns(const Simulation&)> columns;
    std::string saved;
    std::vector<Columns> after;  // every step after the checkpoint
    std::size_t dead_after_first = 0;
    void checkpoint(const Simulation& s) override {
      if (s.stage() == 1 && saved.empty()) saved = s.save_state();
    }
    void progress(const Simulation& s) override {
      if (saved.empty()) return;
      if (after.empty()) dead_after_first = s.engine().elements.dead();
      after.push_back(columns(s));
    }
  } original;
  original.columns = columns;
  auto a = load("circling_b", short_run);
  a->run(original);
  ASSERT_FALSE(original.saved.empty());
  ASSERT_EQ(original.after.size(), 500u);
  EXPECT_GT(original.dead_after_first, 0u) << "no removal ends in the first step after the checkpoint";

  struct Resumed : RunObserver {
    std::function<Columns(const Simulation&)> columns;
    const std::vector<Columns>* expected = nullptr;
    std::size_t k = 0, differing = 0, first = 0;
    void progress(const Simulation& s) override {
      if (k < expected->size() && !(columns(s) == (*expected)[k]) && differing++ == 0) first = k + 1;
      ++k;
    }
  } resumed;
  resumed.columns = columns;
  resumed.expected = &original.after;
  auto b = load("circling_b", short_run);
  b->load_state(original.saved);
  b->run(resumed);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(resumed.k, original.after.size());
  EXPECT_EQ(resumed.differing, 0u) << "first at step " << resumed.first << " after the checkpoint";
}

// ---------------------------------------------------------------- migration (Figs. 12, 13)

namespace {

struct Travel {
  double net = 0, directionality = 0, predicted = 0, diameter = 0;
  int max_clusters = 0;
  std::size_t count_mismatch = 0;
  double worst_phi = 0;  // largest |sum of phi - N| of the cell
};

// Runs a migration scenario and measures cell 0 over its last stage.
Travel migrate(const std::string& name, const std::vector<std::string>& overrides, bool events) {
  std::vector<std::string> o = overrides;
  auto sim = load(name, o);
  const std::size_t last = sim->scenario().stages.size() - 1;
  if (!events) {
    std::vector<std::string> off = o;
    std::string kept;
    for (const std::string& p : sim->scenario().stages[last].processes)
      if (p != "migration") kept += (kept.empty() ? "\"" : ", \"") + p + "\"";
    off.push_back("stages." + sim->scenario().stages[last].name + ".processes=[" + kept + "]");
    sim = load(name, off);
  }
  Travel tr;
  tr.diameter = 2.0 * sim->scenario().types[0].radius;
  const std::uint32_t n = sim->engine().cells[0].elements;
  Vec3 start{};
  const double link = 1.5 * r_eq(*sim, 0);
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage() != last) return;
    if (s.stage_step() == 1) start = centroid(s, 0);
    if (s.stage_step() % 1000 != 0) return;  // every second
    std::uint32_t count = 0, growing = 0, shrinking = 0;
    double phi = 0.0;
    const ElementStore& st = s.engine().elements;
    for (Slot i = 0; i < st.slots(); ++i)
      if (st.alive(i) && st.cell[i] == 0) {
        ++count, phi += st.phi[i];
        growing += st.phi_state[i] == PhiState::Polymerizing, shrinking += st.phi_state[i] == PhiState::Depolymerizing;
      }
    tr.count_mismatch += count != n + growing || growing != shrinking;
    tr.worst_phi = std::max(tr.worst_phi, std::abs(phi - n));
    tr.max_clusters = std::max(tr.max_clusters, clusters(s.engine(), 0, link));
  });
  const Observation ob = sim->observe();
  tr.net = norm(ob.cells[0].centroid - start);
  if (events) {
    tr.directionality = cell_column(ob, 0, "directionality");
    tr.predicted = cell_column(ob, 0, "predicted_displacement");
  }
  return tr;
}

// Every run must travel at least two diameters as predicted by Eq. 17, in one piece, conserving its
// elements; directionality is a property of the ensemble, not of one realization (2D, seeds 1-10 in
// Release, 2026-12-18: 0.68-0.94, mean 0.84, sd 0.08), so it is judged as the mean over `seeds`.
// Without migration (first seed only) the cell stays put.
void expect_migrates(const std::string& name, const std::vector<int>& seeds) {
  double directionality = 0.0;
  for (const int seed : seeds) {
    const Travel on = migrate(name, {"system.seed=" + std::to_string(seed)}, true);
    std::printf("%s seed %d: %.1f um (%.2f diameters), directionality %.2f, predicted %.1f um (%+.1f %%), "
                "%d cluster(s), |sum phi - N| <= %.2g\n",
                name.c_str(), seed, on.net * 1e6, on.net / on.diameter, on.directionality, on.predicted * 1e6,
                100.0 * (on.net / on.predicted - 1.0), on.max_clusters, on.worst_phi);
    EXPECT_GE(on.net, 2.0 * on.diameter) << "seed " << seed;
    EXPECT_NEAR(on.net / on.predicted, 1.0, 0.2) << "seed " << seed;
    EXPECT_EQ(on.max_clusters, 1) << "seed " << seed;
    EXPECT_EQ(on.count_mismatch, 0u) << "seed " << seed;
    EXPECT_LE(on.worst_phi, 1.0) << "seed " << seed;
    directionality += on.directionality / static_cast<double>(seeds.size());
  }
  std::printf("%s: mean directionality %.3f over %zu seed(s)\n", name.c_str(), directionality, seeds.size());
  EXPECT_GE(directionality, 0.7);
  const Travel off = migrate(name, {"system.seed=" + std::to_string(seeds.front())}, false);
  std::printf("%s without migration: %.2f um (%.3f diameters)\n", name.c_str(), off.net * 1e6, off.net / off.diameter);
  EXPECT_LT(off.net, 0.2 * off.diameter);
  EXPECT_EQ(off.max_clusters, 1);
}

}  // namespace

TEST(Migration, TwoDimensionsPolarityFromTheShape) {
  auto sim = load("migration_2d");
  ASSERT_EQ(sim->scenario().processes.at("polarity").at("mode"), ParamValue(std::string("shape")));
  expect_migrates("migration_2d", {1, 2, 3, 4});  // about 6 s each in Release
}

// One seed (the scenario file's): a 3D run takes minutes in Release and half an hour under ASan.
TEST(Migration, ThreeDimensionsOnASubstrate) { expect_migrates("migration_3d", {5}); }

// ---------------------------------------------------------------- circling (Fig. 14)

namespace {

struct Circling {
  double contact_fraction = 0, final_contact = 0, angle_min = 0, angle_max = 0, final_distance = 0;
};

Circling circle(const std::string& name) {
  auto sim = load(name);
  Circling c;
  std::size_t samples = 0, touching = 0;
  const std::size_t last = sim->scenario().stages.size() - 1;
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage() != last || s.stage_step() % 1000 != 0) return;
    const Observation o = s.observe();
    const double contact = value_of(o, "pair_contact"), angle = value_of(o, "pair_angle");
    ++samples, touching += contact > 0.5;
    c.angle_min = std::min(c.angle_min, angle), c.angle_max = std::max(c.angle_max, angle);
    c.final_contact = contact, c.final_distance = value_of(o, "pair_distance");
  });
  c.contact_fraction = static_cast<double>(touching) / static_cast<double>(samples);
  std::printf("%s: in contact %.0f %% of the run, at the end %s, distance %.1f um, angle swept %.2f rad\n",
              name.c_str(), 100.0 * c.contact_fraction, c.final_contact > 0.5 ? "yes" : "no",
              c.final_distance * 1e6, c.angle_max - c.angle_min);
  return c;
}

}  // namespace

TEST(Circling, WithoutRemodelingTheCellsPart) {
  const Circling c = circle("circling_a");
  EXPECT_EQ(c.final_contact, 0.0);
  EXPECT_LT(c.contact_fraction, 0.5);
}

TEST(Circling, DensityRemodelingKeepsContactWhileTheCellCircles) {
  const Circling c = circle("circling_b");
  EXPECT_EQ(c.contact_fraction, 1.0);
  EXPECT_GE(c.angle_max - c.angle_min, 0.5);  // rad: about 10 um along the neighbour's surface
}

TEST(Circling, InternalDensityRemodelingDoesNotHold) {
  const Circling c = circle("circling_c");  // the paper: (c) does not reproduce (b)
  EXPECT_LT(c.contact_fraction, 1.0);
}

// ---------------------------------------------------------------- density-aware remodeling presets

namespace {

// circling_b with the remodeling strategy replaced by `preset`, written beside the test's files.
std::string circling_with_preset(const std::string& preset) {
  std::ifstream in(std::string(SEMPP_SOURCE_DIR) + "/scenarios/circling_b.toml");
  std::string text, line;
  while (std::getline(in, line))
    if (line.rfind("metric", 0) != 0 && line.rfind("where", 0) != 0 && line.rfind("direction", 0) != 0)
      text += line + "\n";
  const std::string path = ::testing::TempDir() + "circling_" + preset + ".toml";
  std::ofstream(path) << text << "preset = \"" << preset << "\"\n";  // [processes.remodeling] is the last table
  return path;
}

}  // namespace

// Observables fall on the event steps (both every 0.5 s) and are taken after the processes, so
// they see the density the process used, the fresh copy (phi 0) on its parent and the element
// whose removal just began (phi 1).
struct AtEvents : RunObserver {
  std::function<void(const Simulation&)> each;
  void observables(const Simulation& s) override { each(s); }
};

TEST(RemodelingPresets, PicksTheDensityExtremesOfThePresetsElements) {
  for (const std::string preset : {"internal", "internal_membrane", "external"}) {
    auto loaded = io::load_scenario(circling_with_preset(preset),
                                    {"stages.migrate.duration=10.0", "output.observable_interval=0.5"});
    Simulation sim(loaded.scenario);
    sim.check_start();
    const bool membrane_only = preset != "internal";
    auto metric = [&](const ElementStore& s, Slot i) -> double {
      return preset == "external" ? s.density_ext[i] : s.density_int[i];
    };
    std::size_t events = 0, at_max = 0, at_min = 0;
    AtEvents o;
    o.each = [&](const Simulation& s) {
      if (s.stage() != 1 || s.stage_step() == 0) return;
      const ElementStore& st = s.engine().elements;
      std::vector<Slot> fresh, leaving, eligible;
      for (Slot i = 0; i < st.slots(); ++i) {
        if (!st.alive(i) || st.cell[i] != 0 || st.kind[i] != ElementKind::Sce) continue;
        if (st.phi_state[i] == PhiState::Polymerizing && st.phi[i] == 0.0) fresh.push_back(i);
        const bool just_left = st.phi_state[i] == PhiState::Depolymerizing && st.phi[i] == 1.0;
        if (just_left) leaving.push_back(i);
        if ((st.phi_state[i] == PhiState::Steady || just_left) && (!membrane_only || (st.flags[i] & flag::kMembrane)))
          eligible.push_back(i);
      }
      ASSERT_EQ(fresh.size(), 1u) << preset << " t " << s.engine().time();
      ASSERT_EQ(leaving.size(), 1u) << preset << " t " << s.engine().time();
      double hi = -INFINITY, lo = INFINITY, parent = NAN;
      for (Slot i : eligible) {
        hi = std::max(hi, metric(st, i)), lo = std::min(lo, metric(st, i));
        if (st.position[i] == st.position[fresh[0]]) parent = metric(st, i);
      }
      ++events, at_max += parent == hi, at_min += metric(st, leaving[0]) == lo;
    };
    sim.run(o);
    std::printf("%s: %zu events, %zu inserted at the largest and %zu removed at the smallest density\n",
                preset.c_str(), events, at_max, at_min);
    EXPECT_EQ(events, 20u) << preset;  // every 0.5 s over 10 s
    EXPECT_EQ(at_max, events) << preset;
    EXPECT_EQ(at_min, events) << preset;
  }
}

TEST(RemodelingPresets, APresetExcludesTheKeysItSets) {
  try {
    load("circling_b", {"processes.remodeling.preset=external"});
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not with `preset`"), std::string::npos) << e.what();
  }
}
