// Numerical guards (docs/hardening.md): the time-step limits against an actual divergence, the
// refusal and warning before a run (held stages skipped), the step-displacement guard, coincident
// fully polymerized elements (never insertions at a parent's position), and saved states that are
// validated and loaded all-or-nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>

#include "../support/cells.hpp"
#include "sempp/core/error.hpp"
#include "sempp/forces/stability.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/guards.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// |r - r_eq| / r_eq of an isolated pair started at r_eq (1 + 1e-4), after `steps` noise-free steps.
double pair_deviation_after(double dt_factor, int steps) {
  test_support::CellSpec c;
  c.dim = 2;
  EngineConfig cfg = test_support::cell_config(c);
  const TimeStepLimits limits = time_step_limits(cfg.pairs, cfg.sce_drag, 2);
  cfg.dt = dt_factor * limits.pair;
  Engine e(cfg);
  const double r_eq = cfg.pairs.intra(0).r_eq;
  e.add_cell(0);
  for (double x : {0.0, r_eq * (1.0 + 1e-4)}) {
    ElementInit init;
    init.position = {x, 0, 0};
    init.drag = cfg.sce_drag[0];
    e.add_element(init);
  }
  e.run(static_cast<std::uint64_t>(steps));
  const double r = norm(e.elements.position[0] - e.elements.position[1]);
  return std::abs(r - r_eq) / r_eq;
}

io::LoadedScenario scenario(const std::string& text) { return io::resolve_scenario(io::parse_toml(text, "case.toml"), "case.toml"); }

const char* kOneCell =
    "[system]\ndimension = 2\ntemperature = 298.0\n[cell_types.cell]\nelements = 30\n"
    "[[cells]]\ncenter = [0.0, 0.0]\n";

std::string with_stage(double dt, bool mechanics) {
  return std::string(kOneCell) + "[[stages]]\nname = \"relax\"\nduration = 0.01\ndt = 1e-3\n" +
         "[[stages]]\nname = \"late\"\nduration = 100.0\ndt = " + std::to_string(dt) + "\nmechanics = " +
         (mechanics ? "true" : "false") + "\n";
}

}  // namespace

TEST(StabilityLimits, IsolatedPairDivergesJustAboveThePairLimitAndRelaxesBelow) {
  EXPECT_LT(pair_deviation_after(0.95, 60), 1e-4 * 0.01);  // |1 - dt k mu| = 0.9 per step
  EXPECT_GT(pair_deviation_after(1.05, 60), 1e-4 * 10.0);  // 1.1 per step
}

TEST(StabilityLimits, PackedEstimateIsThePairLimitOverTheLatticeFactor) {
  test_support::CellSpec c;
  for (int dim : {2, 3}) {
    c.dim = dim;
    const EngineConfig cfg = test_support::cell_config(c);
    const TimeStepLimits l = time_step_limits(cfg.pairs, cfg.sce_drag, dim);
    EXPECT_DOUBLE_EQ(l.pair / l.packed, dim == 2 ? 3.0 : 4.0);
    EXPECT_DOUBLE_EQ(l.pair, 2.0 / (l.stiffness * l.mobility));
    EXPECT_DOUBLE_EQ(l.mobility, 2.0 / cfg.sce_drag[0]);
    EXPECT_TRUE(l.intra);  // intra-cell adhesion is the stronger law (inter_strength 0.4)
  }
}

TEST(StabilityLimits, VerdictsAndMessageCarryTheNumbers) {
  TimeStepLimits l;
  l.packed = 0.01, l.pair = 0.03, l.intra = true, l.type_a = l.type_b = 0, l.stiffness = 2.0, l.mobility = 5.0;
  EXPECT_EQ(judge_time_step(0.01, l), StepVerdict::Ok);
  EXPECT_EQ(judge_time_step(0.02, l), StepVerdict::Warn);
  EXPECT_EQ(judge_time_step(0.031, l), StepVerdict::Refuse);
  const std::string refuse = time_step_message("stages.s.dt", 0.5, l, {"cell"});
  for (const char* part : {"stages.s.dt = 0.5 s", "far above", "0.03 s", "0.01 s", "k = |dF/dr|(r_eq) = 2 N/m",
                           "1/eta_a + 1/eta_b = 5", "intra-cell law of \"cell\""})
    EXPECT_TRUE(contains(refuse, part)) << part << " in: " << refuse;
  const std::string warn = time_step_message("stages.s.dt", 0.02, l, {"cell"});
  EXPECT_TRUE(contains(warn, "above the estimated stable time step 0.01 s")) << warn;
}

TEST(StabilityGuard, RefusesAMovingStageFarAboveTheLimitButNotAHeldOne) {
  {
    Simulation sim(scenario(with_stage(1.0, true)).scenario);
    try {
      sim.check_start();
      FAIL() << "a 1 s step was accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), "stages.late.dt = 1 s is far above the stable time step")) << e.what();
    }
  }
  Simulation held(scenario(with_stage(1.0, false)).scenario);
  EXPECT_TRUE(held.check_start().empty());
}

TEST(StabilityGuard, WarnsBetweenTheEstimateAndTheLimit) {
  const io::LoadedScenario probe = scenario(with_stage(1e-3, true));
  std::vector<potentials::ScaledParams> scaled;
  const EngineConfig cfg = engine_config(probe.scenario, scaled);
  const TimeStepLimits l = time_step_limits(cfg.pairs, cfg.sce_drag, 2);
  Simulation sim(scenario(with_stage(0.5 * (l.packed + l.pair), true)).scenario);
  const std::vector<std::string> w = sim.check_start();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "stages.late.dt")) << w[0];
  EXPECT_TRUE(contains(w[0], "above the estimated stable time step")) << w[0];
  Simulation fine(scenario(with_stage(0.5 * l.packed, true)).scenario);
  EXPECT_TRUE(fine.check_start().empty());
}

TEST(StepGuard, StopsOnAStepLongerThanTheLimitWithElementAndCell) {
  test_support::CellSpec c;
  c.elements = 30;
  EngineConfig cfg = test_support::cell_config(c);
  cfg.noise = {Noise::Mode::Temperature, 298.0, 0.0};
  const double r_eq = cfg.pairs.intra(0).r_eq;
  cfg.max_step = 1e-6 * r_eq;  // far below what thermal noise moves an element in a step
  Engine e(cfg);
  test_support::add_round_cell(e, c, {0, 0, 0});
  try {
    e.step();
    FAIL() << "expected a GuardError";
  } catch (const GuardError& err) {
    const std::string msg = err.what();
    EXPECT_TRUE(contains(msg, "of cell 0 moved")) << msg;
    EXPECT_TRUE(contains(msg, "in step 0 (t = 0 s)")) << msg;
    EXPECT_TRUE(contains(msg, "system.max_step_displacement")) << msg;
  }
  cfg.max_step = 0.0;  // unchecked: the same step passes
  Engine free(cfg);
  test_support::add_round_cell(free, c, {0, 0, 0});
  EXPECT_NO_THROW(free.step());
}

TEST(StepGuard, InsertionsAtTheParentsPositionNeverTripIt) {
  test_support::CellSpec c;
  c.elements = 60;
  c.dim = 2;
  EngineConfig cfg = test_support::cell_config(c);
  cfg.noise = {Noise::Mode::Temperature, 298.0, 0.0};
  cfg.max_step = 0.5 * cfg.pairs.intra(0).r_eq;  // the scenario default
  Engine e(cfg);
  test_support::add_round_cell(e, c, {0, 0, 0});
  for (int k = 0; k < 400; ++k) {
    if (k % 4 == 0) e.insert_copy(static_cast<Slot>(k % e.elements.slots()), 0.05);
    ASSERT_NO_THROW(e.step()) << "step " << k;
  }
  EXPECT_EQ(e.elements.live(), 160u);
}

namespace {

test_support::CellSpec two_d() {
  test_support::CellSpec c;
  c.dim = 2;
  return c;
}

// One cell of elements at (x, 0, 0), in the order given.
void add_on_x_axis(Engine& e, std::initializer_list<double> xs) {
  e.add_cell(0);
  ElementInit init;
  init.drag = e.config().sce_drag[0];
  for (double x : xs) {
    init.position = {x, 0, 0};
    e.add_element(init);
  }
}

}  // namespace

TEST(CoincidentGuard, FindsSettledPairsButNotCopiesRampingUp) {
  Engine e(test_support::cell_config(two_d()));
  const double r_eq = e.config().pairs.intra(0).r_eq;
  add_on_x_axis(e, {0.0, 0.0, 3.0 * r_eq});
  const Slot copy = e.insert_copy(2, 0.05);  // at its parent's exact position, phi from 0
  e.compute_forces();
  const auto same = coincident_pairs(e.elements, e.neighbor_list(), e.config().box, 1e-9 * r_eq);
  ASSERT_EQ(same.size(), 1u);
  EXPECT_EQ(e.elements.position[same[0].first].x, 0.0);
  EXPECT_EQ(e.elements.position[same[0].second].x, 0.0);
  EXPECT_NE(same[0].first, copy);
  EXPECT_NE(same[0].second, copy);
}

TEST(CoincidentGuard, WarnsForTwoElementsAtOnePosition) {
  const std::string two = "[system]\ndimension = 2\ntemperature = 0.0\n[cell_types.cell]\nelements = 20\n"
                          "[[cells]]\ncenter = [0.0, 0.0]\nshape = \"element\"\n[[cells]]\ncenter = [0.0, 0.0]\n"
                          "shape = \"element\"\n[[stages]]\nname = \"s\"\nduration = 0.01\ndt = 1e-3\n";
  Simulation sim(scenario(two).scenario);
  const std::vector<std::string> w = sim.check_start();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "1 pair(s) of fully polymerized elements share a position")) << w[0];
  EXPECT_TRUE(contains(w[0], "of cell 0 and element")) << w[0];
  Simulation apart(scenario(std::string(two).replace(two.rfind("[0.0, 0.0]"), 10, "[\"5 um\", 0.0]")).scenario);
  EXPECT_TRUE(apart.check_start().empty());
}

namespace {
// A short run of one cell with noise, as the state to save and corrupt.
std::unique_ptr<Simulation> ran_one_cell() {
  auto sim = std::make_unique<Simulation>(
      scenario(std::string(kOneCell) + "[[stages]]\nname = \"s\"\nduration = 0.05\ndt = 1e-3\n").scenario);
  sim->check_start();
  RunObserver quiet;
  sim->run(quiet);
  return sim;
}
}  // namespace

TEST(StateGuard, NonFiniteSavedPositionIsRejectedAndNothingIsLoaded) {
  auto source = ran_one_cell();
  source->engine().elements.position[3].x = std::numeric_limits<double>::quiet_NaN();
  const std::string poisoned = source->save_state();
  auto target = ran_one_cell();
  target->engine().elements.position[0].y += 1e-7;  // differs from the poisoned state everywhere else too
  const std::string before = target->save_state();
  try {
    target->load_state(poisoned);
    FAIL() << "a NaN position was loaded";
  } catch (const RuntimeError& e) {
    EXPECT_TRUE(contains(e.what(), "non-finite position")) << e.what();
    EXPECT_TRUE(contains(e.what(), "slot 3")) << e.what();
  }
  EXPECT_EQ(target->save_state(), before);
}

TEST(StateGuard, EveryTruncationIsRejectedAndLeavesTheSimulationUntouched) {
  const std::string state = ran_one_cell()->save_state();
  auto target = ran_one_cell();
  const std::string before = target->save_state();
  for (std::size_t n = 0; n < state.size(); n += 13) EXPECT_THROW(target->load_state(state.substr(0, n)), RuntimeError) << n;
  EXPECT_EQ(target->save_state(), before);
  EXPECT_NO_THROW(target->load_state(state));
}

TEST(StepGuard, CopiesSeparatingFromTheirParentsAreExplainedEvenWhenTheirRampIsShorterThanAStep) {
  // cell_anatomy_3d with its grow stage compressed to 20 steps (as the shortened runs of
  // test_run.py do): T_p = T/N = 2e-5 s < dt, so each copy is at full phi one step after its
  // insertion and the pair flies apart by more than 0.5 r_eq in a step.
  const std::vector<std::string> shortened = {"stages.0.duration=0.02", "stages.1.duration=0.02",
                                              "stages.2.duration=0.02", "stages.3.duration=0.02"};
  auto sim = std::make_unique<Simulation>(
      io::load_scenario(std::string(SEMPP_SOURCE_DIR) + "/scenarios/cell_anatomy_3d.toml", shortened).scenario);
  sim->check_start();
  struct Largest : RunObserver {
    double step = 0.0;
    void progress(const Simulation& s) override { step = std::max(step, s.engine().last_max_displacement()); }
  } largest;
  EXPECT_NO_THROW(sim->run(largest));
  EXPECT_GT(largest.step, sim->engine().config().max_step);  // the guard saw those moves and explained them
}

TEST(StepGuard, LongestUnexplainedMoveSkipsOnlyElementsOverlappingAFreshCopy) {
  Engine e(test_support::cell_config(two_d()));
  const double r_eq = e.config().pairs.intra(0).r_eq;
  add_on_x_axis(e, {0.0, 5.0 * r_eq, 5.1 * r_eq});
  e.compute_forces();
  const Slot copy = e.insert_copy(0, 1e-5);
  e.compute_forces();
  const std::vector<Vec3> before = e.elements.position;
  for (Slot i = 0; i < e.elements.slots(); ++i) e.elements.position[i].y += (i == 2 ? 0.9 : 0.7) * r_eq;
  const double t = e.time(), dt = e.dt();
  // Slots 0 and the copy overlap a fresh copy: explained. Slots 1 and 2 overlap each other (0.1 r_eq),
  // but neither is a copy: the longer move (slot 2) is reported.
  Move m = longest_unexplained_move(e.elements, before, e.neighbor_list(), e.config().box, 0.5 * r_eq, 0.5 * r_eq, t, dt);
  EXPECT_EQ(m.slot, 2u);
  EXPECT_NEAR(m.distance, 0.9 * r_eq, 1e-12 * r_eq);
  e.elements.position[2].y = before[2].y;
  m = longest_unexplained_move(e.elements, before, e.neighbor_list(), e.config().box, 0.5 * r_eq, 0.5 * r_eq, t, dt);
  EXPECT_EQ(m.slot, 1u);
  // Long after the insertion the copy is an ordinary element again.
  const double later = t + 1e-5 + (kInsertionSettleSteps + 1) * dt;
  m = longest_unexplained_move(e.elements, before, e.neighbor_list(), e.config().box, 0.5 * r_eq, 0.5 * r_eq, later, dt);
  EXPECT_EQ(m.slot, 0u);
  EXPECT_NE(copy, 0u);
}
