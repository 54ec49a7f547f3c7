// Juxtacrine signaling (Sec. 4.4, Figs. 16-18): the kinetics of Eqs. 18-20 against independent
// values and finite differences, the homogeneous steady state and its relaxation, the RK4 order,
// the contact weights of Eqs. 23-24, the patterning intensity of Eqs. 21-22, the one-element
// lattice ensembles of Fig. 17 and the many-element tissue of Fig. 18 run from the scenario files.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <set>

#include "../support/scenario_run.hpp"
#include "sempp/integrate/rk4.hpp"
#include "sempp/signaling/contacts.hpp"
#include "sempp/signaling/juxtacrine.hpp"

using namespace sempp;
using namespace sempp::signaling;
using namespace sempp::test_support;

namespace {

const Species kSteady{477.5, 1924.9, 198.7};  // the paper's homogeneous steady state

// The homogeneous system (<x> = x) from x0 over `minutes` in steps of h.
Species evolve_homogeneous(Species x0, double minutes, double h, const JuxtacrineParams& p = {}) {
  std::vector<double> y(x0.begin(), x0.end());
  Rk4Workspace w;
  auto f = [&](const std::vector<double>& s, std::vector<double>& d) {
    const Species x{s[0], s[1], s[2]};
    const Species r = rates(x, x, p);
    d.assign(r.begin(), r.end());
  };
  const auto steps = static_cast<long>(std::llround(minutes / h));
  for (long k = 0; k < steps; ++k) rk4_step(y, h, f, w);
  return {y[0], y[1], y[2]};
}

}  // namespace

// Eq. 18 written out term by term, and Eq. 20 in the printed form C4^n b^n / (C5^n + b^n) with the
// documented C4 = 5.322146228473763 for n = 3 (docs/model.md): the same production.
TEST(JuxtacrineKinetics, RatesMatchTheEquationsTermByTerm) {
  const JuxtacrineParams p;
  const Species x{400.0, 2100.0, 150.0}, avg{520.0, 1800.0, 230.0};
  const double pa = 8.311236084549572 * 150.0 / (50.0 + 150.0);
  const double printed_c4 = 5.322146228473763;
  const double pf = 15.0 + std::pow(printed_c4, 3) * std::pow(150.0, 3) / (std::pow(260.0, 3) + std::pow(150.0, 3));
  const double ka = 3.004907577982564e-05;
  const Species expected{-ka * 400.0 * 1800.0 + 0.12 * 230.0 - 0.006 * 400.0 + pa,
                         -ka * 520.0 * 2100.0 + 0.12 * 150.0 - 0.03 * 2100.0 + pf,
                         ka * 520.0 * 2100.0 - 0.12 * 150.0 - 0.019 * 150.0};
  const Species r = rates(x, avg, p);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], expected[k], 1e-9 * (1.0 + std::abs(expected[k]))) << k;
}

TEST(JuxtacrineKinetics, JacobianMatchesFiniteDifferences) {
  const JuxtacrineParams p;
  for (const Species& x : {kSteady, Species{585.0, 545.0, 69.0}, Species{100.0, 3000.0, 400.0}}) {
    const auto J = homogeneous_jacobian(x, p);
    for (int c = 0; c < 3; ++c) {
      const double h = 1e-4 * x[c];
      Species up = x, down = x;
      up[c] += h, down[c] -= h;
      const Species ru = rates(up, up, p), rd = rates(down, down, p);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(J[r][c], (ru[r] - rd[r]) / (2 * h), 1e-7 * (1.0 + std::abs(J[r][c])));
    }
  }
}

// The reconstructed set reproduces the paper's steady state, and the second stable state and the
// relaxation eigenvalues documented for it.
TEST(JuxtacrineKinetics, SteadyStatesAndTheirStability) {
  const JuxtacrineParams p;
  const Species s = homogeneous_steady_state({480.0, 1900.0, 200.0}, p);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s[k], kSteady[k], 1e-9 * kSteady[k]) << k;
  const Species other = homogeneous_steady_state({585.0, 545.0, 69.0}, p);  // the second stable state
  EXPECT_NEAR(other[0] / 585.0, 1.0, 0.02);
  EXPECT_NEAR(other[1] / 545.0, 1.0, 0.02);
  EXPECT_NEAR(other[2] / 69.0, 1.0, 0.02);
  auto real_parts = [&](const Species& x) {
    const auto Jx = homogeneous_jacobian(x, p);
    Eigen::Matrix3d mx;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) mx(r, c) = Jx[r][c];
    const Eigen::Vector3cd e = Eigen::EigenSolver<Eigen::Matrix3d>(mx).eigenvalues();
    return std::max({e[0].real(), e[1].real(), e[2].real()});
  };
  EXPECT_LT(real_parts(other), 0.0);

  const auto J = homogeneous_jacobian(s, p);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = J[r][c];
  auto ev = Eigen::EigenSolver<Eigen::Matrix3d>(m).eigenvalues();
  std::vector<std::complex<double>> e(ev.data(), ev.data() + 3);
  std::sort(e.begin(), e.end(), [](auto a, auto b) { return a.real() < b.real(); });
  EXPECT_NEAR(e[0].real(), -0.243, 0.001);
  EXPECT_NEAR(e[0].imag(), 0.0, 1e-12);
  EXPECT_NEAR(e[1].real(), -0.00205, 0.00005);
  EXPECT_NEAR(std::abs(e[1].imag()), 0.0046, 0.0001);
}

// Acceptance: a single cell with <x> = x starting within 1 % converges to the steady state within
// 0.1 molecules (a slowly damped oscillation: e-folding time 1 / 0.00205 = 490 min).
TEST(JuxtacrineKinetics, HomogeneousCellConvergesToTheSteadyState) {
  const Species start{kSteady[0] * 1.01, kSteady[1] * 0.99, kSteady[2] * 1.01};
  double reached = -1.0;
  Species x = start;
  for (int block = 1; block <= 100; ++block) {  // 100 x 100 min
    x = evolve_homogeneous(x, 100.0, 0.1);
    const bool within = std::abs(x[0] - kSteady[0]) < 0.1 && std::abs(x[1] - kSteady[1]) < 0.1 &&
                        std::abs(x[2] - kSteady[2]) < 0.1;
    if (within && reached < 0) reached = 100.0 * block;
    if (!within) reached = -1.0;  // must stay within once there
  }
  EXPECT_GT(reached, 0.0) << "not within 0.1 after 10000 min: " << x[0] << " " << x[1] << " " << x[2];
  EXPECT_GT(reached, 1000.0);  // the slow relaxation: not immediately
  RecordProperty("minutes_to_within_0_1", std::to_string(reached));
}

// Global error O(h^4): halving h divides the error by ~16 (reference: h / 16).
TEST(JuxtacrineKinetics, Rk4IsFourthOrder) {
  const Species start{kSteady[0] * 1.3, kSteady[1] * 0.7, kSteady[2] * 1.2};
  const Species ref = evolve_homogeneous(start, 200.0, 0.25 / 16);
  auto error = [&](double h) {
    const Species x = evolve_homogeneous(start, 200.0, h);
    return std::max({std::abs(x[0] - ref[0]), std::abs(x[1] - ref[1]), std::abs(x[2] - ref[2])});
  };
  const double ratio = error(1.0) / error(0.5);
  EXPECT_GT(ratio, 13.0);
  EXPECT_LT(ratio, 19.0);
}

// ---------------------------------------------------------------- contact weights

TEST(ContactWeights, RegularOneElementLatticeGivesExactlyOneSixth) {
  const double d = 20e-6;
  Box box;
  box.dim = 2;
  box.lo = {-0.5 * d, -0.25 * std::sqrt(3.0) * d, 0};
  box.hi = box.lo + Vec3{8 * d, 4 * std::sqrt(3.0) * d, 0};
  box.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Open};
  std::vector<Vec3> x;
  std::vector<std::uint32_t> cell;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      x.push_back({d * (i + 0.5 * (j % 2)), d * std::sqrt(3.0) / 2 * j, 0});
      cell.push_back(static_cast<std::uint32_t>(cell.size()));
    }
  for (auto norm : {Normalisation::Contacts, Normalisation::Membrane}) {
    const ContactWeights w = contact_weights(x, cell, std::vector<double>(64, 1.5 * d), 64, box, norm);
    for (std::size_t i = 0; i < 64; ++i) {
      ASSERT_EQ(w.neighbors_of(i), 6u) << i;
      for (std::uint32_t k = w.start[i]; k < w.start[i + 1]; ++k) {
        EXPECT_EQ(w.weight[k], 1.0 / 6.0);
        EXPECT_NEAR(norm2(box.minimum_image(x[w.neighbor[k]] - x[i])), d * d, 1e-12 * d * d);
      }
    }
  }
}

// A hand-computed case: cell 0 has membrane elements A (touching B and C) and A' (touching only C);
// cell 1 has B (touching A), cell 2 has C (touching A and A'). n: A 2, A' 1, B 1, C 2.
//   A:  N = {B, C}, shares n_B / (n_B + n_C) = 1/3 to cell 1, 2/3 to cell 2;  A': {C}, 1 to cell 2.
//   Contacts (A_0 = 2): w_01 = 1/6, w_02 = 5/6.  B: {A} -> w_10 = 1.  C: {A, A'} -> w_20 = 1.
TEST(ContactWeights, HandComputedCase) {
  Box box;
  box.dim = 2;
  const std::vector<Vec3> x{{0, 0, 0}, {0, 3, 0}, {-1, -0.5, 0}, {1, 1.5, 0}};  // A, A', B, C
  const std::vector<std::uint32_t> cell{0, 0, 1, 2};
  const std::vector<double> r(4, 1.9);
  // distances: A-B 1.118, A-C 1.803, A'-C 1.803, A'-B 3.64, B-C 2.83
  const ContactWeights w = contact_weights(x, cell, r, 3, box);
  ASSERT_EQ(w.neighbors_of(0), 2u);
  EXPECT_NEAR(w.weight[w.start[0]], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(w.weight[w.start[0] + 1], 5.0 / 6.0, 1e-15);
  ASSERT_EQ(w.neighbors_of(1), 1u);
  EXPECT_EQ(w.weight[w.start[1]], 1.0);
  ASSERT_EQ(w.neighbors_of(2), 1u);
  EXPECT_EQ(w.weight[w.start[2]], 1.0);
  // Membrane: cell 1's row as before, cell 0 divides by its 2 elements too (both touch).
  const ContactWeights m = contact_weights(x, cell, r, 3, box, Normalisation::Membrane);
  EXPECT_NEAR(m.row_sum(0), 1.0, 1e-15);
  // A third element of cell 0 far away, touching nothing: Contacts unchanged, Membrane sums to 2/3.
  auto x3 = x;
  auto cell3 = cell;
  x3.push_back({0, 30, 0}), cell3.push_back(0);
  EXPECT_NEAR(contact_weights(x3, cell3, std::vector<double>(5, 1.9), 3, box).row_sum(0), 1.0, 1e-15);
  EXPECT_NEAR(contact_weights(x3, cell3, std::vector<double>(5, 1.9), 3, box, Normalisation::Membrane).row_sum(0),
              2.0 / 3.0, 1e-15);
}

// Random points in 4 x 4 square cells: the neighbour sets equal a brute-force search, and every
// row sums to 1 (Contacts) or to the fraction of the cell's elements in contact (Membrane).
TEST(ContactWeights, IrregularTissueAgainstBruteForce) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  Box box;
  box.dim = 2;
  std::vector<Vec3> x;
  std::vector<std::uint32_t> cell;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p{u(gen), u(gen), 0};
    x.push_back(p);
    cell.push_back(static_cast<std::uint32_t>(std::floor(p.x / 2.5)) * 4 + static_cast<std::uint32_t>(std::floor(p.y / 2.5)));
  }
  const double r = 0.3;
  std::vector<std::set<std::uint32_t>> expected(16);
  std::vector<double> members(16, 0.0), touching(16, 0.0);
  for (std::size_t a = 0; a < x.size(); ++a) {
    bool any = false;
    for (std::size_t b = 0; b < x.size(); ++b)
      if (cell[a] != cell[b] && norm(x[a] - x[b]) <= r) expected[cell[a]].insert(cell[b]), any = true;
    members[cell[a]] += 1.0, touching[cell[a]] += any ? 1.0 : 0.0;
  }
  const ContactWeights w = contact_weights(x, cell, std::vector<double>(x.size(), r), 16, box);
  const ContactWeights m = contact_weights(x, cell, std::vector<double>(x.size(), r), 16, box, Normalisation::Membrane);
  for (std::size_t i = 0; i < 16; ++i) {
    ASSERT_GE(expected[i].size(), 2u) << i;
    EXPECT_EQ(std::set<std::uint32_t>(w.neighbor.begin() + w.start[i], w.neighbor.begin() + w.start[i + 1]), expected[i]);
    EXPECT_NEAR(w.row_sum(i), 1.0, 1e-12) << i;
    EXPECT_NEAR(m.row_sum(i), touching[i] / members[i], 1e-12) << i;
  }
}

// Eqs. 21-22 by hand: a line of three cells 0 - 1 - 2.
TEST(PatterningIntensity, HandComputed) {
  ContactWeights w;
  w.start = {0, 1, 3, 4};
  w.neighbor = {1, 0, 2, 1};
  w.weight = {1.0, 0.5, 0.5, 1.0};
  const std::vector<Species> x{{0, 0, 10}, {0, 0, 20}, {0, 0, 40}};
  // bbar: 20, 25, 20 -> differences -10, -5, 20
  EXPECT_NEAR(patterning_intensity(x, w), std::sqrt(100.0 + 25.0 + 400.0), 1e-12);
  EXPECT_NEAR(neighbour_averages(x, w)[1][kComplex], 25.0, 1e-12);  // (10 + 40) / 2
}

// ---------------------------------------------------------------- scenarios

namespace {

// I(t) of scenarios/NAME.toml every `every` steps of its signal stage (signal time, intensity).
std::vector<std::pair<double, double>> intensity_series(const std::string& name, const std::vector<std::string>& set,
                                                        std::uint64_t every = 50) {
  auto sim = load(name, set);
  std::vector<std::pair<double, double>> out;
  auto record = [&](const Simulation& s) {
    if (!s.finished() && s.stage() == s.scenario().stages.size() - 1 && s.stage_step() % every == 0) {
      const Observation o = s.observe();
      out.emplace_back(value_of(o, "signal_time"), value_of(o, "intensity"));
    }
  };
  run_each_step(*sim, record);
  return out;
}

std::size_t peak_of(const std::vector<double>& v) {
  return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
}

}  // namespace

// Acceptance (Fig. 17): 19 replicas per noise level; the replica-averaged I(t) rises, peaks, drops
// to a plateau, and the peak comes earlier the larger the noise.
TEST(JuxtacrineSingle, EnsemblePeaksEarlierWithMoreNoise) {
  const std::vector<std::string> noise{"0.0001", "0.01", "0.05", "0.1", "0.5"};
  std::vector<double> peak_time;
  for (const std::string& eps : noise) {
    std::vector<double> mean;
    std::vector<double> time;
    for (int seed = 1; seed <= 19; ++seed) {
      const auto series = intensity_series("juxtacrine_single", {"system.seed=" + std::to_string(seed),
                                                                 "processes.juxtacrine.initial_noise=" + eps});
      mean.resize(series.size(), 0.0);
      time.resize(series.size());
      for (std::size_t k = 0; k < series.size(); ++k) mean[k] += series[k].second / 19.0, time[k] = series[k].first;
    }
    const std::size_t p = peak_of(mean);
    const double plateau = mean.back();
    // Over the last 500 minutes the intensity holds within 5 % of its final value.
    double lo = plateau, hi = plateau;
    for (std::size_t k = 0; k < mean.size(); ++k)
      if (time[k] >= time.back() - 500.0) lo = std::min(lo, mean[k]), hi = std::max(hi, mean[k]);
    EXPECT_GT(mean[p], 2.0 * mean.front()) << eps;        // rises (from I(5 min); 50 % noise starts high)
    EXPECT_LT(time[p], time.back() - 500.0) << eps;        // peaks well before the end
    EXPECT_LT(plateau, 0.97 * mean[p]) << eps;             // drops after the peak
    EXPECT_GT(plateau, 0.6 * mean[p]) << eps;              // to a plateau, not back to uniform
    EXPECT_LT((hi - lo) / plateau, 0.05) << eps;
    RecordProperty("peak_min_eps_" + eps, std::to_string(time[p]));
    RecordProperty("plateau_over_peak_eps_" + eps, std::to_string(plateau / mean[p]));
    std::printf("noise %s: peak %.0f min at I = %.1f, plateau %.1f (%.0f %%)\n", eps.c_str(), time[p], mean[p], plateau,
                100.0 * plateau / mean[p]);
    peak_time.push_back(time[p]);
  }
  for (std::size_t k = 1; k < peak_time.size(); ++k) EXPECT_LT(peak_time[k], peak_time[k - 1]) << noise[k];
}

// Acceptance: halving the RK4 step changes I(t) by less than 0.1 %.
TEST(JuxtacrineSingle, StepperConverges) {
  const auto coarse = intensity_series("juxtacrine_single", {"processes.juxtacrine.dt=0.1 min"});
  const auto fine = intensity_series("juxtacrine_single", {"processes.juxtacrine.dt=0.05 min"});
  ASSERT_EQ(coarse.size(), fine.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    EXPECT_DOUBLE_EQ(coarse[k].first, fine[k].first);
    worst = std::max(worst, std::abs(coarse[k].second - fine[k].second) / fine[k].second);
  }
  EXPECT_LT(worst, 1e-3);
  std::printf("halving dt: largest relative change of I(t) %.2e\n", worst);
}

// Without noise the uniform state is steady on the lattice (every row sums to 1): I stays at
// round-off for the whole run, and the geometry does not move.
TEST(JuxtacrineSingle, UniformStateStaysUniformAndNothingMoves) {
  auto sim = load("juxtacrine_single", {"processes.juxtacrine.initial_noise=0"});
  const std::vector<Vec3> start = sim->engine().elements.position;
  double worst = 0.0;
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage_step() % 500 == 0) worst = std::max(worst, value_of(s.observe(), "intensity"));
  });
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(sim->engine().elements.position, start);
  EXPECT_EQ(value_of(sim->observe(), "contact_updates"), 1.0);  // held: the weights are computed once
  for (const Cell& c : sim->engine().cells.rows) EXPECT_NEAR(c.signal[kComplex], kSteady[kComplex], 1e-9);
}

// A checkpoint mid-signaling resumes to the same species, bit for bit.
TEST(JuxtacrineSingle, CheckpointResumesExactly) {
  const std::vector<std::string> set{"stages.signal.duration=600 min"};
  auto a = load("juxtacrine_single", set);
  std::string saved;
  run_each_step(*a, [&](const Simulation& s) {
    if (s.stage_step() == 2500) saved = s.save_state();
  });
  ASSERT_FALSE(saved.empty());
  auto b = load("juxtacrine_single", set);
  b->load_state(saved);
  struct None : RunObserver {} none;
  b->run(none);
  ASSERT_EQ(a->engine().cells.size(), b->engine().cells.size());
  for (CellId c = 0; c < a->engine().cells.size(); ++c) EXPECT_EQ(a->engine().cells[c].signal, b->engine().cells[c].signal);
}

// Many-element cells (Fig. 18), shortened: 64 cells equilibrated, then held fixed. With the
// membrane-fraction weights (50 elements: contact fractions 0.98 +- 0.04) the irregular contacts
// alone, without added noise, grow into a pattern; with rows normalised to 1 (25 elements) every
// row sums to 1 and the uniform state stays uniform.
TEST(JuxtacrineMulti, IntrinsicNoiseAloneMakesAPatternOnlyWithMembraneFractions) {
  const std::vector<std::string> membrane{"cell_types.cell.elements=50", "stages.signal.duration=700 min",
                                          "processes.juxtacrine.normalisation=membrane"};
  const auto series = intensity_series("juxtacrine_multi", membrane);
  std::vector<double> I;
  for (const auto& [t, v] : series) I.push_back(v);
  const std::size_t p = peak_of(I);
  std::printf("N = 50, membrane fractions: I(5 min) = %.2f, peak %.0f at %.0f min, I(700 min) = %.0f\n", I.front(),
              I[p], series[p].first, I.back());
  EXPECT_GT(I.front(), 1e-6);       // the contacts perturb the uniform state at once
  EXPECT_GT(I[p], 10.0 * I.front());  // and the perturbation grows into a pattern
  EXPECT_GT(I[p], 300.0);

  const std::vector<std::string> contacts{"cell_types.cell.elements=25", "stages.signal.duration=300 min",
                                          "processes.juxtacrine.normalisation=contacts"};
  auto sim = load("juxtacrine_multi", contacts);
  double worst_sum = 0.0, worst_I = 0.0;
  std::size_t with_contacts = 0;
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage() != 1 || s.stage_step() % 1000 != 0) return;
    const Observation o = s.observe();
    worst_I = std::max(worst_I, value_of(o, "intensity"));
    const std::vector<double> sums = cell_column(o, "weight_sum"), touching = cell_column(o, "contacts");
    for (std::size_t c = 0; c < sums.size(); ++c)
      if (touching[c] > 0) worst_sum = std::max(worst_sum, std::abs(sums[c] - 1.0)), ++with_contacts;
  });
  EXPECT_GT(with_contacts, 0u);
  EXPECT_LT(worst_sum, 1e-12);
  EXPECT_LT(worst_I, 1e-9);
}

// The per-cell contact columns of a stage that moves the elements without signaling (here the
// equilibration) describe the current positions, not those of the first observation.
TEST(JuxtacrineMulti, ObservedWeightsFollowTheMechanicsInAStageWithoutSignaling) {
  auto sim = load("juxtacrine_multi",
                  {"cell_types.cell.elements=25", "stages.equilibrate.duration=2.0", "stages.signal.duration=1 min"});
  std::vector<double> first;
  int compared = 0;
  double worst = 0.0, changed = 0.0;
  run_each_step(*sim, [&](const Simulation& s) {
    if (s.stage() != 0 || s.stage_step() % 400 != 0) return;
    const Engine& e = s.engine();
    const double r_m = 1.5 * e.config().pairs.intra(0).r_eq;  // contact_radius of the scenario
    const ContactWeights w =
        membrane_contact_weights(e.elements, e.cells.size(), e.config().box, {r_m}, Normalisation::Membrane);
    const std::vector<double> observed = cell_column(s.observe(), "weight_sum");
    ASSERT_EQ(observed.size(), w.cells());
    if (first.empty()) first = observed;
    for (std::size_t c = 0; c < observed.size(); ++c) {
      worst = std::max(worst, std::abs(observed[c] - w.row_sum(c)));
      changed = std::max(changed, std::abs(observed[c] - first[c]));
    }
    ++compared;
  });
  EXPECT_EQ(compared, 5);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(changed, 0.01);  // the equilibration moved the elements and flagged the membrane
}

// Acceptance (Fig. 18, validation label): the held many-element tissue of juxtacrine_multi.toml
// patterns from the contacts alone at every N, in each of 4 replicas; the replica mean of I(t) has
// no distinct peak at N = 10 and a peak, then a plateau below it, at N >= 25, the peak coming earlier
// the larger N (docs/experiments/juxtacrine.md).
TEST(JuxtacrineFig18, EveryResolutionPatternsFromTheContactsAlone) {
  const std::vector<int> resolutions{10, 25, 50, 75, 100};
  std::vector<double> peak_time;
  for (const int n : resolutions) {
    std::vector<double> time, mean;
    for (int seed = 1; seed <= 4; ++seed) {
      const auto series = intensity_series(
          "juxtacrine_multi", {"cell_types.cell.elements=" + std::to_string(n), "system.seed=" + std::to_string(seed)});
      std::vector<double> I;
      for (const auto& [t, v] : series) I.push_back(v);
      const std::size_t p = peak_of(I);
      EXPECT_GT(I.front(), 1e-6) << n << " " << seed;           // the contacts perturb the uniform state
      EXPECT_GT(I[p], 10.0 * I.front()) << n << " " << seed;    // and it grows into a pattern
      EXPECT_GT(I[p], 500.0) << n << " " << seed;
      EXPECT_GT(I.back(), 0.6 * I[p]) << n << " " << seed;      // which stays
      if (mean.empty()) mean.assign(I.size(), 0.0), time.clear();
      ASSERT_EQ(I.size(), mean.size());
      for (std::size_t k = 0; k < I.size(); ++k) mean[k] += 0.25 * I[k];
      if (time.empty())
        for (const auto& [t, v] : series) time.push_back(t);
    }
    const std::size_t p = peak_of(mean);
    std::printf("N = %3d: mean I(5 min) %.1f, peak %.0f at %.0f min, I(2000 min) %.0f (%.0f %% of the peak)\n", n,
                mean.front(), mean[p], time[p], mean.back(), 100.0 * mean.back() / mean[p]);
    if (n == 10) {
      EXPECT_GT(mean.back(), 0.97 * mean[p]);  // no distinct peak
    } else {
      EXPECT_LT(time[p], 1000.0) << n;
      EXPECT_LT(mean.back(), 0.95 * mean[p]) << n;  // a peak, then a plateau below it
      peak_time.push_back(time[p]);
    }
  }
  for (std::size_t k = 1; k < peak_time.size(); ++k) EXPECT_LT(peak_time[k], peak_time[k - 1]) << resolutions[k + 1];
}
