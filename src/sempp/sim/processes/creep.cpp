#include "sempp/sim/processes/creep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"
#include "sempp/rheology/plates.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

CreepSettings creep_settings(const ProcessConfig& c, int dimension) {
  CreepSettings s;
  const std::string axis = std::get<std::string>(c.at("axis")), rule = std::get<std::string>(c.at("rule"));
  s.axis = axis[0] - 'x';
  if (s.axis >= dimension)
    throw InputError("processes.creep.axis: axis " + axis + " does not exist in " + std::to_string(dimension) + "D");
  s.rule = rule == "printed" ? rheology::LoadRule::Printed
           : rule == "force" ? rheology::LoadRule::Force
           : rule == "total" ? rheology::LoadRule::Total
                             : rheology::LoadRule::Plate;
  if (s.rule == rheology::LoadRule::Force || s.rule == rheology::LoadRule::Total) {
    const auto force = config_optional(c, "force");
    if (!force)
      throw InputError("processes.creep.force: required with rule = \"" + rule + "\" (N " +
                       (s.rule == rheology::LoadRule::Force ? "per top-layer element" : "on the whole top layer") + ")");
    s.force = *force;
  }
  s.extent_strain = std::get<std::string>(c.at("strain")) == "extent";
  s.stress = config_number(c, "stress");
  s.layer = config_optional(c, "layer");
  s.link = config_number(c, "link");
  s.loaded_stages = std::get<std::vector<std::string>>(c.at("loaded_stages"));
  s.check_interval = config_number(c, "check_interval");
  s.min_piece = config_number(c, "min_piece");
  s.flow_ratio = config_number(c, "flow_ratio");
  return s;
}

namespace {

bool contains(const std::vector<ElementId>& sorted, ElementId id) {
  return std::binary_search(sorted.begin(), sorted.end(), id);
}

class Creep final : public Process {
 public:
  Creep(const ProcessConfig& c, ProcessContext& sim)
      : settings_(creep_settings(c, sim.scenario().system.dimension)) {
    const Scenario& sc = sim.scenario();
    r_eq_ = sim.scaled().front().r_eq;
    layer_ = settings_.layer.value_or(r_eq_);
    link_ = radius_per_type(sim, settings_.link, "processes.creep.link").front();
    for (const std::string& name : settings_.loaded_stages) {
      const auto st = std::find_if(sc.stages.begin(), sc.stages.end(), [&](const StageDef& s) { return s.name == name; });
      if (st == sc.stages.end() || std::find(st->processes.begin(), st->processes.end(), "creep") == st->processes.end())
        throw InputError("processes.creep.loaded_stages: no stage named \"" + name + "\" runs the creep process");
    }
  }

  void begin_stage(ProcessContext& sim) override {
    Engine& e = sim.engine();
    ElementStore& s = e.elements;
    if (!tagged_) {
      rheology::Layers layers = rheology::select_layers(s, settings_.axis, layer_);
      if (layers.top.empty() || layers.bottom.empty())
        throw InputError("processes.creep.layer: no elements in the top or bottom layer (thickness " +
                         format_double(layer_) + " m); the cell is thinner than two layers");
      bottom_ = std::move(layers.bottom), top_ = std::move(layers.top);
      tagged_ = true;
      sim.report_event("creep: " + std::to_string(bottom_.size()) + " bottom and " + std::to_string(top_.size()) +
                       " top-layer elements tagged (layer " + format_double(layer_) + " m)");
    }
    const std::vector<Slot> top = slots_of(s, top_), bottom = slots_of(s, bottom_);
    for (Slot i : bottom) s.flags[i] |= flag::kFrozen;
    for (Slot i : top) s.flags[i] |= flag::kPlate;
    const StageDef& st = sim.scenario().stages[sim.stage()];
    const auto& loaded_stages = settings_.loaded_stages;
    const bool loaded = std::find(loaded_stages.begin(), loaded_stages.end(), st.name) != loaded_stages.end();
    area_ = rheology::projected_area(s, top, settings_.axis);
    load_ = loaded ? rheology::load_per_element(settings_.rule, settings_.stress, area_, top.size(), r_eq_,
                                                settings_.force)
                   : 0.0;
    const bool by_force = settings_.rule == rheology::LoadRule::Force || settings_.rule == rheology::LoadRule::Total;
    stress_now_ = loaded && !by_force ? settings_.stress : 0.0;
    Vec3 f{};
    f[settings_.axis] = load_;  // away from the bottom layer: tension
    for (Slot i : top) e.set_external_force(i, f);
    if (loaded && std::isnan(h0_)) h0_ = height(s);
    loaded_ = loaded;
    samples_.clear();
  }

  void step(ProcessContext& sim) override {
    const bool last = sim.stage_step() == sim.stage_steps(sim.stage());
    if (ruptured_ || !(sim.due_now(settings_.check_interval) || last)) return;
    Engine& e = sim.engine();
    const ElementStore& s = e.elements;
    if (loaded_) {
      samples_.push_back({e.time(), height(s)});
      if (last) report_flow(sim);
    }
    const auto min_piece =
        std::max<std::size_t>(2, static_cast<std::size_t>(settings_.min_piece * static_cast<double>(s.live())));
    const rheology::Connectivity c =
        rheology::connectivity(s, e.current_neighbor_list(), e.config().box, link_, min_piece);
    pieces_ = c.pieces;
    std::ostringstream why;
    if (c.plate_links == 0)
      why << "top layer detached (no element within " << format_double(link_) << " m of it)";
    else if (c.pieces > 1)
      why << "the cell split into " << c.pieces << " pieces of at least " << min_piece << " elements";
    else
      return;
    ruptured_ = true;
    rupture_time_ = e.time();
    sim.report_event("creep: rupture, " + why.str() + "; strain is no longer reported");
  }

  // At the end of a loaded stage: creep when the strain rate of its last second has fallen below
  // flow_ratio times that of its first second; otherwise the cell flows (plastic deformation).
  void report_flow(ProcessContext& sim) {
    if (samples_.size() < 4) return;
    const double t0 = samples_.front().time, t1 = samples_.back().time;
    const double span = std::min(1.0, 0.5 * (t1 - t0));
    auto at = [&](double t) {  // height at the first sample at or after t
      return std::find_if(samples_.begin(), samples_.end(), [&](const Sample& p) { return p.time >= t - 1e-12; })->height;
    };
    const double first = (at(t0 + span) - samples_.front().height) / span;
    const double last = (samples_.back().height - at(t1 - span)) / span;
    if (first > 0.0 && last > settings_.flow_ratio * first) {
      flowing_ = true;
      char msg[200];
      std::snprintf(msg, sizeof msg,
                    "creep: the strain rate did not decay under load (%.3g /s in the last %.3g s, %.3g /s in the "
                    "first): plastic flow, not creep",
                    last / h0_, span, first / h0_);
      sim.report_event(msg);
    }
  }

  void observe(const ProcessContext& sim, Observation& o) const override {
    const ElementStore& s = sim.engine().elements;
    const double top = tagged_ ? rheology::mean_coordinate(s, slots_of(s, top_), settings_.axis) : kNaN;
    const double bottom = tagged_ ? rheology::mean_coordinate(s, slots_of(s, bottom_), settings_.axis) : kNaN;
    const double h = top - bottom;
    const double length = settings_.extent_strain ? rheology::extent(s, settings_.axis) : h;
    o.add_system("strain", !ruptured_ && !std::isnan(h0_) ? (length - h0_) / h0_ : kNaN);
    o.add_system("height", h);
    if (settings_.extent_strain) o.add_system("extent", length);
    o.add_system("top", top);
    o.add_system("bottom", bottom);
    o.add_system("stress", stress_now_);
    o.add_system("plate_stress", rheology::implied_stress(load_, top_.size(), area_));
    o.add_system("load", load_);
    o.add_system("plate_area", area_);
    o.add_system("top_elements", static_cast<double>(top_.size()));
    o.add_system("bottom_elements", static_cast<double>(bottom_.size()));
    o.add_system("pieces", static_cast<double>(pieces_));
    o.add_system("ruptured", ruptured_ ? 1.0 : 0.0);
    o.add_system("flowing", flowing_ ? 1.0 : 0.0);
  }

  std::string save() const override {
    ByteWriter w;
    w.put(tagged_), w.put(ruptured_), w.put(h0_), w.put(area_), w.put(load_), w.put(stress_now_);
    w.put(rupture_time_), w.put(static_cast<std::uint64_t>(pieces_));
    w.put_vector(bottom_), w.put_vector(top_);
    w.put(loaded_), w.put(flowing_), w.put_vector(samples_);
    return std::move(w.bytes());
  }

  void load(std::string_view in) override {
    ByteReader r(in, "creep state");
    tagged_ = r.get<bool>(), ruptured_ = r.get<bool>();
    h0_ = r.get<double>(), area_ = r.get<double>(), load_ = r.get<double>(), stress_now_ = r.get<double>();
    rupture_time_ = r.get<double>(), pieces_ = static_cast<std::size_t>(r.get<std::uint64_t>());
    r.get_vector(bottom_), r.get_vector(top_);
    loaded_ = r.get<bool>(), flowing_ = r.get<bool>();
    r.get_vector(samples_);
  }

 private:
  static std::vector<Slot> slots_of(const ElementStore& s, const std::vector<ElementId>& ids) {
    std::vector<Slot> out;
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && contains(ids, s.id[i])) out.push_back(i);
    return out;
  }

  // The length the strain is measured on: the distance between the layers' mean positions, or
  // the extent of all elements (strain = "extent").
  double height(const ElementStore& s) const {
    if (settings_.extent_strain) return rheology::extent(s, settings_.axis);
    return rheology::mean_coordinate(s, slots_of(s, top_), settings_.axis) -
           rheology::mean_coordinate(s, slots_of(s, bottom_), settings_.axis);
  }

  // Settings.
  const CreepSettings settings_;
  double r_eq_ = 0.0, layer_ = 0.0, link_ = 0.0;
  // State.
  bool tagged_ = false, ruptured_ = false;
  std::vector<ElementId> bottom_, top_;
  double h0_ = kNaN;                   // height when the load was first applied (m)
  double area_ = 0.0;                  // projected area of the top layer at the stage start (m^2)
  double load_ = 0.0, stress_now_ = 0.0;  // N per top element, nominal Pa
  double rupture_time_ = kNaN;
  std::size_t pieces_ = 0;
  bool loaded_ = false, flowing_ = false;
  struct Sample {
    double time, height;  // s, m
  };
  std::vector<Sample> samples_;  // every check_interval of the current loaded stage
};

}  // namespace

ProcessInfo creep_process_info() {
  ProcessInfo info;
  info.name = "creep";
  info.doc = "Creep test between two plates (Sec. 4.1): when the first stage listing it starts, the SCEs within "
             "`layer` of the lowest and the highest along `axis` are tagged; then the bottom layer is held fixed and "
             "the top layer moves as one rigid plate (each element: the mean force f^ plus its load share), loaded "
             "in `loaded_stages` by `stress` under `rule`. Strain = (h - h0) / h0, h between the layers' mean "
             "positions, h0 when the load is first applied. A rupture (top layer detached, or the cell in several "
             "pieces) is reported and ends the strain column (nan); a loaded stage whose strain rate did not decay "
             "is reported as plastic flow (observable flowing).";
  KeySpec axis = key_spec("axis", ValueKind::String, "", "pulling direction (the plates' normal)");
  axis.choices = {"x", "y", "z"}, axis.default_value = std::string("z");
  KeySpec rule = key_spec("rule", ValueKind::String, "",
                          "load per top-layer element: plate = stress x projected area of the top layer / elements "
                          "(a real plate); printed = stress pi r_eq^2 (Sec. 4.1 as printed); force = `force` "
                          "(the authors' inputs); total = `force` / elements (the same total load whatever the "
                          "layer holds)");
  rule.choices = {"plate", "printed", "force", "total"}, rule.default_value = std::string("plate");
  KeySpec strain = key_spec("strain", ValueKind::String, "",
                            "the length L of strain = (L - L0) / L0: layers = between the layers' mean positions; "
                            "extent = max - min over all elements along the axis (the authors')");
  strain.choices = {"layers", "extent"}, strain.default_value = std::string("layers");
  KeySpec stages = key_spec("loaded_stages", ValueKind::Strings, "", "stages in which the load is applied");
  stages.default_value = std::vector<std::string>{"load"};
  info.keys = {
      axis,
      number_key("layer", "m", std::nullopt, 0.0, kInf, "thickness of the tagged layers (default: r_eq)"),
      rule,
      strain,
      number_key("stress", "Pa", 0.0, 0.0, kInf, "sigma, applied in the loaded stages", false),
      number_key("force", "N", std::nullopt, 0.0, kInf,
                 "rule = \"force\": the force on each top-layer element; rule = \"total\": on the whole top layer",
                 false),
      stages,
      number_key("link", "r_eq", 1.5, 0.0, kInf, "two elements closer than this are connected (rupture detection)"),
      number_key("min_piece", "", 0.02, 0.0, 1.0,
                 "a separate piece counts as a rupture from this fraction of the elements on", false),
      number_key("check_interval", "s", 0.1, 0.0, kInf, "time between rupture checks and strain samples (0: every step)", false),
      number_key("flow_ratio", "", 0.1, 0.0, kInf,
                 "plastic flow is reported when a loaded stage ends with a strain rate (last second) above this "
                 "fraction of its first second's",
                 false),
  };
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Creep>(c, sim);
  };
  return info;
}

}  // namespace sempp
