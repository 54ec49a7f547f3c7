#include "sempp/sim/processes/anatomy.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "sempp/cell/anatomy.hpp"
#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

namespace {

KeySpec interval_key() {
  KeySpec k = key_spec("interval", ValueKind::Number, "s", "time between two evaluations (0: every step)");
  k.default_value = 0.0;
  k.min = 0.0;
  return k;
}

// ---------------------------------------------------------------- membrane

}  // namespace

cell::MembraneParams membrane_params(const ProcessConfig& c, const Scenario& sc,
                                     const std::vector<potentials::ScaledParams>& scaled) {
  cell::MembraneParams p;
  const bool two_d = sc.system.dimension == 2;
  const double r = config_number(c, two_d ? "radius_2d" : "radius_3d");
  p.radius = radius_per_type(sc, scaled, r, two_d ? "processes.membrane.radius_2d" : "processes.membrane.radius_3d");
  p.normal_radius =
      radius_per_type(sc, scaled, config_number(c, "normal_radius_3d"), "processes.membrane.normal_radius_3d");
  for (const auto& t : scaled) {
    p.r_eq.push_back(t.r_eq);
    p.bulk_density.push_back(cell::bulk_density_3d(t.r_eq));
  }
  p.beta_threshold = config_number(c, "beta_threshold") * std::numbers::pi / 180.0;
  p.n_int_threshold = static_cast<int>(config_integer(c, "n_int_threshold"));
  p.n_ext_threshold = static_cast<int>(config_integer(c, "n_ext_threshold"));
  return p;
}

NucleusSettings nucleus_settings(const ProcessConfig& c) {
  return {config_number(c, "volume_fraction"), config_number(c, "ramp"), config_optional(c, "radius").value_or(0.0)};
}

PolaritySettings polarity_settings(const ProcessConfig& c, int dimension) {
  PolaritySettings s;
  s.interval = config_number(c, "interval");
  s.imposed = std::get<std::string>(c.at("mode")) == "imposed";
  const auto& d = std::get<std::vector<double>>(c.at("direction"));
  for (std::size_t a = 0; a < d.size() && a < 3; ++a) s.direction[static_cast<int>(a)] = d[a];
  if (dimension == 2) s.direction.z = 0.0;
  if (!(norm(s.direction) > 0.0)) {
    std::string given;
    for (double v : d) given += (given.empty() ? "" : ", ") + format_double(v);
    throw InputError("processes.polarity.direction: [" + given + "] " +
                     (dimension == 2 ? "has no x or y component, and a 2D system drops z: give a direction in the x-y plane"
                                     : "is the zero vector: give a direction"));
  }
  s.direction *= 1.0 / norm(s.direction);
  s.rotational_diffusion = config_number(c, "rotational_diffusion");
  const auto it = c.find("in_plane");
  s.in_plane = it != c.end() && std::get<bool>(it->second);
  if (s.in_plane) {
    s.direction.z = 0.0;
    require(norm(s.direction) > 0.0, "processes.polarity.direction", "not along z when in_plane = true", 0.0);
    s.direction *= 1.0 / norm(s.direction);
  }
  return s;
}

Vec3 next_polarity(const PolaritySettings& s, Vec3 previous, const cell::Shape& shape, const rng::Key& noise,
                   double dt, int dimension) {
  if (s.imposed) {
    if (norm2(previous) == 0.0) previous = s.direction;
    if (s.rotational_diffusion <= 0.0) return previous;
    return cell::diffuse_polarity(previous, rng::normals(noise), std::sqrt(2.0 * s.rotational_diffusion * dt),
                                  s.in_plane ? 2 : dimension);
  }
  return shape.elements >= 2 ? cell::orient_like(shape.major, previous) : previous;
}

namespace {

class Membrane final : public Process {
 public:
  Membrane(const ProcessConfig& c, ProcessContext& sim)
      : interval_(config_number(c, "interval")), params_(membrane_params(c, sim.scenario(), sim.scaled())) {}
  void step(ProcessContext& sim) override {
    if (!sim.due_now(interval_)) return;
    Engine& e = sim.engine();
    cell::detect_membrane(e.elements, e.current_neighbor_list(), e.config().box, params_);
  }
  void observe(const ProcessContext& sim, Observation& o) const override {
    const ElementStore& s = sim.engine().elements;
    std::vector<double> count(sim.engine().cells.size(), 0.0);
    double sce = 0.0, membrane = 0.0;
    for (Slot i = 0; i < s.slots(); ++i) {
      if (!s.alive(i) || s.kind[i] != ElementKind::Sce) continue;
      sce += 1.0;
      if (s.flags[i] & flag::kMembrane) membrane += 1.0, count[s.cell[i]] += 1.0;
    }
    o.add_system("membrane_fraction", sce > 0 ? membrane / sce : 0.0);
    o.add_cell_column("membrane", [&](CellId c) { return count[c]; });
  }

 private:
  double interval_;
  cell::MembraneParams params_;
};

// ---------------------------------------------------------------- density

class Density final : public Process {
 public:
  Density(const ProcessConfig& c, ProcessContext& sim)
      : interval_(config_number(c, "interval")),
        radius_(radius_per_type(sim, config_number(c, "radius"), "processes.density.radius")) {}
  void step(ProcessContext& sim) override {
    if (!sim.due_now(interval_)) return;
    Engine& e = sim.engine();
    cell::count_density(e.elements, e.current_neighbor_list(), e.config().box, radius_);
  }
  void observe(const ProcessContext& sim, Observation& o) const override {
    const ElementStore& s = sim.engine().elements;
    double n = 0, d_int = 0, d_ext = 0;
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.kind[i] == ElementKind::Sce) n += 1, d_int += s.density_int[i], d_ext += s.density_ext[i];
    o.add_system("mean_density_int", n > 0 ? d_int / n : 0.0);
    o.add_system("mean_density_ext", n > 0 ? d_ext / n : 0.0);
  }

 private:
  double interval_;
  std::vector<double> radius_;
};

// ---------------------------------------------------------------- polarity

class Polarity final : public Process {
 public:
  Polarity(const ProcessConfig& c, ProcessContext& sim) : s_(polarity_settings(c, sim.scenario().system.dimension)) {}

  void step(ProcessContext& sim) override {
    if (!sim.due_now(s_.interval)) return;
    Engine& e = sim.engine();
    const Box& box = e.config().box;
    const auto shapes = cell::fit_shapes(e.elements, e.cells.size(), box);
    const double dt_eval = s_.interval > 0.0 ? s_.interval : e.dt();
    for (CellId c = 0; c < e.cells.size(); ++c) {
      Cell& cell = e.cells[c];
      if (!cell.alive || shapes[c].elements == 0) continue;
      cell.elongation = shapes[c].elongation;
      cell.polarity = next_polarity(s_, cell.polarity, shapes[c],
                                    {sim.scenario().system.seed, rng::Stream::Polarity, e.step_index(), c}, dt_eval,
                                    box.dim);
    }
    cell::set_polar_distances(e.elements, e.cells, shapes, box);
  }

  void observe(const ProcessContext& sim, Observation& o) const override {
    const CellTable& cells = sim.engine().cells;
    double sum = 0.0, n = 0.0;
    for (const Cell& c : cells.rows)
      if (c.alive && c.elongation > 0.0) sum += c.elongation, n += 1.0;
    o.add_system("mean_elongation", n > 0 ? sum / n : 0.0);
    o.add_cell_column("px", [&](CellId c) { return cells[c].polarity.x; });
    o.add_cell_column("py", [&](CellId c) { return cells[c].polarity.y; });
    if (sim.scenario().system.dimension == 3) o.add_cell_column("pz", [&](CellId c) { return cells[c].polarity.z; });
    o.add_cell_column("elongation", [&](CellId c) { return cells[c].elongation; });
  }

 private:
  PolaritySettings s_;
};

// ---------------------------------------------------------------- nucleus

// A nucleus element in every cell without one, when the first stage listing "nucleus" starts
// (Sec. 4.1): the round(f N) elements nearest the cell's centroid are removed, and a nucleus of
// radius R_nuc = f^(1/d) R + r_eq / 2 is inserted at the centroid with phi ramped 0 -> 1 over T_p.
// R is the cell's radius estimated from its radius of gyration (sqrt(5/3) Rg in 3D, sqrt(2) Rg in
// 2D), so the core the elements cannot enter (radius R_nuc - r_eq/2: element centres settle near
// R_nuc, and each element fills about r_eq/2 around its centre) is the fraction f of the cell.
class Nucleus final : public Process {
 public:
  Nucleus(const ProcessConfig& c, ProcessContext&)
      : settings_(nucleus_settings(c)) {}

  void begin_stage(ProcessContext& sim) override {
    if (done_) return;
    done_ = true;
    Engine& e = sim.engine();
    ElementStore& s = e.elements;
    const Box& box = e.config().box;
    std::vector<bool> has(e.cells.size(), false);
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.kind[i] == ElementKind::Nucleus) has[s.cell[i]] = true;
    std::vector<std::vector<Slot>> slots(e.cells.size());  // SCEs of the cells without a nucleus, in slot order
    for (Slot i = 0; i < s.slots(); ++i)
      if (s.alive(i) && s.kind[i] == ElementKind::Sce && !has[s.cell[i]]) slots[s.cell[i]].push_back(i);
    for (CellId c = 0; c < e.cells.size(); ++c) {
      if (!e.cells[c].alive || has[c] || slots[c].size() < 2) continue;
      const int type = e.cells[c].type;
      std::vector<Vec3> positions;
      for (Slot i : slots[c]) positions.push_back(s.position[i]);
      const cell::NucleusPlan plan = cell::plan_nucleus(positions, box, settings_.volume_fraction, settings_.radius,
                                                        sim.scaled()[type].r_eq);
      for (std::size_t k : plan.removed) e.remove_now(slots[c][k]);
      ElementInit init;
      init.position = plan.centre;
      init.cell = c;
      init.kind = ElementKind::Nucleus;
      init.radius = plan.radius;
      init.drag = sim.scenario().types[type].nucleus_drag * sim.scaled()[type].eta;
      init.phi = 0.0;
      const Slot n = e.add_element(init);
      e.elements.start_ramp(n, PhiState::Polymerizing, 1.0, e.time(), settings_.ramp);
    }
  }

  void step(ProcessContext&) override {}

  std::string save() const override { return done_ ? "1" : "0"; }
  void load(std::string_view in) override { done_ = in == "1"; }

  void observe(const ProcessContext& sim, Observation& o) const override {
    const ElementStore& s = sim.engine().elements;
    double n = 0;
    for (Slot i = 0; i < s.slots(); ++i) n += s.alive(i) && s.kind[i] == ElementKind::Nucleus ? 1 : 0;
    o.add_system("nuclei", n);
  }

 private:
  const NucleusSettings settings_;
  bool done_ = false;
};

}  // namespace

ProcessInfo membrane_process_info() {
  ProcessInfo info;
  info.name = "membrane";
  info.doc = "Membrane detection (Sec. 2.2.4): 2D by the largest angular gap between same-cell neighbours within "
             "R_2d (Fig. 6), 3D by neighbour counts within R_3d (Fig. 7); sets the membrane flag and an outward "
             "normal of every element.";
  KeySpec n_int = key_spec("n_int_threshold", ValueKind::Integer, "", "3D: membrane when N_int < this");
  n_int.default_value = std::int64_t{17};
  n_int.min = 0;
  KeySpec n_ext = key_spec("n_ext_threshold", ValueKind::Integer, "", "3D: membrane when N_ext > this");
  n_ext.default_value = std::int64_t{0};
  n_ext.min = 0;
  info.keys = {interval_key(),
               number_key("radius_2d", "r_eq", 1.4, 0.0, 2.5, "R_2d, neighbourhood radius in 2D"),
               number_key("beta_threshold", "degrees", 100.0, 0.0, 360.0, "beta_th, 2D: membrane when the largest "
                          "angular gap exceeds this"),
               number_key("radius_3d", "r_eq", 1.45, 0.0, 2.5, "R_3d, neighbourhood radius in 3D"),
               n_int, n_ext,
               number_key("normal_radius_3d", "r_eq", 2.0, 0.0, 2.5,
                          "3D: the normal averages the directions to same-cell neighbours within this")};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Membrane>(c, sim);
  };
  return info;
}

ProcessInfo density_process_info() {
  ProcessInfo info;
  info.name = "density";
  info.doc = "Cytoskeleton density (Sec. 4.2): d_int and d_ext, the numbers of elements of the same and of other "
             "cells within R_dens of every element (d = d_int + d_ext).";
  info.keys = {interval_key(), number_key("radius", "r_eq", 1.5, 0.0, 2.5, "R_dens")};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Density>(c, sim);
  };
  return info;
}

ProcessInfo polarity_process_info() {
  ProcessInfo info;
  info.name = "polarity";
  info.doc = "Cell polarity (Sec. 2.2.2): the major axis of the ellipse (ellipsoid) with the cell's second "
             "moments, its sign kept continuous, or an imposed direction with rotational noise; the polar "
             "distance p = (y - c) . p of every element (Eq. 10).";
  KeySpec mode = key_spec("mode", ValueKind::String, "", "shape: from the fitted ellipse; imposed: `direction`");
  mode.choices = {"shape", "imposed"};
  mode.default_value = std::string("shape");
  KeySpec direction = key_spec("direction", ValueKind::Numbers, "", "imposed polarity (normalised)");
  KeySpec in_plane = key_spec("in_plane", ValueKind::Boolean, "",
                              "3D: the imposed polarity stays in the x-y plane (rotates about z), for a substrate");
  in_plane.default_value = false;
  direction.default_value = std::vector<double>{1.0, 0.0, 0.0};
  info.keys = {interval_key(), mode, direction,
               number_key("rotational_diffusion", "rad^2/s", 0.0, 0.0, std::numeric_limits<double>::infinity(),
                          "D_r of the imposed polarity: angle increments sqrt(2 D_r dt) per evaluation", false),
               in_plane};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Polarity>(c, sim);
  };
  return info;
}

ProcessInfo nucleus_process_info() {
  ProcessInfo info;
  info.name = "nucleus";
  info.doc = "Inserts a nucleus element (Eq. 15) into every cell without one when the first stage listing it "
             "starts: the f N central elements are removed, the nucleus's phi ramps 0 -> 1 over T_p.";
  KeySpec radius = key_spec("radius", ValueKind::Number, "m",
                            "R_nuc (default: f^(1/d) R + r_eq/2, R from the cell's radius of gyration)");
  radius.min = 0.0, radius.min_exclusive = true;
  info.keys = {number_key("volume_fraction", "", 0.1, 0.0, 0.5, "f, fraction of the cell's volume (area in 2D)"),
               number_key("ramp", "s", 100.0, 0.0, std::numeric_limits<double>::infinity(), "T_p of the nucleus's phi ramp", false), radius};
  info.make = [](const ProcessConfig& c, ProcessContext& sim) -> std::unique_ptr<Process> {
    return std::make_unique<Nucleus>(c, sim);
  };
  return info;
}

}  // namespace sempp
