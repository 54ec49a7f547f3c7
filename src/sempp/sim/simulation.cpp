#include "sempp/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"
#include "sempp/sim/guards.hpp"
#include "sempp/sim/initial_state.hpp"

namespace sempp {

int Scenario::type_index(const std::string& name) const {
  for (std::size_t t = 0; t < types.size(); ++t)
    if (types[t].name == name) return static_cast<int>(t);
  return -1;
}

namespace {

Noise noise_of(const NoiseDef& d) {
  if (d.diffusion) return {*d.diffusion > 0 ? Noise::Mode::Diffusion : Noise::Mode::Off, 0.0, *d.diffusion};
  const double T = d.temperature.value_or(0.0);
  return {T > 0 ? Noise::Mode::Temperature : Noise::Mode::Off, T, 0.0};
}


}  // namespace

Wall wall_of(const WallDef& w, const Scenario& s, const std::vector<potentials::ScaledParams>& scaled) {
  const int t = std::max(0, s.type_index(w.type));
  Wall out;
  out.name = w.name;
  out.shape = w.cylinder ? Wall::Shape::Cylinder : Wall::Shape::Plane;
  out.axis = w.axis;
  out.position = w.position;
  out.side = w.side;
  out.center = w.center;
  out.radius = w.radius;
  out.law = {w.form, w.epsilon * scaled[t].u0, w.sigma * scaled[t].r_eq, w.cutoff * scaled[t].r_eq};
  return out;
}

std::vector<potentials::ScaledParams> scaled_parameters(const Scenario& s) {
  std::vector<potentials::ScaledParams> out;
  for (const CellTypeDef& t : s.types)
    out.push_back(potentials::scale_parameters(
        {s.system.dimension, t.radius, t.elements, t.stiffness, t.viscosity, t.rho, t.lambda}));
  return out;
}

PairTable pair_table(const Scenario& s, const std::vector<potentials::ScaledParams>& scaled, bool intra_on,
                     bool inter_on) {
  const double intra = intra_on ? 1.0 : 0.0, inter = inter_on ? 1.0 : 0.0;
  std::vector<TypeLaws> laws;
  for (std::size_t k = 0; k < s.types.size(); ++k) {
    const CellTypeDef& t = s.types[k];
    const auto& p = scaled[k];
    TypeLaws l;
    l.intra = {intra * p.u0, p.r_eq, t.rho, t.alpha, t.cutoff};
    l.inter = {inter * t.inter_strength * p.u0, p.r_eq, t.rho, t.inter_alpha, t.cutoff};
    l.nucleus_r_min = t.nucleus_r_min;
    l.nucleus_strength = t.nucleus_strength;
    laws.push_back(l);
  }
  std::map<std::pair<int, int>, potentials::MorseParams> hetero;
  for (const HeterotypicDef& h : s.heterotypic) {
    const int a = s.type_index(h.type_a), b = s.type_index(h.type_b);
    const CellTypeDef &ta = s.types[a], &tb = s.types[b];
    hetero[{std::min(a, b), std::max(a, b)}] = {
        inter * h.strength * std::sqrt(scaled[a].u0 * scaled[b].u0), 0.5 * (scaled[a].r_eq + scaled[b].r_eq),
        0.5 * (ta.rho + tb.rho), h.alpha.value_or(0.5 * (ta.inter_alpha + tb.inter_alpha)),
        0.5 * (ta.cutoff + tb.cutoff)};
  }
  return PairTable(laws, hetero);
}

EngineConfig engine_config(const Scenario& s, std::vector<potentials::ScaledParams>& scaled) {
  EngineConfig c;
  c.box = s.system.box;
  c.box.dim = s.system.dimension;
  scaled = scaled_parameters(s);
  double min_req = std::numeric_limits<double>::infinity();
  for (const auto& p : scaled) {
    c.sce_drag.push_back(p.eta);
    min_req = std::min(min_req, p.r_eq);
  }
  c.pairs = pair_table(s, scaled, true, true);
  for (const WallDef& w : s.walls) c.walls.push_back(wall_of(w, s, scaled));
  c.noise = noise_of(s.system.noise);
  c.dt = s.stages.empty() ? 1e-3 : s.stages.front().dt;
  c.skin = s.system.skin * min_req;
  c.max_step = s.system.max_step_displacement * min_req;
  c.seed = s.system.seed;
  return c;
}

Simulation::Simulation(Scenario scenario, std::string_view initial_state) : scenario_(std::move(scenario)) {
  if (scenario_.stages.empty()) throw InputError("a scenario needs at least one stage");
  engine_ = std::make_unique<Engine>(engine_config(scenario_, scaled_));
  build_initial_state(initial_state);
  for (const StageDef& st : scenario_.stages)
    for (const std::string& name : st.processes)
      if (std::find(process_names_.begin(), process_names_.end(), name) == process_names_.end())
        process_names_.push_back(name);
  std::sort(process_names_.begin(), process_names_.end(), [](const std::string& a, const std::string& b) {
    const auto& r = process_registry();
    auto pos = [&](const std::string& n) {
      return std::find_if(r.begin(), r.end(), [&](const ProcessInfo& p) { return p.name == n; }) - r.begin();
    };
    return pos(a) < pos(b);
  });
  for (const std::string& name : process_names_) {
    const ProcessInfo* info = find_process(name);
    if (!info) throw InputError("unknown process \"" + name + "\"");
    const auto it = scenario_.processes.find(name);
    processes_.push_back(
        info->make(with_defaults(*info, it == scenario_.processes.end() ? ProcessConfig{} : it->second), *this));
  }
}

void Simulation::build_initial_state(std::string_view initial_state) {
  Engine& e = *engine_;
  if (!initial_state.empty()) read_state(initial_state, true);
  const int dim = scenario_.system.dimension;
  auto add_cell = [&](int type, const Vec3& centre, CellShape shape, std::optional<int> elements, double spacing,
                      double jitter_amp) {
    const auto& p = scaled_[type];
    std::vector<Vec3> pts = {Vec3{}};
    if (shape == CellShape::Ball) {
      pts = close_packed_ball(dim, elements.value_or(scenario_.types[type].elements), spacing * p.r_eq);
      jitter(pts, dim, jitter_amp * p.r_eq, scenario_.system.seed, e.cells.size());  // keyed by the new cell's id
    }
    const CellId id = add_cell_at(e, static_cast<std::uint16_t>(type), centre, pts, p.eta);
    if (shape == CellShape::Grow) grow_cells_.push_back(id);
  };
  for (const CellDef& c : scenario_.cells)
    add_cell(scenario_.type_index(c.type), c.center, c.shape, c.elements, c.spacing, c.jitter);
  for (const LatticeDef& l : scenario_.lattices) {
    std::vector<Vec3> sites;
    const bool hex = l.kind == "hexagonal", fcc = l.kind == "fcc";
    for (int i = 0; i < l.count[0]; ++i)
      for (int j = 0; j < l.count[1]; ++j)
        for (int k = 0; k < (dim == 3 ? l.count[2] : 1); ++k) {
          Vec3 x;
          if (hex) x = {l.spacing * (i + 0.5 * (j % 2)), l.spacing * std::sqrt(3.0) / 2.0 * j, 0.0};
          else if (fcc) x = {l.spacing * (i + 0.5 * ((j + k) % 2)), l.spacing * std::sqrt(3.0) / 2.0 * j,
                             l.spacing * std::sqrt(2.0 / 3.0) * k};  // close-packed (ABAB) layers
          else x = {l.spacing * i, l.spacing * j, l.spacing * k};
          sites.push_back(l.origin + x);
        }
    const int type = scenario_.type_index(l.type);
    jitter(sites, dim, l.jitter, scenario_.system.seed, 0x1a771ceULL + e.cells.size());
    for (const Vec3& site : sites) add_cell(type, site, l.shape, l.elements, l.element_spacing, l.element_jitter);
  }
}

std::uint64_t Simulation::stage_steps(std::size_t k) const {
  const StageDef& st = scenario_.stages[k];
  return static_cast<std::uint64_t>(std::llround(st.duration / st.dt));
}

bool Simulation::due(double interval, std::uint64_t step) const {
  if (interval <= 0.0) return false;
  const double dt = scenario_.stages[stage_].dt;
  const double ratio = interval / dt;
  if (ratio > kMaxStageSteps) return false;  // longer than any stage can be
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(ratio)));
  return step % every == 0;
}

void Simulation::apply_stage_settings() {
  const StageDef& st = scenario_.stages[stage_];
  Engine& e = *engine_;
  e.set_dt(st.dt);
  std::vector<Wall> walls;
  for (const WallDef& w : scenario_.walls)
    if (!st.walls || std::find(st.walls->begin(), st.walls->end(), w.name) != st.walls->end())
      walls.push_back(wall_of(w, scenario_, scaled_));
  // An element on the wrong side of a wall would be shot back with an enormous force.
  for (const Wall& w : walls) {
    std::size_t behind = 0;
    for (Slot i = 0; i < e.elements.slots(); ++i)
      behind += e.elements.alive(i) && e.elements.kind[i] == ElementKind::Sce && w.distance(e.elements.position[i]) <= 0.0;
    if (behind > 0) {
      const std::string where = w.shape == Wall::Shape::Plane
                                    ? std::string(1, "xyz"[w.axis]) + (w.side > 0 ? " < " : " > ") + format_double(w.position) + " m"
                                    : "outside the cylinder of radius " + format_double(w.radius) + " m";
      throw InputError("walls." + w.name + ": " + std::to_string(behind) + " elements are on the wrong side of the wall (" +
                       where + ") when stage \"" + st.name + "\" starts; move the cells or the wall");
    }
  }
  e.walls() = walls;
  const bool overridden = st.noise.temperature || st.noise.diffusion;
  e.noise() = noise_of(overridden ? st.noise : scenario_.system.noise);
  e.set_pair_table(pair_table(scenario_, scaled_, st.intra_cell_forces, st.inter_cell_forces));
}

void Simulation::apply_constraints() {
  // Freeze constraints select the elements inside their slab when the stage starts. What belongs to
  // the previous stage (stage flags, external forces) is dropped; processes set theirs again.
  const StageDef& st = scenario_.stages[stage_];
  ElementStore& s = engine_->elements;
  for (Slot i = 0; i < s.slots(); ++i) s.flags[i] &= ~flag::kStageFlags;
  engine_->clear_external_forces();
  for (const ConstraintDef& c : scenario_.constraints) {
    if (std::find(st.constraints.begin(), st.constraints.end(), c.name) == st.constraints.end()) continue;
    for (Slot i = 0; i < s.slots(); ++i) {
      const double x = s.position[i][c.axis];
      if (s.alive(i) && x >= c.min && x <= c.max && (c.cells.empty() || std::find(c.cells.begin(), c.cells.end(), s.cell[i]) != c.cells.end()))
        s.flags[i] |= flag::kFrozen;
    }
  }
}

bool Simulation::run(RunObserver& observer) {
  while (!finished()) {
    const StageDef& st = scenario_.stages[stage_];
    std::vector<Process*> active;
    for (std::size_t k = 0; k < process_names_.size(); ++k)
      if (std::find(st.processes.begin(), st.processes.end(), process_names_[k]) != st.processes.end())
        active.push_back(processes_[k].get());
    apply_stage_settings();
    // A resumed run rebuilds its lists now, from the saved state with this stage's laws, as the
    // run that wrote the checkpoint did just before saving it. Left to the first step, the rebuild
    // would come after that step's phi ramps and drop the slots of elements whose removal ends
    // there, which the original run keeps listed (exerting no force) until its next rebuild: the
    // rows, and so the lanes the pair forces are summed in, would differ in the last bits.
    if (resumed_) engine_->rebuild_now();
    if (stage_step_ == 0 && !resumed_) {  // a resumed stage has its frozen flags in the state
      apply_constraints();
      for (Process* p : active) p->begin_stage(*this);
    }
    observer.stage_begin(*this);
    const std::uint64_t n = stage_steps(stage_);
    const OutputDef& out = scenario_.output;
    for (;;) {
      const std::uint64_t s = stage_step_;
      bool checkpointed = false;
      if (!resumed_) {
        // Processes first (the last step of the stage included), so frames and tables show what
        // they computed for this step; the first step of a later stage is the state the previous
        // stage ended with, so it is not written again.
        for (Process* p : active) p->step(*this);
        for (const std::string& text : events_) observer.event(*this, text);
        events_.clear();
        if (s > 0 || stage_ == 0) {
          const bool edge = s == 0 || s == n;
          if (out.frames && (edge || due(st.frame_interval.value_or(out.frame_interval), s))) {
            observer.frame(*this);
            ++frames_;
          }
          if (edge || due(st.observable_interval.value_or(out.observable_interval), s)) observer.observables(*this);
        }
        if (s > 0 && (s == n || due(st.checkpoint_interval.value_or(out.checkpoint_interval), s))) {
          engine_->rebuild_now();
          observer.checkpoint(*this);
          checkpointed = true;
        }
      }
      resumed_ = false;
      if (s == n) break;
      if (st.mechanics) {
        try {
          const bool rebuilt = engine_->begin_step();
          // Stopping after the ramps: a resumed run repeats them (they follow the clock) and, from
          // lists just rebuilt in full, the rest of the step. After a checkpoint of this step and no
          // rebuild, that checkpoint is the exact one (a new one would compact ramped-out slots).
          if (observer.stop(*this, rebuilt || checkpointed)) {
            if (rebuilt || !checkpointed) {
              if (!rebuilt) engine_->rebuild_now();
              observer.checkpoint(*this);
            }
            observer.stopped(*this, rebuilt || checkpointed);
            return false;
          }
          engine_->end_step();
        } catch (const GuardError&) {
          observer.frame(*this);  // the state the guard stopped in, for inspection
          ++frames_;
          throw;
        }
      } else {
        if (observer.stop(*this, checkpointed)) {
          if (!checkpointed) {
            engine_->rebuild_now();
            observer.checkpoint(*this);
          }
          observer.stopped(*this, checkpointed);
          return false;
        }
        engine_->hold_step();
      }
      ++stage_step_;
      observer.progress(*this);
    }
    observer.stage_end(*this);
    ++stage_;
    stage_step_ = 0;
  }
  return true;
}

Observation Simulation::observe() const {
  const Engine& e = *engine_;
  const ElementStore& s = e.elements;
  const Box& box = e.config().box;
  const std::size_t ncells = e.cells.size();
  std::vector<Vec3> ref(ncells), sum(ncells);
  std::vector<double> sum2(ncells, 0.0), phi(ncells, 0.0);
  std::vector<std::uint32_t> count(ncells, 0);
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i)) continue;
    const CellId c = s.cell[i];
    if (count[c] == 0) ref[c] = s.position[i];
    const Vec3 d = box.minimum_image(s.position[i] - ref[c]);  // unwrapped about the first element
    sum[c] += d;
    sum2[c] += norm2(d);
    phi[c] += s.phi[i];
    ++count[c];
  }
  Observation o;
  double rg_sum = 0.0;
  std::size_t rg_cells = 0, alive = 0;
  for (CellId c = 0; c < ncells; ++c) {
    if (!e.cells[c].alive || count[c] == 0) continue;
    ++alive;
    const double n = count[c];
    const Vec3 mean = (1.0 / n) * sum[c];
    const double rg = std::sqrt(std::max(0.0, sum2[c] / n - norm2(mean)));
    o.cells.push_back({c, e.cells[c].type, count[c], box.wrap(ref[c] + mean), rg, phi[c], {}});
    if (count[c] >= 2) rg_sum += rg, ++rg_cells;
  }
  o.system = {{"time", e.time()},
              {"stage", static_cast<double>(stage_)},
              {"cells", static_cast<double>(alive)},
              {"elements", static_cast<double>(s.live())},
              {"mean_rg", rg_cells ? rg_sum / static_cast<double>(rg_cells) : 0.0}};
  for (const auto& p : processes_) p->observe(*this, o);
  return o;
}

std::vector<std::string> Simulation::check_start() {
  std::vector<std::string> warnings;
  if (finished()) return warnings;
  std::vector<std::string> names;
  for (const CellTypeDef& t : scenario_.types) names.push_back(t.name);
  for (std::size_t k = stage_; k < scenario_.stages.size(); ++k) {
    const StageDef& st = scenario_.stages[k];
    if (!st.mechanics) continue;  // held stages move nothing
    const TimeStepLimits limits = time_step_limits(pair_table(scenario_, scaled_, st.intra_cell_forces, st.inter_cell_forces),
                                                   engine_->config().sce_drag, scenario_.system.dimension);
    const StepVerdict verdict = judge_time_step(st.dt, limits);
    if (verdict == StepVerdict::Ok) continue;
    const std::string text = time_step_message("stages." + st.name + ".dt", st.dt, limits, names);
    if (verdict == StepVerdict::Refuse) throw InputError(text);
    warnings.push_back(text);
  }
  apply_stage_settings();
  engine_->compute_forces();
  if (!resumed_) {
    for (const auto& p : processes_) p->check_start(*this);
    const ElementStore& s = engine_->elements;
    double min_req = std::numeric_limits<double>::infinity();
    for (const auto& p : scaled_) min_req = std::min(min_req, p.r_eq);
    auto same = coincident_pairs(s, engine_->neighbor_list(), engine_->config().box, 1e-9 * min_req);
    // Copies inserted at their parent's position just before the loaded state was saved, whose
    // ramps read_state completed, are legitimate.
    std::sort(completed_copies_.begin(), completed_copies_.end());
    std::erase_if(same, [&](const std::pair<Slot, Slot>& p) {
      return std::binary_search(completed_copies_.begin(), completed_copies_.end(), s.id[p.first]) ||
             std::binary_search(completed_copies_.begin(), completed_copies_.end(), s.id[p.second]);
    });
    if (!same.empty()) {
      const auto [a, b] = same.front();
      const Vec3 x = s.position[a];
      std::ostringstream o;
      o << same.size() << " pair(s) of fully polymerized elements share a position in the initial state, e.g. element "
        << s.id[a] << " of cell " << s.cell[a] << " and element " << s.id[b] << " of cell " << s.cell[b] << " at ("
        << format_double(x.x) << ", " << format_double(x.y) << ", " << format_double(x.z)
        << ") m: their pair force vanishes there and only noise separates them";
      warnings.push_back(o.str());
    }
  }
  return warnings;
}

bool Simulation::has_process(const std::string& name) const {
  return std::find(process_names_.begin(), process_names_.end(), name) != process_names_.end();
}

// ---- state ----

namespace {
constexpr char kStateMagic[8] = {'S', 'E', 'M', 'P', 'P', 'S', 'T', '1'};
constexpr std::uint32_t kStateVersion = 3;  // 2: anatomy columns, cell polarity; 3: cell signal
}  // namespace

std::string Simulation::save_state() const {
  ByteWriter w;
  for (char c : kStateMagic) w.put(c);
  w.put(kStateVersion);
  w.put(static_cast<std::uint64_t>(scenario_.types.size()));
  for (const CellTypeDef& t : scenario_.types) w.put_string(t.name);
  const Engine& e = *engine_;
  w.put(e.step_index()), w.put(e.step_origin()), w.put(e.time_origin()), w.put(e.dt());
  w.put(static_cast<std::uint64_t>(stage_)), w.put(stage_step_), w.put(frames_);
  const ElementStore& s = engine_->elements;
  w.put(s.next_id());
  s.for_each_column([&](auto& column) { w.put_vector(column); });
  w.put(static_cast<std::uint64_t>(e.cells.size()));
  for (const Cell& c : e.cells.rows) w.put(c.type), w.put(c.alive), w.put(c.elements), w.put(c.polarity), w.put(c.elongation), w.put(c.phase),
                                   w.put(c.signal);
  w.put_vector(grow_cells_);
  w.put(static_cast<std::uint64_t>(processes_.size()));
  for (std::size_t k = 0; k < processes_.size(); ++k) {
    w.put_string(process_names_[k]);
    w.put_string(processes_[k]->save());
  }
  return std::move(w.bytes());
}

void Simulation::load_state(std::string_view bytes) { read_state(bytes, false); }

void Simulation::read_state(std::string_view bytes, bool elements_only) {
  // Everything is read and checked into locals first: a state that fails leaves this simulation
  // as it was (never half-loaded).
  ByteReader r(bytes, "simulation state");
  auto bad = [](const std::string& why) { return RuntimeError("simulation state: " + why); };
  for (char c : kStateMagic)
    if (r.get<char>() != c) throw RuntimeError("not a sempp simulation state");
  if (const auto v = r.get<std::uint32_t>(); v != kStateVersion)
    throw RuntimeError("simulation state version " + std::to_string(v) + " is not supported (expected " +
                       std::to_string(kStateVersion) + ")");
  // Cell types by name: a state may start a scenario whose types are a superset.
  std::vector<std::uint16_t> type_map;
  const auto ntypes = r.get<std::uint64_t>();
  for (std::uint64_t t = 0; t < ntypes; ++t) {
    const std::string name = r.get_string();
    const int mine = scenario_.type_index(name);
    if (mine < 0) throw InputError("the saved state has cell type \"" + name + "\", which this scenario does not define");
    if (!elements_only && mine != static_cast<int>(t))
      throw InputError("the saved state's cell types differ from this scenario's");
    type_map.push_back(static_cast<std::uint16_t>(mine));
  }
  auto mapped = [&](std::uint16_t saved, const std::string& who) {
    if (saved >= type_map.size()) throw bad(who + " has cell type index " + std::to_string(saved) + ", not a saved type");
    return type_map[saved];
  };
  const auto step = r.get<std::uint64_t>(), step_origin = r.get<std::uint64_t>();
  const auto time_origin = r.get<double>(), dt = r.get<double>();
  const auto stage = r.get<std::uint64_t>(), stage_step = r.get<std::uint64_t>(), frames = r.get<std::uint64_t>();
  ElementStore s;
  const auto next_id = r.get<ElementId>();
  s.for_each_column([&](auto& column) { r.get_vector(column); });
  const std::size_t n = s.slots();
  s.for_each_column([&](const auto& column) {
    if (column.size() != n) throw bad("inconsistent element columns");
  });
  s.restore_counters(next_id);
  for (std::size_t i = 0; i < n; ++i) s.type[i] = mapped(s.type[i], "element " + std::to_string(s.id[i]));
  CellTable cells;
  const auto ncells = r.get<std::uint64_t>();
  if (ncells > bytes.size()) throw bad("truncated data");  // each row takes more than a byte
  cells.rows.resize(ncells);
  for (std::size_t k = 0; k < cells.rows.size(); ++k) {
    Cell& c = cells.rows[k];
    c.type = mapped(r.get<std::uint16_t>(), "cell " + std::to_string(k));
    const auto alive = r.get<std::uint8_t>();  // a bool's byte: anything but 0 or 1 is not one
    if (alive > 1) throw bad("cell " + std::to_string(k) + " has an invalid alive flag");
    c.alive = alive == 1;
    c.elements = r.get<std::uint32_t>();
    c.polarity = r.get<Vec3>();
    c.elongation = r.get<double>();
    c.phase = r.get<std::int8_t>();
    c.signal = r.get<std::array<double, 3>>();
  }
  if (const std::string why = invalid_state(s, cells, scenario_.types.size()); !why.empty()) throw bad(why);
  std::vector<CellId> grow;
  r.get_vector(grow);
  for (CellId c : grow)
    if (c >= cells.size()) throw bad("growing cell " + std::to_string(c) + " does not exist");
  const auto nproc = r.get<std::uint64_t>();
  std::vector<std::pair<std::string, std::string>> blobs;
  for (std::uint64_t k = 0; k < nproc; ++k) {
    std::string name = r.get_string();
    blobs.emplace_back(std::move(name), r.get_string());
  }
  if (!r.done()) throw bad("trailing data");
  if (!elements_only) {
    const bool finished_state = stage == scenario_.stages.size() && stage_step == 0;  // saved after the run
    if (!finished_state && (stage >= scenario_.stages.size() || stage_step > stage_steps(stage)))
      throw bad("stage " + std::to_string(stage) + ", step " + std::to_string(stage_step) + " is not in this scenario's protocol");
    if (!(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(time_origin) || step < step_origin)
      throw bad("invalid clock");
    for (const auto& [name, blob] : blobs)
      if (std::find(process_names_.begin(), process_names_.end(), name) == process_names_.end())
        throw InputError("the saved state holds process \"" + name + "\", which this scenario does not run");
  }
  // Commit.
  engine_->elements = std::move(s);
  engine_->cells = std::move(cells);
  engine_->rescan_external_forces();
  engine_->request_rebuild();
  ElementStore& store = engine_->elements;
  if (elements_only) {  // a fresh run from these elements: clock, stages and processes start anew
    for (Slot i = 0; i < n; ++i) {  // ramps refer to the old clock: complete them
      if (store.phi_state[i] == PhiState::Steady) continue;
      if (store.phi_state[i] == PhiState::Polymerizing) completed_copies_.push_back(store.id[i]);
      const bool removal = store.phi_state[i] == PhiState::Depolymerizing && store.ramp_to[i] == 0.0;
      store.phi[i] = store.ramp_to[i];
      store.phi_state[i] = PhiState::Steady;
      if (removal) engine_->remove_now(i);
    }
    return;
  }
  grow_cells_ = grow;
  for (const auto& [name, blob] : blobs) {
    const auto it = std::find(process_names_.begin(), process_names_.end(), name);
    processes_[static_cast<std::size_t>(it - process_names_.begin())]->load(blob);
  }
  stage_ = stage, stage_step_ = stage_step, frames_ = frames;
  engine_->restore_clock(step, step_origin, time_origin, dt);
  resumed_ = true;
}

}  // namespace sempp
