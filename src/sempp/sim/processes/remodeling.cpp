#include "sempp/sim/processes/remodeling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "sempp/cell/anatomy.hpp"
#include "sempp/cell/remodeling.hpp"
#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

KeySpec types_key(std::string doc) {
  KeySpec k = key_spec("types", ValueKind::Strings, "", std::move(doc));
  return k;
}

KeySpec choice_key(std::string name, std::vector<std::string> choices, std::string doc) {  // optional, no default
  KeySpec k = key_spec(std::move(name), ValueKind::String, "", std::move(doc));
  k.choices = std::move(choices);
  return k;
}

// Event k (k = 1, 2, ...) of a cell falls at start + k interval.
struct EventClock {
  double start = 0.0;
  bool started = false;
  void begin(double t) {
    if (!started) start = t, started = true;
  }
  bool due(double t, std::uint32_t events_done, double interval) const {
    return started && t >= start + (events_done + 1) * interval - 1e-9 * interval;
  }
  void save(ByteWriter& w) const { w.put(start), w.put(started); }
  void load(ByteReader& r) { start = r.get<double>(), started = r.get<bool>(); }
};

// Coupled polymerization / depolymerization: a copy of `front` at its position (phi 0 -> 1, F_p1)
// and the removal of `rear` (phi 1 -> 0, F_p2), both over the same ramp, so the sum of phi and,
// once the ramps end, the element count are unchanged.
void coupled_event(Engine& e, Slot front, Slot rear, double ramp) {
  e.begin_removal(rear, ramp);
  e.insert_copy(front, ramp);
}

}  // namespace

MigrationSettings migration_settings(const ProcessConfig& c, const Scenario& sc) {
  MigrationSettings s;
  s.ramp = config_number(c, "ramp");
  s.interval = config_optional(c, "interval").value_or(s.ramp);
  s.pi_p = config_number(c, "pi_p"), s.pi_dp = config_number(c, "pi_dp");
  s.types = acting_types(c, sc, "migration");
  require(s.interval > 0.0, "processes.migration.interval", "> 0 s", s.interval);
  return s;
}

namespace {

// ---------------------------------------------------------------- migration

class Migration final : public Process {
 public:
  Migration(const ProcessConfig& c, ProcessContext& sim) : s_(migration_settings(c, sim.scenario())) {
    require_companion(sim.scenario(), "migration", "polarity");
  }

  void begin_stage(ProcessContext& sim) override {
    Engine& e = sim.engine();
    if (clock_.started) return;
    clock_.begin(e.time());
    const auto shapes = cell::fit_shapes(e.elements, e.cells.size(), e.config().box);
    for (CellId c = 0; c < e.cells.size(); ++c)
      if (e.cells[c].alive && s_.types[e.cells[c].type] && shapes[c].elements > 0)
        cells_[c] = Track{0, shapes[c].centroid, shapes[c].centroid, 0.0, Vec3{}};
  }

  void step(ProcessContext& sim) override {
    Engine& e = sim.engine();
    const double t = e.time();
    std::vector<CellId> due;
    for (auto& [c, tr] : cells_)
      if (e.cells[c].alive && clock_.due(t, tr.events, s_.interval)) due.push_back(c);
    if (due.empty()) return;
    const Box& box = e.config().box;
    const auto shapes = cell::fit_shapes(e.elements, e.cells.size(), box);
    const auto members = sce_members(e.elements, due, true)  /* a ramping element is not picked again */;
    for (CellId c : due) {
      Track& tr = cells_[c];
      ++tr.events;
      const Vec3 centroid = shapes[c].centroid;
      tr.path += norm(box.minimum_image(centroid - tr.last));
      tr.last = centroid;
      const Vec3 pol = e.cells[c].polarity;
      const auto& slots = members.at(c);
      if (norm2(pol) == 0.0 || slots.size() < 3) continue;
      // Eq. 10 and 17: polar distances, thresholds, one pick at each end.
      std::vector<double> p;
      for (Slot i : slots) p.push_back(dot(box.minimum_image(e.elements.position[i] - centroid), pol));
      const auto u = rng::uniforms({sim.scenario().system.seed, rng::Stream::Remodeling, e.step_index(), c});
      const auto picked = cell::polar_pick(p, s_.pi_p, s_.pi_dp, u[0], u[1]);
      if (!picked) continue;
      const Slot f = slots[picked->front], r = slots[picked->rear];
      const Vec3 shift = box.minimum_image(e.elements.position[f] - e.elements.position[r]);
      tr.predicted += (1.0 / static_cast<double>(e.cells[c].elements)) * shift;
      coupled_event(e, f, r, s_.ramp);
    }
  }

  std::string save() const override {
    ByteWriter w;
    clock_.save(w);
    w.put(static_cast<std::uint64_t>(cells_.size()));
    for (const auto& [c, tr] : cells_) {  // field by field: the struct's padding is indeterminate
      w.put(c), w.put(tr.events), w.put(std::uint32_t{0});  // (the 4 bytes of padding earlier versions wrote)
      w.put(tr.origin), w.put(tr.last), w.put(tr.path), w.put(tr.predicted);
    }
    return std::move(w.bytes());
  }
  void load(std::string_view in) override {
    ByteReader r(in, "migration state");
    clock_.load(r);
    cells_.clear();
    for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
      const auto c = r.get<CellId>();
      Track& tr = cells_[c];
      tr.events = r.get<std::uint32_t>(), (void)r.get<std::uint32_t>();
      tr.origin = r.get<Vec3>(), tr.last = r.get<Vec3>(), tr.path = r.get<double>(), tr.predicted = r.get<Vec3>();
    }
  }

  void observe(const ProcessContext& sim, Observation& o) const override {
    const Engine& e = sim.engine();
    const double elapsed = e.time() - clock_.start;
    auto value = [&](CellId c, int what) {
      const auto it = cells_.find(c);
      if (it == cells_.end()) return 0.0;
      const Track& tr = it->second;
      const Vec3 now = centroid_of(o, c);
      const double net = norm(e.config().box.minimum_image(now - tr.origin));
      switch (what) {
        case 0: return net;
        case 1: return tr.path + norm(e.config().box.minimum_image(now - tr.last));
        case 2: {
          const double path = tr.path + norm(e.config().box.minimum_image(now - tr.last));
          return path > 0 ? net / path : 0.0;
        }
        case 3: return elapsed > 0 ? net / elapsed : 0.0;
        default: return norm(tr.predicted);
      }
    };
    o.add_cell_column("net_displacement", [&](CellId c) { return value(c, 0); });
    o.add_cell_column("path_length", [&](CellId c) { return value(c, 1); });
    o.add_cell_column("directionality", [&](CellId c) { return value(c, 2); });
    o.add_cell_column("speed", [&](CellId c) { return value(c, 3); });
    o.add_cell_column("predicted_displacement", [&](CellId c) { return value(c, 4); });
  }

 private:
  struct Track {
    std::uint32_t events;
    Vec3 origin, last;
    double path;
    Vec3 predicted;  // sum over events of (y_front - y_rear) / N: the centroid shift they imply
  };
  static Vec3 centroid_of(const Observation& o, CellId c) {
    for (const auto& row : o.cells)
      if (row.cell == c) return row.centroid;
    return {};
  }
  MigrationSettings s_;
  EventClock clock_;
  std::map<CellId, Track> cells_;
};

// ---------------------------------------------------------------- density-aware remodeling

// The strategy: a preset (the two the paper found stable for three interacting cells, Sec. 4.2)
// or metric / where / direction given one by one (defaults d, all, low_to_high).
struct Strategy {
  std::string metric = "d", where = "all", direction = "low_to_high";
};

Strategy strategy(const ProcessConfig& c) {
  Strategy st;
  const auto preset = c.find("preset");
  if (preset != c.end()) {
    for (const char* key : {"metric", "where", "direction"})
      if (c.count(key))
        throw InputError(std::string("processes.remodeling.") + key + ": not with `preset` (the preset sets it)");
    const std::string& name = std::get<std::string>(preset->second);
    st.metric = name == "external" ? "d_ext" : "d_int";
    st.where = name == "internal" ? "all" : "membrane";
    return st;
  }
  if (auto it = c.find("metric"); it != c.end()) st.metric = std::get<std::string>(it->second);
  if (auto it = c.find("where"); it != c.end()) st.where = std::get<std::string>(it->second);
  if (auto it = c.find("direction"); it != c.end()) st.direction = std::get<std::string>(it->second);
  return st;
}

}  // namespace

RemodelingSettings remodeling_settings(const ProcessConfig& c, const Scenario& sc) {
  RemodelingSettings s;
  s.ramp = config_number(c, "ramp");
  s.interval = config_optional(c, "interval").value_or(s.ramp);
  const Strategy st = strategy(c);
  using M = RemodelingSettings::Metric;
  using W = RemodelingSettings::Where;
  s.metric = st.metric == "d_int" ? M::Internal : st.metric == "d_ext" ? M::External : M::Total;
  s.where = st.where == "membrane" ? W::Membrane : st.where == "interior" ? W::Interior : W::All;
  s.low_to_high = st.direction == "low_to_high";
  s.types = acting_types(c, sc, "remodeling");
  require(s.interval > 0.0, "processes.remodeling.interval", "> 0 s", s.interval);
  return s;
}

bool remodels_at(const RemodelingSettings& s, bool membrane) {
  using W = RemodelingSettings::Where;
  return s.where == W::All || (s.where == W::Membrane) == membrane;
}

double remodeling_density(const RemodelingSettings& s, double d_int, double d_ext) {
  using M = RemodelingSettings::Metric;
  return s.metric == M::Internal ? d_int : s.metric == M::External ? d_ext : d_int + d_ext;
}

namespace {

class Remodeling final : public Process {
 public:
  Remodeling(const ProcessConfig& c, ProcessContext& sim) : s_(remodeling_settings(c, sim.scenario())) {
    require_companion(sim.scenario(), "remodeling", "density");
    if (s_.where != RemodelingSettings::Where::All) require_companion(sim.scenario(), "remodeling", "membrane");
  }

  void begin_stage(ProcessContext& sim) override {
    Engine& e = sim.engine();
    if (clock_.started) return;
    clock_.begin(e.time());
    for (CellId c = 0; c < e.cells.size(); ++c)
      if (e.cells[c].alive && s_.types[e.cells[c].type]) events_[c] = 0;
  }

  void step(ProcessContext& sim) override {
    Engine& e = sim.engine();
    std::vector<CellId> due;
    for (auto& [c, n] : events_)
      if (e.cells[c].alive && clock_.due(e.time(), n, s_.interval)) due.push_back(c);
    if (due.empty()) return;
    const ElementStore& s = e.elements;
    const auto members = sce_members(s, due, true);
    for (CellId c : due) {
      ++events_[c];
      std::vector<Slot> eligible;
      std::vector<double> d;
      for (Slot i : members.at(c)) {
        if (!remodels_at(s_, s.flags[i] & flag::kMembrane)) continue;
        eligible.push_back(i);
        d.push_back(remodeling_density(s_, s.density_int[i], s.density_ext[i]));
      }
      if (eligible.size() < 2) continue;
      const auto u = rng::uniforms({sim.scenario().system.seed, rng::Stream::Remodeling, e.step_index(), c});
      const cell::DensityPick picked = cell::density_pick(d, s_.low_to_high, u[0], u[1]);
      const Slot f = eligible[picked.grow], r = eligible[picked.shrink];
      if (f != r) coupled_event(e, f, r, s_.ramp);
    }
  }

  std::string save() const override {
    ByteWriter w;
    clock_.save(w);
    w.put(static_cast<std::uint64_t>(events_.size()));
    for (const auto& [c, n] : events_) w.put(c), w.put(n);
    return std::move(w.bytes());
  }
  void load(std::string_view in) override {
    ByteReader r(in, "remodeling state");
    clock_.load(r);
    events_.clear();
    for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
      const auto c = r.get<CellId>();
      events_[c] = r.get<std::uint32_t>();
    }
  }

 private:
  RemodelingSettings s_;
  EventClock clock_;
  std::map<CellId, std::uint32_t> events_;
};

// ---------------------------------------------------------------- a pair of cells

class CellPair final : public Process {
 public:
  CellPair(const ProcessConfig& c, ProcessContext& sim) : interval_(config_number(c, "interval")) {
    const auto& ids = std::get<std::vector<double>>(c.at("cells"));
    require(ids.size() == 2 && ids[0] != ids[1], "processes.cell_pair.cells", "two different cell ids",
            static_cast<double>(ids.size()));
    a_ = static_cast<CellId>(ids[0]), b_ = static_cast<CellId>(ids[1]);
    const std::size_t n = sim.engine().cells.size();
    require(a_ < n && b_ < n, "processes.cell_pair.cells", "ids of existing cells (< " + std::to_string(n) + ")",
            std::max(ids[0], ids[1]));
    contact_ = config_number(c, "contact") * sim.scaled()[sim.engine().cells[a_].type].r_eq;
  }

  void step(ProcessContext& sim) override {
    if (!sim.due_now(interval_)) return;
    Engine& e = sim.engine();
    const Box& box = e.config().box;
    const auto shapes = cell::fit_shapes(e.elements, e.cells.size(), box);
    const Vec3 d = box.minimum_image(shapes[b_].centroid - shapes[a_].centroid);
    distance_ = norm(d);
    const double angle = std::atan2(d.y, d.x);
    if (have_angle_) unwrapped_ += std::remainder(angle - last_angle_, 2.0 * std::numbers::pi);
    else unwrapped_ = angle, have_angle_ = true;
    last_angle_ = angle;
    // Contact: an element of one cell within `contact` of an element of the other (via the lists).
    const auto& list = e.current_neighbor_list();
    const ElementStore& s = e.elements;
    contact_flag_ = false;
    for (Slot i = 0; i < s.slots() && !contact_flag_; ++i) {
      if (!s.alive(i) || s.cell[i] != a_ || s.kind[i] != ElementKind::Sce) continue;
      for (std::uint32_t k = 0; k < list.row_size(i) && !contact_flag_; ++k) {
        const Slot j = list.row(i)[k];
        contact_flag_ = s.alive(j) && s.cell[j] == b_ && norm(box.minimum_image(s.position[j] - s.position[i])) < contact_;
      }
    }
  }

  std::string save() const override {
    ByteWriter w;
    w.put(distance_), w.put(unwrapped_), w.put(last_angle_), w.put(have_angle_), w.put(contact_flag_);
    return std::move(w.bytes());
  }
  void load(std::string_view in) override {
    ByteReader r(in, "cell_pair state");
    distance_ = r.get<double>(), unwrapped_ = r.get<double>(), last_angle_ = r.get<double>();
    have_angle_ = r.get<bool>(), contact_flag_ = r.get<bool>();
  }

  void observe(const ProcessContext&, Observation& o) const override {
    o.add_system("pair_distance", distance_);
    o.add_system("pair_contact", contact_flag_ ? 1.0 : 0.0);
    o.add_system("pair_angle", unwrapped_);
  }

 private:
  double interval_, contact_ = 0.0;
  CellId a_ = 0, b_ = 1;
  double distance_ = 0.0, unwrapped_ = 0.0, last_angle_ = 0.0;
  bool have_angle_ = false, contact_flag_ = false;
};

}  // namespace

ProcessInfo migration_process_info() {
  ProcessInfo info;
  info.name = "migration";
  info.doc = "Polarity-driven migration (Sec. 4.2, Eq. 17): every `interval` one element at the front "
             "(p >= mu + pi_p sigma) is duplicated and one at the rear (p <= mu - pi_dp sigma) removed, both "
             "ramped over T_p, so the element count is kept. Needs the polarity process in the same stage.";
  info.keys = {number_key("ramp", "s", 1.0, 0.0, kInf, "T_p, phi ramp of the inserted and of the removed element", true),
               number_key("interval", "s", std::nullopt, 0.0, kInf, "time between events of a cell (default: T_p)", true),
               number_key("pi_p", "", 1.0, -kInf, kInf, "pi_p: front threshold mu + pi_p sigma"),
               number_key("pi_dp", "", 1.0, -kInf, kInf, "pi_dp: rear threshold mu - pi_dp sigma"),
               types_key("cell types that migrate (default: all)")};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Migration>(c, sim);
  };
  return info;
}

ProcessInfo remodeling_process_info() {
  ProcessInfo info;
  info.name = "remodeling";
  info.doc = "Density-aware remodeling (Sec. 4.2): every `interval` one element is duplicated where the density "
             "is highest and one removed where it is lowest (low_to_high), or the reverse, among the membrane, "
             "interior or all elements of a cell; `preset` names one of the two strategies the paper found stable "
             "for three interacting cells. Needs the density (and, unless where = \"all\", membrane) process in "
             "the same stage.";
  info.keys = {number_key("ramp", "s", 1.0, 0.0, kInf, "T_p of the events", true),
               number_key("interval", "s", std::nullopt, 0.0, kInf, "time between events of a cell (default: T_p)", true),
               choice_key("preset", {"internal", "internal_membrane", "external"},
                          "the stable strategies of Sec. 4.2, low_to_high: internal = d_int, all elements; "
                          "internal_membrane = d_int, membrane only; external = d_ext, membrane only"),
               choice_key("metric", {"d", "d_int", "d_ext"}, "density: total, same cell, other cells (default d)"),
               choice_key("where", {"all", "membrane", "interior"}, "elements that remodel (default all)"),
               choice_key("direction", {"low_to_high", "high_to_low"},
                          "low_to_high (default): remove where the density is low, insert where it is high"),
               types_key("cell types that remodel (default: all)")};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Remodeling>(c, sim);
  };
  return info;
}

ProcessInfo cell_pair_process_info() {
  ProcessInfo info;
  info.name = "cell_pair";
  info.doc = "Observables of two cells (circling, Fig. 14): centre-to-centre distance, contact (an element pair "
             "closer than `contact`) and the unwrapped angle of the second cell's centroid around the first's.";
  KeySpec cells = key_spec("cells", ValueKind::Numbers, "", "the two cell ids");
  cells.default_value = std::vector<double>{0.0, 1.0};
  info.keys = {cells, number_key("contact", "r_eq", 1.5, 0.0, kInf, "contact distance", true),
               number_key("interval", "s", 0.1, 0.0, kInf, "time between evaluations (0: every step)", false)};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<CellPair>(c, sim);
  };
  return info;
}

}  // namespace sempp
