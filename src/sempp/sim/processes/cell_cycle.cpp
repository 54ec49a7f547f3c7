#include "sempp/sim/processes/cell_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "sempp/cell/anatomy.hpp"
#include "sempp/cell/cycle.hpp"
#include "sempp/cell/growth.hpp"
#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

namespace {

using cell::PhaseAction;

PhaseAction action_of(const std::string& name) {
  if (name == "grow") return PhaseAction::Grow;
  if (name == "mitosis") return PhaseAction::Mitosis;
  if (name == "cytokinesis") return PhaseAction::Cytokinesis;
  return PhaseAction::Rest;
}

// The cycle of [processes.cell_cycle]: parallel lists phases / actions / mean / sd / next.
cell::CycleModel cell_cycle_model(const ProcessConfig& c) {
  const std::string where = "processes.cell_cycle";
  const auto& names = std::get<std::vector<std::string>>(c.at("phases"));
  const auto& actions = std::get<std::vector<std::string>>(c.at("actions"));
  const auto& mean = std::get<std::vector<double>>(c.at("mean"));
  const auto& sd = std::get<std::vector<double>>(c.at("sd"));
  const auto& next = std::get<std::vector<std::string>>(c.at("next"));
  const std::size_t n = names.size();
  for (const auto& [key, size] : {std::pair{"actions", actions.size()}, {"mean", mean.size()}, {"sd", sd.size()},
                                  {"next", next.size()}})
    if (size != n)
      throw InputError(where + "." + key + ": " + std::to_string(size) + " entries, one per phase (" +
                       std::to_string(n) + ") expected");
  auto index = [&](const std::string& name, const std::string& key) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError(where + "." + key + ": \"" + name + "\" is not one of the phases");
    return static_cast<int>(it - names.begin());
  };
  cell::CycleModel m;
  for (std::size_t k = 0; k < n; ++k)
    m.phases.push_back({names[k], action_of(actions[k]), mean[k], sd[k], index(next[k], "next")});
  m.start = index(std::get<std::string>(c.at("start")), "start");
  cell::validate(m, where);
  return m;
}

}  // namespace

CycleSettings cell_cycle_settings(const ProcessConfig& c) {
  CycleSettings s;
  s.model = cell_cycle_model(c);
  if (s.model.phases.size() > 127) throw InputError("processes.cell_cycle.phases: at most 127 phases");
  s.swelling = config_number(c, "swelling");
  s.growth_centre_fraction = config_number(c, "growth_centre_fraction");
  s.spindle_force = config_number(c, "spindle_force");
  s.centering_force = config_number(c, "centering_force");
  s.min_daughter_fraction = config_number(c, "min_daughter_fraction");
  s.to_type = std::get<std::string>(c.at("growth_target")) == "type";
  return s;
}

namespace {

class CellCycle final : public Process {
 public:
  CellCycle(const ProcessConfig& c, ProcessContext& sim)
      : settings_(cell_cycle_settings(c)), model_(settings_.model), types_(acting_types(c, sim.scenario(), "cell_cycle")) {}

  // Mitosis splits the nucleus: each cycling cell needs one by the time the cycle starts, from
  // the nucleus process in that stage or an earlier one, or from the initial state.
  void check_start(const ProcessContext& sim) const override {
    if (std::none_of(model_.phases.begin(), model_.phases.end(), [](const cell::CyclePhase& p) { return p.action == PhaseAction::Mitosis; }))
      return;
    for (const StageDef& st : sim.scenario().stages) {
      const auto has = [&](const char* name) { return std::find(st.processes.begin(), st.processes.end(), name) != st.processes.end(); };
      if (has("nucleus")) return;
      if (!has("cell_cycle")) continue;
      const Engine& e = sim.engine();
      for (CellId c = 0; c < e.cells.size(); ++c)
        if (e.cells[c].alive && types_[e.cells[c].type] && nucleus_of(e.elements, c) == kNoSlot)
          throw InputError("stages." + st.name + ".processes: \"cell_cycle\" divides nuclei, and cell " + std::to_string(c) +
                           " (type " + sim.scenario().types[e.cells[c].type].name +
                           ") has none when the stage starts: run the nucleus process in this stage or an earlier one");
      return;
    }
  }

  void begin_stage(ProcessContext& sim) override {
    Engine& e = sim.engine();
    if (reference_.empty()) {  // SCEs per cell of each type when the cycle begins (the first cell's)
      reference_.assign(sim.scenario().types.size(), 0);
      const auto sce = sce_members(e.elements, [&] {
        std::vector<CellId> all(e.cells.size());
        std::iota(all.begin(), all.end(), CellId{0});
        return all;
      }(), false);
      for (CellId c = static_cast<CellId>(e.cells.size()); c-- > 0;)
        if (e.cells[c].alive) reference_[e.cells[c].type] = static_cast<std::uint32_t>(sce.at(c).size());
    }
    for (CellId c = 0; c < e.cells.size(); ++c)
      if (e.cells[c].alive && types_[e.cells[c].type] && !timers_.count(c)) {
        timers_[c].cycle.born = e.time();
        enter_next_phase(sim, c);
      }
  }

  void step(ProcessContext& sim) override {
    Engine& e = sim.engine();
    const double t = e.time();
    std::vector<CellId> growing, ending;
    for (const auto& [c, tr] : timers_) {
      if (!e.cells[c].alive) continue;
      if (cell::due(cell::next_copy(model_, tr.cycle), t)) growing.push_back(c);
      if (cell::due(cell::phase_end(tr.cycle), t)) ending.push_back(c);
    }
    if (!growing.empty()) grow(sim, growing);
    for (CellId c : ending) enter_next_phase(sim, c);
    drive_nuclei(sim);
  }

  std::string save() const override {
    ByteWriter w;
    w.put_vector(reference_);
    w.put(divisions_), w.put(static_cast<std::uint64_t>(timers_.size()));
    for (const auto& [c, tr] : timers_) w.put(c), put_timer(w, tr);
    return std::move(w.bytes());
  }
  void load(std::string_view in) override {
    ByteReader r(in, "cell_cycle state");
    r.get_vector(reference_);
    divisions_ = r.get<std::uint64_t>();
    timers_.clear();
    for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
      const auto c = r.get<CellId>();
      timers_[c] = get_timer(r);
    }
  }

  void observe(const ProcessContext& sim, Observation& o) const override {
    const Engine& e = sim.engine();
    const ElementStore& s = e.elements;
    std::vector<std::uint32_t> sce(e.cells.size(), 0);
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.kind[i] == ElementKind::Sce) ++sce[s.cell[i]];
    std::vector<double> in_phase(model_.phases.size(), 0.0);
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0, sum = 0.0, volume = 0.0;
    const int dim = e.config().box.dim;
    for (const auto& [c, tr] : timers_) {
      if (!e.cells[c].alive) continue;
      in_phase[tr.cycle.phase] += 1.0;
      const double n = sce[c];
      lo = std::min(lo, n), hi = std::max(hi, n), sum += n;
      // Eq. 6: N elements of spacing r_eq fill the cell at packing density p_d.
      const double r_eq = sim.scaled()[e.cells[c].type].r_eq;
      const double element = (dim == 3 ? std::numbers::pi / 6.0 * r_eq * r_eq * r_eq : std::numbers::pi / 4.0 * r_eq * r_eq) /
                             potentials::packing_density(dim);
      volume += n * element;
    }
    const double cells = std::accumulate(in_phase.begin(), in_phase.end(), 0.0);
    for (std::size_t k = 0; k < model_.phases.size(); ++k) o.add_system("phase_" + model_.phases[k].name, in_phase[k]);
    o.add_system("divisions", static_cast<double>(divisions_));
    o.add_system("sce_per_cell_min", cells > 0 ? lo : 0.0);
    o.add_system("sce_per_cell_mean", cells > 0 ? sum / cells : 0.0);
    o.add_system("sce_per_cell_max", hi);
    o.add_system(dim == 3 ? "mean_cell_volume" : "mean_cell_area", cells > 0 ? volume / cells : 0.0);
    auto timer = [&](CellId c) -> const Timer* {
      const auto it = timers_.find(c);
      return it == timers_.end() ? nullptr : &it->second;
    };
    o.add_cell_column("phase", [&](CellId c) { return timer(c) ? static_cast<double>(timer(c)->cycle.phase) : -1.0; });
    o.add_cell_column("generation",
                      [&](CellId c) { return timer(c) ? static_cast<double>(timer(c)->cycle.generation) : 0.0; });
    o.add_cell_column("born", [&](CellId c) { return timer(c) ? timer(c)->cycle.born : 0.0; });
    o.add_cell_column("division_axis_x", [&](CellId c) { return timer(c) ? timer(c)->axis.x : 0.0; });
    o.add_cell_column("division_axis_y", [&](CellId c) { return timer(c) ? timer(c)->axis.y : 0.0; });
    if (dim == 3) o.add_cell_column("division_axis_z", [&](CellId c) { return timer(c) ? timer(c)->axis.z : 0.0; });
  }

 private:
  struct Timer {
    cell::CycleTimer cycle;
    CellId daughter = 0;  // cytokinesis: the cell split off
    Vec3 axis{};          // unit vector from the mother's nucleus to the daughter's
  };

  // A timer in a checkpoint: its fields in a fixed order (that of the raw 120-byte struct earlier
  // versions wrote, padding as zeros, so their checkpoints still resume).
  static void put_timer(ByteWriter& w, const Timer& tr) {
    const cell::CycleTimer& t = tr.cycle;
    w.put(t.phase), w.put(t.entries), w.put(t.start), w.put(t.duration), w.put(t.insertions), w.put(t.grown);
    w.put(t.first_nucleus), w.put(t.second_nucleus), w.put(t.spindle_axis), w.put(tr.daughter), w.put(std::uint32_t{0});
    w.put(t.born), w.put(t.generation), w.put(std::uint32_t{0}), w.put(tr.axis);
  }
  static Timer get_timer(ByteReader& r) {
    Timer tr;
    cell::CycleTimer& t = tr.cycle;
    t.phase = r.get<std::int32_t>(), t.entries = r.get<std::uint32_t>();
    t.start = r.get<double>(), t.duration = r.get<double>();
    t.insertions = r.get<std::uint32_t>(), t.grown = r.get<std::uint32_t>();
    t.first_nucleus = r.get<ElementId>(), t.second_nucleus = r.get<ElementId>();
    t.spindle_axis = r.get<Vec3>();
    tr.daughter = r.get<CellId>();
    r.get<std::uint32_t>();
    t.born = r.get<double>(), t.generation = r.get<std::uint32_t>();
    r.get<std::uint32_t>();
    tr.axis = r.get<Vec3>();
    return tr;
  }

  void enter_next_phase(ProcessContext& sim, CellId c) {
    Engine& e = sim.engine();
    Timer& tr = timers_[c];
    const cell::PhaseEntry entry = cell::enter_next_phase(model_, tr.cycle, e.time(), sim.scenario().system.seed, c);
    for (const ElementId pole : entry.released)  // the spindle is gone
      if (pole != 0)
        for (Slot i = 0; i < e.elements.slots(); ++i)
          if (e.elements.id[i] == pole) e.set_external_force(i, Vec3{});
    e.cells[c].phase = static_cast<std::int8_t>(tr.cycle.phase);
    switch (entry.action) {
      case PhaseAction::Rest: break;
      case PhaseAction::Grow:
        cell::start_growth(tr.cycle, static_cast<std::uint32_t>(sce_members(e.elements, {c}, false).at(c).size()),
                           reference_[e.cells[c].type], settings_.to_type);
        break;
      case PhaseAction::Mitosis: begin_mitosis(sim, c, tr.cycle); break;
      case PhaseAction::Cytokinesis: divide(sim, c, tr); break;
    }
  }

  // I: one random SCE (among the growth_centre_fraction nearest the nucleus, or the centroid
  // without one) duplicated at its position every T_I / n, phi ramped over T_p = T_I / n, n times:
  // n = N0, the SCEs at the start of I (growth_target = double), or up to the type's target.
  void grow(ProcessContext& sim, const std::vector<CellId>& due) {
    Engine& e = sim.engine();
    const ElementStore& s = e.elements;
    const auto members = sce_members(s, due, false);
    const auto shapes = settings_.growth_centre_fraction < 1.0 ? cell::fit_shapes(s, e.cells.size(), e.config().box)
                                               : std::vector<cell::Shape>{};
    for (CellId c : due) {
      Timer& tr = timers_.at(c);
      std::vector<Slot> pool;
      for (Slot i : members.at(c))
        if (s.phi_state[i] != PhiState::Depolymerizing) pool.push_back(i);
      if (pool.empty()) continue;
      if (settings_.growth_centre_fraction < 1.0) {
        const Slot nucleus = nucleus_of(s, c);
        const Vec3 centre = nucleus != kNoSlot ? s.position[nucleus] : shapes[c].centroid;
        const auto keep = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(settings_.growth_centre_fraction * static_cast<double>(pool.size()))));
        auto d2 = [&](Slot i) { return norm2(e.config().box.minimum_image(s.position[i] - centre)); };
        std::nth_element(pool.begin(), pool.begin() + (keep - 1), pool.end(),
                         [&](Slot a, Slot b) { return d2(a) < d2(b) || (d2(a) == d2(b) && s.id[a] < s.id[b]); });
        pool.resize(keep);
        std::sort(pool.begin(), pool.end(), [&](Slot a, Slot b) { return s.id[a] < s.id[b]; });
      }
      e.insert_copy(pool[cell::growth_pick(sim.scenario().system.seed, e.step_index(), c, pool.size())],
                    cell::copy_interval(tr.cycle));
      ++tr.cycle.grown;
    }
  }

  // Forces on the nuclei of cycling cells, refreshed every 0.05 s (they hold until set again):
  //  - M1 and M2: the two nuclei are the poles of the mitotic spindle (Sec. 4.3), held at
  //    y_c -+ (L/2) u, L = R_a + R_b (touching), about the centroid y_c of the dividing cell's
  //    SCEs along the poles' axis u: a spring on each pole, F_k = f_s (u0/r_eq) phi (target_k - y_k) / L;
  //  - other phases: the nucleus is held at the centroid, F = f_c (u0/r_eq) (y_c - y_n) / R_nuc
  //    (microtubules centre the nucleus; without it the shifted law lets a nucleus drift to the
  //    cell's surface, docs/experiments/proliferation.md).
  // The sum of a cell's nucleus forces is taken back evenly from its SCEs (from both daughters'
  // during M2), so these forces are internal: the cell's centroid is kept.
  void drive_nuclei(ProcessContext& sim) {
    if (!sim.due_now(cell::kDriveInterval)) return;
    Engine& e = sim.engine();
    ElementStore& s = e.elements;
    const Box& box = e.config().box;
    const std::size_t nc = e.cells.size();
    // Bodies: a cell, or a dividing pair (the daughter's SCEs counted with the mother's).
    std::vector<CellId> body(nc);
    std::iota(body.begin(), body.end(), CellId{0});
    for (const auto& [c, tr] : timers_)
      if (tr.cycle.second_nucleus != 0 && model_.phases[tr.cycle.phase].action == PhaseAction::Cytokinesis)
        body[tr.daughter] = c;
    std::vector<Vec3> sum(nc), anchor(nc);
    std::vector<std::uint32_t> count(nc, 0);
    std::vector<Slot> nucleus(nc, kNoSlot);
    std::map<ElementId, Slot> poles;
    for (Slot i = 0; i < s.slots(); ++i) {
      if (!s.alive(i)) continue;
      const CellId b = body[s.cell[i]];
      if (s.kind[i] == ElementKind::Nucleus) {
        nucleus[s.cell[i]] = i;
        poles[s.id[i]] = i;
        continue;
      }
      if (count[b] == 0) anchor[b] = s.position[i];
      sum[b] += box.minimum_image(s.position[i] - anchor[b]);
      ++count[b];
    }
    std::vector<Vec3> total(nc);  // force on the body's nuclei, to be taken back from its SCEs
    for (const auto& [c, tr] : timers_) {
      if (!e.cells[c].alive || count[c] == 0 || nucleus[c] == kNoSlot) continue;
      const Vec3 centroid = anchor[c] + (1.0 / count[c]) * sum[c];
      const potentials::ScaledParams& p = sim.scaled()[e.cells[c].type];
      if (cell::spindle_drives(model_, tr.cycle)) {
        const auto a = poles.find(tr.cycle.first_nucleus), b = poles.find(tr.cycle.second_nucleus);
        if (a == poles.end() || b == poles.end()) continue;
        const Slot na = a->second, nb = b->second;
        const auto [fa, fb] = cell::spindle_forces(box, centroid, {s.position[na], s.radius[na], s.phi[na]},
                                                   {s.position[nb], s.radius[nb], s.phi[nb]}, tr.cycle.spindle_axis,
                                                   settings_.spindle_force, p.u0, p.r_eq);
        e.set_external_force(na, fa), e.set_external_force(nb, fb);
        total[c] += fa + fb;
      } else if (settings_.centering_force > 0.0 && body[c] == c) {
        const Slot n = nucleus[c];
        const Vec3 f = cell::centering_force(box, centroid, s.position[n], s.radius[n], settings_.centering_force, p.u0,
                                             p.r_eq);
        e.set_external_force(n, f);
        total[c] += f;
      }
    }
    for (Slot i = 0; i < s.slots(); ++i) {
      if (!s.alive(i) || s.kind[i] != ElementKind::Sce) continue;
      const CellId b = body[s.cell[i]];
      if (timers_.count(b)) e.set_external_force(i, (-1.0 / count[b]) * total[b]);
    }
  }

  static Slot nucleus_of(const ElementStore& s, CellId c, ElementId not_this = std::numeric_limits<ElementId>::max()) {
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.cell[i] == c && s.kind[i] == ElementKind::Nucleus && s.id[i] != not_this) return i;
    return kNoSlot;
  }

  // M1: the nucleus drops to phi = 0 and a second one is inserted at its position; both ramp to
  // 1 over T_M1 and push apart; the SCEs swell to phi_s over T_M1.
  void begin_mitosis(ProcessContext& sim, CellId c, cell::CycleTimer& tr) {
    Engine& e = sim.engine();
    const Slot n = nucleus_of(e.elements, c);
    if (n == kNoSlot)
      throw InputError("processes.cell_cycle: cell " + std::to_string(c) +
                       " enters mitosis without a nucleus; run the nucleus process in an earlier stage");
    ElementInit copy;
    copy.position = e.elements.position[n];
    copy.cell = c;
    copy.kind = ElementKind::Nucleus;
    copy.radius = e.elements.radius[n];
    copy.drag = e.elements.drag[n];
    copy.phi = 0.0;
    e.elements.phi[n] = 0.0;
    e.elements.start_ramp(n, PhaseRamp, 1.0, e.time(), tr.duration);
    const Slot m = e.add_element(copy);
    e.elements.start_ramp(m, PhaseRamp, 1.0, e.time(), tr.duration);
    tr.first_nucleus = e.elements.id[n], tr.second_nucleus = e.elements.id[m];
    const cell::Shape shape = cell::fit_shapes(e.elements, e.cells.size(), e.config().box)[c];
    tr.spindle_axis = cell::spindle_axis(shape, e.config().box.dim, sim.scenario().system.seed, tr, c);
    ramp_sces(e, c, settings_.swelling, tr.duration);
  }

  // M2: every SCE goes with its nearer nucleus, pieces of a side cut off from the rest of it going
  // to the other side; where that leaves a daughter fewer than min_daughter_fraction of the SCEs
  // (a bent cell in a crowd), the split is made along the cell instead (cell::split_mother). The
  // second nucleus's side becomes the daughter. Elements are linked within 1.5 r_eq, times the pair
  // factor phi_s^2 of the swollen cell.
  void divide(ProcessContext& sim, CellId c, Timer& tr) {
    Engine& e = sim.engine();
    ElementStore& s = e.elements;
    const Box& box = e.config().box;
    Slot b = kNoSlot;
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.id[i] == tr.cycle.second_nucleus) b = i;
    const Slot a = nucleus_of(s, c, tr.cycle.second_nucleus);
    if (a == kNoSlot || b == kNoSlot) throw RuntimeError("cell_cycle: cell " + std::to_string(c) + " lost a nucleus in mitosis");
    const CellId d = e.cells.add(cell::daughter_of(e.cells[c]));
    const std::vector<Slot> sces = sce_members(s, {c}, false).at(c);
    std::vector<Vec3> to_a, to_b;
    for (Slot i : sces) {
      to_a.push_back(box.minimum_image(s.position[i] - s.position[a]));
      to_b.push_back(box.minimum_image(s.position[i] - s.position[b]));
    }
    const double link = cell::division_link(settings_.swelling, sim.scaled()[e.cells[c].type].r_eq);
    const auto side = cell::split_mother(to_a, to_b, link, settings_.min_daughter_fraction);
    e.move_to_cell(b, d);
    for (std::size_t k = 0; k < sces.size(); ++k)
      if (side[k]) e.move_to_cell(sces[k], d);
    const Vec3 ab = box.minimum_image(s.position[b] - s.position[a]);
    ++divisions_;
    tr.axis = norm(ab) > 0 ? (1.0 / norm(ab)) * ab : Vec3{};
    tr.daughter = d;
    timers_[d] = Timer{cell::divide(tr.cycle, e.time()), d, tr.axis};
    ramp_sces(e, c, 1.0, tr.cycle.duration);
    ramp_sces(e, d, 1.0, tr.cycle.duration);
  }

  // Ramps phi of the cell's SCEs (not those being removed) to `to` over `duration`.
  static void ramp_sces(Engine& e, CellId c, double to, double duration) {
    const auto members = sce_members(e.elements, {c}, false);
    for (Slot i : members.at(c))
      if (e.elements.phi_state[i] != PhiState::Depolymerizing) e.elements.start_ramp(i, PhaseRamp, to, e.time(), duration);
  }

  static constexpr PhiState PhaseRamp = PhiState::Polymerizing;  // F_p1 (swelling, nucleus growth)

  const CycleSettings settings_;
  const cell::CycleModel& model_;
  std::vector<bool> types_;
  std::vector<std::uint32_t> reference_;  // growth_target = type: SCEs per cell of each type at the cycle's start
  std::map<CellId, Timer> timers_;
  std::uint64_t divisions_ = 0;
};

}  // namespace

ProcessInfo cell_cycle_process_info() {
  ProcessInfo info;
  info.name = "cell_cycle";
  info.doc = "Proliferation (Sec. 4.3, Fig. 15): each cell of the listed types runs the cycle given as data "
             "(default G0 -> I -> M1 -> M2 -> G0), each phase lasting a time drawn from N(mean, sd^2) truncated to "
             "> 0 per cell and phase. grow (I) duplicates random SCEs every T_I/N0 until the count doubles; "
             "mitosis (M1) replaces the nucleus by two ramping up and swells the SCEs to phi_s; cytokinesis (M2) "
             "splits the cell by nearest nucleus (the daughter gets a new id; along the cell where that leaves a "
             "daughter under min_daughter_fraction of the SCEs) and reverts the swelling. Needs a "
             "nucleus in every cycling cell (the nucleus process, in an earlier stage).";
  auto strings = [](std::string name, std::vector<std::string> def, std::string doc, std::vector<std::string> choices = {}) {
    KeySpec k = key_spec(std::move(name), ValueKind::Strings, "", std::move(doc));
    k.default_value = std::move(def);
    k.choices = std::move(choices);
    return k;
  };
  auto numbers = [](std::string name, std::vector<double> def, std::string doc) {
    KeySpec k = key_spec(std::move(name), ValueKind::Numbers, "s", std::move(doc));
    k.default_value = std::move(def);
    return k;
  };
  KeySpec start = key_spec("start", ValueKind::String, "", "the phase a cell is in when the cycle begins");
  start.default_value = std::string("G0");
  KeySpec swelling = key_spec("swelling", ValueKind::Number, "", "phi_s, SCE phi reached over mitosis (> 1 swells)");
  swelling.default_value = 1.1, swelling.min = 0.0, swelling.min_exclusive = true;
  KeySpec centre = key_spec("growth_centre_fraction", ValueKind::Number, "",
                            "grow: duplicate only among this fraction of the SCEs nearest the nucleus (the centroid without one)");
  centre.default_value = 1.0, centre.min = 0.0, centre.min_exclusive = true, centre.max = 1.0;
  KeySpec types = key_spec("types", ValueKind::Strings, "", "cell types that proliferate (default: all)");
  KeySpec spindle = key_spec("spindle_force", ValueKind::Number, "u0/r_eq",
                             "f_s, M1 and M2: the mitotic spindle holds the nuclei R_a + R_b apart about the cell centroid, a spring of f_s phi u0/r_eq per R_a + R_b (docs/model.md); 0: none");
  spindle.default_value = 100.0, spindle.min = 0.0;
  KeySpec centering = key_spec("centering_force", ValueKind::Number, "u0/r_eq",
                               "f_c, outside M1 and M2: a spring of f_c u0/r_eq per R_nuc holds the nucleus at the "
                               "cell centroid (docs/model.md); 0: none");
  centering.default_value = 100.0, centering.min = 0.0;
  KeySpec min_daughter = key_spec("min_daughter_fraction", ValueKind::Number, "",
                                  "cytokinesis: where nearest nucleus leaves a daughter less than this fraction of the "
                                  "mother's SCEs, the mother is split along the cell, each daughter getting at least "
                                  "that (docs/model.md); 0: the paper's nearest nucleus alone");
  min_daughter.default_value = 0.4, min_daughter.min = 0.0, min_daughter.max = 0.5;
  KeySpec target = key_spec("growth_target", ValueKind::String, "",
                            "grow: double = until the SCE count has doubled (the paper); type = until twice the SCEs "
                            "the type's cells began the cycle with (size regulation)");
  target.choices = {"double", "type"};
  target.default_value = std::string("double");
  info.keys = {strings("phases", {"G0", "I", "M1", "M2"}, "phase names, in cycle order"),
               strings("actions", {"rest", "grow", "mitosis", "cytokinesis"}, "what each phase does",
                       {"rest", "grow", "mitosis", "cytokinesis"}),
               numbers("mean", {40.0, 60.0, 20.0, 10.0}, "mean duration of each phase"),
               numbers("sd", {8.0, 6.0, 2.0, 1.0}, "standard deviation of each phase's duration"),
               strings("next", {"I", "M1", "M2", "G0"}, "the phase that follows each phase"),
               start, swelling, centre, target, spindle, centering, min_daughter, types};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<CellCycle>(c, sim);
  };
  return info;
}

}  // namespace sempp
