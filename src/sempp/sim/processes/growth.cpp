#include "sempp/sim/processes/growth.hpp"

#include <algorithm>
#include <cstring>

#include "sempp/core/error.hpp"
#include "sempp/cell/growth.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

namespace {

class Growth final : public Process {
 public:
  Growth(const ProcessConfig& config, ProcessContext& sim) {
    const Scenario& sc = sim.scenario();
    const GrowthSettings s = growth_settings(config, sc);
    for (CellId c : sim.grow_cells()) cells_[c] = Cell{s.target_of(sc.types[sim.engine().cells[c].type]), 0};
    std::uint32_t n_max = 1;
    for (const auto& [id, cell] : cells_) n_max = std::max(n_max, cell.target);
    interval_ = s.duration / n_max;
    ramp_ = s.ramp.value_or(interval_);
    require(interval_ > 0.0, "processes.growth.duration", "> 0 s (or a stage running growth)", s.duration);
  }

  void begin_stage(ProcessContext& sim) override {
    if (!started_) start_ = sim.engine().time(), started_ = true;
  }

  void step(ProcessContext& sim) override {
    Engine& e = sim.engine();
    const double t = e.time();
    // Event k of a cell happens at start + k T/N (k = 1 .. target - 1).
    std::vector<CellId> due;
    for (auto& [id, cell] : cells_)
      if (e.cells[id].elements < cell.target && t >= start_ + (cell.events + 1) * interval_ - 1e-12 * interval_)
        due.push_back(id);
    if (due.empty()) return;
    std::map<CellId, std::vector<Slot>> members;
    for (CellId c : due) members[c];
    for (Slot i = 0; i < e.elements.slots(); ++i)
      if (e.elements.alive(i) && e.elements.kind[i] == ElementKind::Sce)
        if (auto it = members.find(e.elements.cell[i]); it != members.end()) it->second.push_back(i);
    for (CellId c : due) {
      const auto& slots = members[c];
      ++cells_[c].events;
      if (slots.empty()) continue;
      e.insert_copy(slots[cell::growth_pick(sim.scenario().system.seed, e.step_index(), c, slots.size())], ramp_);
    }
  }

  std::string save() const override {
    std::string out;
    auto put = [&](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); };
    put(start_), put(started_);
    put(static_cast<std::uint64_t>(cells_.size()));
    for (const auto& [id, cell] : cells_) put(id), put(cell.target), put(cell.events);
    return out;
  }

  void load(std::string_view in) override {
    std::size_t at = 0;
    auto get = [&](auto& v) {
      if (at + sizeof v > in.size()) throw RuntimeError("checkpoint: truncated growth state");
      std::memcpy(&v, in.data() + at, sizeof v);
      at += sizeof v;
    };
    get(start_), get(started_);
    std::uint64_t n = 0;
    get(n);
    cells_.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      CellId id = 0;
      Cell cell{};
      get(id), get(cell.target), get(cell.events);
      cells_[id] = cell;
    }
  }

  void observe(const ProcessContext&, Observation& o) const override {
    std::size_t growing = 0;
    for (const auto& [id, cell] : cells_) growing += cell.events + 1 < cell.target ? 1 : 0;
    o.add_system("growing_cells", static_cast<double>(growing));
  }

 private:
  struct Cell {
    std::uint32_t target;
    std::uint32_t events;
  };
  std::map<CellId, Cell> cells_;
  double interval_ = 0.0, ramp_ = 0.0, start_ = 0.0;
  bool started_ = false;
};

}  // namespace

GrowthSettings growth_settings(const ProcessConfig& c, const Scenario& sc) {
  GrowthSettings s;
  if (const auto duration = config_optional(c, "duration")) {
    s.duration = *duration;
  } else {  // the first stage running growth's
    const auto st = std::find_if(sc.stages.begin(), sc.stages.end(), [](const StageDef& d) {
      return std::find(d.processes.begin(), d.processes.end(), "growth") != d.processes.end();
    });
    if (st != sc.stages.end()) s.duration = st->duration;
  }
  s.ramp = config_optional(c, "ramp");
  if (config_has(c, "target")) s.target = static_cast<std::uint32_t>(config_integer(c, "target"));
  return s;
}

ProcessInfo growth_process_info() {
  ProcessInfo info;
  info.name = "growth";
  info.doc = "Grows each cell created with shape = \"grow\" from one element: every T/N a random element of the "
             "cell is duplicated at its position, phi ramped 0 -> 1 over T_p, until N elements.";
  KeySpec duration = key_spec("duration", ValueKind::Number, "s",
                              "T, time to reach N elements (default: the duration of the first stage running growth)");
  duration.min = 0.0, duration.min_exclusive = true;
  KeySpec ramp = key_spec("ramp", ValueKind::Number, "s", "T_p, phi ramp of a new element (default: T/N)");
  ramp.min = 0.0;
  KeySpec target = key_spec("target", ValueKind::Integer, "", "N, elements to grow to (default: the cell type's elements)");
  target.min = 1.0;
  info.keys = {duration, ramp, target};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Growth>(c, sim);
  };
  return info;
}

}  // namespace sempp
