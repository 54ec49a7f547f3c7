#include "sempp/sim/processes/juxtacrine.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"
#include "sempp/integrate/rk4.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/signaling/contacts.hpp"
#include "sempp/signaling/juxtacrine.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

namespace {

using signaling::Species;

constexpr double kInf = std::numeric_limits<double>::infinity();

signaling::JuxtacrineParams kinetics(const ProcessConfig& c) {
  signaling::JuxtacrineParams p;
  for (auto [key, field] : {std::pair{"ka", &p.ka}, {"kd", &p.kd}, {"ki", &p.ki}, {"da", &p.da}, {"df", &p.df},
                            {"C1", &p.c1}, {"C2", &p.c2}, {"m", &p.m}, {"C3", &p.c3}, {"C4", &p.c4}, {"C5", &p.c5},
                            {"n", &p.n}})
    *field = config_number(c, key);
  return p;
}

}  // namespace

JuxtacrineSettings juxtacrine_settings(const ProcessConfig& c, const Scenario& sc,
                                       const std::vector<potentials::ScaledParams>& scaled) {
  JuxtacrineSettings s;
  s.kinetics = kinetics(c);
  s.noise = config_number(c, "initial_noise");
  s.dt = config_number(c, "dt");
  s.time_scale = config_number(c, "time_scale");
  s.contact_radius = radius_per_type(sc, scaled, config_number(c, "contact_radius"), "processes.juxtacrine.contact_radius");
  s.normalisation = std::get<std::string>(c.at("normalisation")) == "membrane" ? signaling::Normalisation::Membrane
                                                                               : signaling::Normalisation::Contacts;
  const auto& x0 = std::get<std::vector<double>>(c.at("initial"));
  if (x0.size() != 3 || x0[0] < 0 || x0[1] < 0 || x0[2] < 0)
    throw InputError("processes.juxtacrine.initial: expected three amounts >= 0 [a, f, b] (molecules)");
  s.initial = {x0[0], x0[1], x0[2]};
  return s;
}

Species initial_species(const JuxtacrineSettings& s, std::uint64_t seed, std::uint64_t cell) {
  const auto u = rng::uniforms({seed, rng::Stream::Signaling, 0, cell});
  Species x;
  for (std::size_t k = 0; k < 3; ++k) x[k] = s.initial[k] * (1.0 + s.noise * (2.0 * u[k] - 1.0));
  return x;
}

namespace {

// The species of every cell evolve by Eq. 18 with <x>_i from the contact weights (Eq. 19), one RK4
// step of `dt` (signaling time) at a time. The signaling clock follows the mechanics clock:
// tau = tau_stage + time_scale (t - t_stage), converted to minutes once (signaling::kSecondsPerMinute).
class Juxtacrine final : public Process {
 public:
  Juxtacrine(const ProcessConfig& c, ProcessContext& sim)
      : s_(juxtacrine_settings(c, sim.scenario(), sim.scaled())) {}

  void begin_stage(ProcessContext& sim) override {
    Engine& e = sim.engine();
    if (const auto bad = signaling::cells_without_membrane(e.elements, e.cells.size()); !bad.empty())
      throw InputError("processes.juxtacrine: cell " + std::to_string(bad.front()) +
                       " has several elements and none flagged membrane; run the membrane process in this stage "
                       "or an earlier one");
    stage_time_ = e.time();
    stage_steps_ = steps_;
    weights_valid_ = false;
    if (initialized_) return;
    for (CellId c = 0; c < e.cells.size(); ++c) e.cells[c].signal = initial_species(s_, sim.scenario().system.seed, c);
    initialized_ = true;
  }

  void step(ProcessContext& sim) override {
    Engine& e = sim.engine();
    const double elapsed = s_.time_scale * (e.time() - stage_time_);
    const auto due = stage_steps_ + static_cast<std::uint64_t>(std::floor(elapsed / s_.dt + 1e-9));
    if (due <= steps_) return;
    const signaling::ContactWeights& w = weights(sim);
    std::vector<Species> x(e.cells.size());
    std::vector<bool> alive(e.cells.size());
    for (CellId c = 0; c < e.cells.size(); ++c) x[c] = e.cells.rows[c].signal, alive[c] = e.cells.rows[c].alive;
    const double h = s_.dt / signaling::kSecondsPerMinute;  // minutes
    signaling::advance_signals(x, alive, w, s_.kinetics, h, due - steps_, work_);
    steps_ = due;
    for (CellId c = 0; c < e.cells.size(); ++c) e.cells.rows[c].signal = x[c];
  }

  std::string save() const override {
    ByteWriter w;
    w.put(initialized_), w.put(steps_), w.put(stage_steps_), w.put(stage_time_);
    return std::move(w.bytes());
  }
  void load(std::string_view in) override {
    ByteReader r(in, "juxtacrine state");
    initialized_ = r.get<bool>();
    steps_ = r.get<std::uint64_t>(), stage_steps_ = r.get<std::uint64_t>();
    stage_time_ = r.get<double>();
    weights_valid_ = false;
  }

  void observe(const ProcessContext& sim, Observation& o) const override {
    const Engine& e = sim.engine();
    const signaling::ContactWeights& w = weights(sim);
    std::vector<Species> x(e.cells.size());
    Species mean{};
    double alive = 0.0;
    for (CellId c = 0; c < e.cells.size(); ++c) {
      x[c] = e.cells[c].signal;
      if (!e.cells[c].alive) continue;
      for (std::size_t k = 0; k < 3; ++k) mean[k] += x[c][k];
      alive += 1.0;
    }
    o.add_system("signal_time", static_cast<double>(steps_) * s_.dt / signaling::kSecondsPerMinute);
    o.add_system("intensity", signaling::patterning_intensity(x, w));
    o.add_system("mean_a", alive > 0 ? mean[0] / alive : 0.0);
    o.add_system("mean_f", alive > 0 ? mean[1] / alive : 0.0);
    o.add_system("mean_b", alive > 0 ? mean[2] / alive : 0.0);
    o.add_system("contact_updates", static_cast<double>(weight_updates_));  // weight recomputations so far
    o.add_cell_column("a", [&](CellId c) { return x[c][0]; });
    o.add_cell_column("f", [&](CellId c) { return x[c][1]; });
    o.add_cell_column("b", [&](CellId c) { return x[c][2]; });
    o.add_cell_column("contacts", [&](CellId c) { return static_cast<double>(w.neighbors_of(c)); });
    o.add_cell_column("weight_sum", [&](CellId c) { return w.row_sum(c); });
  }

 private:
  // The contact weights for the current positions, recomputed only after the mechanics moved or
  // the elements changed (also in stages without this process, for the observed columns).
  const signaling::ContactWeights& weights(const ProcessContext& sim) const {
    const Engine& e = sim.engine();
    const std::uint64_t signature = e.elements.next_id() ^ (e.elements.live() << 32) ^ (e.cells.size() << 48);
    if (!weights_valid_ || signature != signature_ || e.moving_steps() != moving_steps_) {
      weights_ = signaling::membrane_contact_weights(e.elements, e.cells.size(), e.config().box, s_.contact_radius, s_.normalisation);
      weights_valid_ = true;
      signature_ = signature;
      moving_steps_ = e.moving_steps();
      ++weight_updates_;
    }
    return weights_;
  }

  JuxtacrineSettings s_;
  bool initialized_ = false;
  std::uint64_t steps_ = 0;        // RK4 steps taken in the run
  std::uint64_t stage_steps_ = 0;  // ... when the current stage began
  double stage_time_ = 0.0;        // mechanics time when the current stage began (s)
  mutable std::uint64_t signature_ = 0;     // of the elements and cells the weights are for
  mutable std::uint64_t moving_steps_ = 0;  // Engine::moving_steps() when they were computed
  mutable signaling::ContactWeights weights_;
  mutable bool weights_valid_ = false;
  mutable std::uint64_t weight_updates_ = 0;  // since the run (or its resume) began
  Rk4Workspace work_;
};

}  // namespace

ProcessInfo juxtacrine_process_info() {
  const signaling::JuxtacrineParams p;
  ProcessInfo info;
  info.name = "juxtacrine";
  info.doc = "Juxtacrine signaling (Sec. 4.4, Eqs. 18-24): ligand a, receptor f and complex b per cell (molecules), "
             "Eq. 18 with the Hill feedback of Eq. 20 integrated by RK4 in minutes; <x>_i from the contacts of "
             "membrane elements within r_m (Eqs. 23-24, rows normalised to 1; a one-element cell's element is its "
             "membrane). Defaults: the reconstructed parameter set of docs/model.md. Observables: intensity "
             "(Eqs. 21-22), signal_time (min), mean_a/f/b, contact_updates; per cell a, f, b, contacts, weight_sum.";
  auto rate = [](std::string name, std::string unit, double def, std::string doc) {
    return number_key(std::move(name), std::move(unit), def, 0.0, kInf, std::move(doc), false);
  };
  KeySpec initial = key_spec("initial", ValueKind::Numbers, "molecules",
                             "[a, f, b] every cell starts from (the paper's homogeneous steady state)");
  initial.default_value = std::vector<double>{477.5, 1924.9, 198.7};
  KeySpec normalisation = key_spec("normalisation", ValueKind::String, "",
                                   "contact weights of a cell: contacts = rows sum to 1 (divided by the cell's membrane "
                                   "elements in contact); membrane = rows sum to the fraction of its membrane in "
                                   "contact (divided by all its membrane elements; docs/model.md)");
  normalisation.choices = {"contacts", "membrane"};
  normalisation.default_value = std::string("contacts");
  info.keys = {
      rate("ka", "1/(molecule min)", p.ka, "k_a, binding rate"),
      rate("kd", "1/min", p.kd, "k_d, dissociation rate"),
      rate("ki", "1/min", p.ki, "k_i, internalisation rate"),
      rate("da", "1/min", p.da, "d_a, ligand decay rate"),
      rate("df", "1/min", p.df, "d_f, receptor decay rate"),
      rate("C1", "molecules/min", p.c1, "P_a amplitude (Eq. 20, standard Hill form: C1 b^m / (C2^m + b^m))"),
      rate("C2", "molecules", p.c2, "P_a half-saturation"),
      rate("m", "", p.m, "P_a Hill exponent"),
      rate("C3", "molecules/min", p.c3, "P_f basal production"),
      rate("C4", "molecules/min", p.c4, "P_f amplitude (C3 + C4 b^n / (C5^n + b^n))"),
      rate("C5", "molecules", p.c5, "P_f half-saturation"),
      rate("n", "", p.n, "P_f Hill exponent"),
      initial,
      number_key("initial_noise", "", 0.0, 0.0, kInf,
                 "eps: each of a, f, b of every cell starts at x (1 + eps U(-1, 1)), drawn independently", false),
      number_key("dt", "s", 6.0, 0.0, kInf, "RK4 step, in signaling time (default 0.1 min)"),
      number_key("time_scale", "", 1.0, 0.0, kInf,
                 "signaling time per mechanics time: 1 = one clock; > 1 lets a short mechanics run drive a long "
                 "signaling run (contact weights fluctuating with the mechanics)"),
      number_key("contact_radius", "r_eq", 1.5, 0.0, kInf, "r_m, membrane elements of two cells within it are in contact (Eq. 23)"),
      normalisation,
  };
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Juxtacrine>(c, sim);
  };
  return info;
}

}  // namespace sempp
