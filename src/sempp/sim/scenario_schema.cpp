// The scenario file format: every table and key, with unit, default, range and meaning.
#include <limits>

#include "sempp/sim/process.hpp"
#include "sempp/sim/schema.hpp"

namespace sempp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Builder {
  Schema s;

  void table(TableSpec::Kind kind, std::string path, std::string doc) { s.tables.push_back({kind, std::move(path), std::move(doc)}); }

  KeySpec& key(std::string path, ValueKind kind, std::string unit, std::string doc) {
    s.keys.push_back(key_spec(std::move(path), kind, std::move(unit), std::move(doc)));
    return s.keys.back();
  }
  // Number with a default and a range [lo, hi] (exclusive ends where requested).
  KeySpec& number(std::string path, std::string unit, std::optional<double> def, double lo, double hi, std::string doc,
                  bool lo_open = false, bool hi_open = false) {
    KeySpec& k = key(std::move(path), ValueKind::Number, std::move(unit), std::move(doc));
    if (def) k.default_value = *def;
    k.min = lo, k.max = hi, k.min_exclusive = lo_open, k.max_exclusive = hi_open;
    return k;
  }
  KeySpec& choice(std::string path, std::vector<std::string> choices, std::optional<std::string> def, std::string doc) {
    KeySpec& k = key(std::move(path), ValueKind::String, "", std::move(doc));
    k.choices = std::move(choices);
    if (def) k.default_value = *def;
    return k;
  }
};

Schema build() {
  Builder b;
  using K = TableSpec::Kind;

  b.table(K::Fixed, "system", "The simulated system: dimension, box, noise, seed.");
  b.key("system.dimension", ValueKind::Integer, "", "2 or 3").required = true;
  b.s.keys.back().min = 2, b.s.keys.back().max = 3;
  b.key("system.boundary", ValueKind::Strings, "", "per axis: \"open\" or \"periodic\" (default: all open)").choices = {
      "open", "periodic"};
  b.key("system.box_lo", ValueKind::Numbers, "m", "lower box corner, one value per axis (required with a periodic axis)");
  b.key("system.box_hi", ValueKind::Numbers, "m", "upper box corner, one value per axis (required with a periodic axis)");
  b.number("system.temperature", "K", 298.0, 0, kInf,
           "temperature T; element noise D = k_B T / eta (0: no noise); ignored when diffusion is given");
  b.number("system.diffusion", "m^2/s", std::nullopt, 0, kInf, "fixed diffusion coefficient D of an SCE instead of a temperature");
  b.key("system.seed", ValueKind::Integer, "", "seed of every random stream").default_value = std::int64_t{1};
  b.s.keys.back().min = 0;
  b.number("system.skin", "r_eq", 0.3, 0, 2, "Verlet skin, in units of the smallest r_eq", true);
  b.number("system.max_step_displacement", "r_eq", 0.5, 0, kInf,
           "guard: an element moving farther in one step stops the run, with a final frame (in units of the "
           "smallest r_eq; 0: no check)");

  b.table(K::Named, "cell_types", "One table per cell type, [cell_types.NAME]. Eq. 6 derives r_eq, eta, kappa, u0.");
  b.number("cell_types.*.radius", "m", 10e-6, 0, kInf, "R_cell, radius of the reference cell", true);
  b.key("cell_types.*.elements", ValueKind::Integer, "", "N, elements of a full cell").default_value = std::int64_t{1000};
  b.s.keys.back().min = 1;
  b.number("cell_types.*.stiffness", "N/m", 5e-3, 0, kInf, "kappa_0", true);
  b.number("cell_types.*.viscosity", "N s/m", 5e-3, 0, kInf, "eta_0", true);
  b.number("cell_types.*.rho", "", 2.0, 0, kInf, "scaling factor rho (Eqs. 6-9)", true);
  b.number("cell_types.*.alpha", "", 2.0, 0, kInf, "shifting parameter alpha of the intra-cell law, < 2 e^rho (Eq. 7)", true);
  b.number("cell_types.*.lambda", "", 0.75, 0, kInf, "tuning coefficient lambda of Eq. 6");
  b.number("cell_types.*.inter_strength", "", 0.4, 0, kInf, "u0_inter / u0_intra, adhesion between cells of this type");
  b.number("cell_types.*.inter_alpha", "", std::nullopt, 0, kInf, "alpha of the inter-cell law (default: alpha)", true);
  b.number("cell_types.*.cutoff", "r_eq", 2.5, 0, kInf, "cutoff r_c of both laws", true);
  b.number("cell_types.*.nucleus_drag", "", 50.0, 0, kInf, "drag of a nucleus element / drag of an SCE", true);
  b.number("cell_types.*.nucleus_r_min", "r_eq", 0.5, 0, 1, "r_min of the nucleus law (Eq. 15)", true, true);
  b.number("cell_types.*.nucleus_strength", "", 1.0, 0, kInf,
           "u0 of the nucleus law with its own cell's elements / the intra-cell u0 (1: the paper's same parameters)", true);

  b.table(K::Array, "heterotypic", "Inter-cell law between two different types, replacing the mixing rule.");
  b.key("heterotypic[].types", ValueKind::Strings, "", "the two cell type names").required = true;
  b.number("heterotypic[].strength", "", std::nullopt, 0, kInf, "u0 / sqrt(u0_intra,a u0_intra,b)").required = true;
  b.number("heterotypic[].alpha", "", std::nullopt, 0, kInf, "alpha (default: mean of the two inter_alpha)", true);

  b.table(K::Named, "walls",
          "One table per LJ 9-3 wall (Eq. 16), [walls.NAME]: a plane normal to an axis, or a cylinder around one "
          "(3D) with the elements inside; the law acts on the distance from the surface.");
  b.choice("walls.*.shape", {"plane", "cylinder"}, std::string("plane"), "plane, or cylinder (elements inside)");
  b.choice("walls.*.axis", {"x", "y", "z"}, std::nullopt, "plane: its normal; cylinder: its axis").required = true;
  b.number("walls.*.position", "m", std::nullopt, -kInf, kInf, "plane: coordinate of the plane (required)");
  b.choice("walls.*.side", {"above", "below"}, std::nullopt, "plane: where the elements are (required)");
  b.key("walls.*.center", ValueKind::Numbers, "m", "cylinder: a point on its axis, one value per axis (required)");
  b.number("walls.*.radius", "m", std::nullopt, 0, kInf, "cylinder: radius (required)", true);
  b.choice("walls.*.form", {"lammps", "paper"}, std::string("lammps"),
           "lammps: eps [2/15 (s/r)^9 - (s/r)^3]; paper: 3 sqrt(3) eps [(s/r)^9 - (s/r)^3]");
  b.number("walls.*.epsilon", "u0_intra", 0.28, 0, kInf, "eps, in units of u0_intra of `type`");
  b.number("walls.*.sigma", "r_eq", 0.58, 0, kInf, "sigma, in units of r_eq of `type`", true);
  b.number("walls.*.cutoff", "r_eq", 2.5, 0, kInf, "cutoff distance, in units of r_eq of `type`", true);
  b.key("walls.*.type", ValueKind::String, "", "cell type whose u0_intra and r_eq are the units (default: the first type)");

  b.table(K::Named, "constraints",
          "One table per constraint, [constraints.NAME]: the elements inside a slab when a stage listing the "
          "constraint starts are held fixed during that stage.");
  b.choice("constraints.*.axis", {"x", "y", "z"}, std::nullopt, "normal axis of the slab").required = true;
  b.number("constraints.*.min", "m", std::nullopt, -kInf, kInf, "lower face of the slab").required = true;
  b.number("constraints.*.max", "m", std::nullopt, -kInf, kInf, "upper face of the slab").required = true;
  b.key("constraints.*.cells", ValueKind::Numbers, "", "only elements of these cell ids (default: all cells)");

  b.table(K::Array, "cells", "Cells placed one by one.");
  b.key("cells[].type", ValueKind::String, "", "cell type (required when there is more than one)");
  b.key("cells[].center", ValueKind::Numbers, "m", "centre, one value per axis").required = true;
  b.choice("cells[].shape", {"ball", "grow", "element"}, std::string("ball"),
           "ball: a close-packed ball of N elements; grow: one element, grown by the growth process; element: one element");
  b.key("cells[].elements", ValueKind::Integer, "", "elements of a ball (default: the type's N)").min = 1;
  b.number("cells[].spacing", "r_eq", 0.95, 0, kInf, "nearest-neighbour distance in the ball", true);
  b.number("cells[].jitter", "r_eq", 0.05, 0, kInf, "uniform random displacement per axis, up to this");

  b.table(K::Array, "lattices", "Cells on a lattice of centres: hexagonal or square (2D), cubic or fcc (3D).");
  b.key("lattices[].type", ValueKind::String, "", "cell type (required when there is more than one)");
  b.choice("lattices[].kind", {"hexagonal", "square", "cubic", "fcc"}, std::string("hexagonal"),
           "hexagonal rows (2D), square/cubic, fcc = close-packed layers (3D)");
  b.key("lattices[].count", ValueKind::Numbers, "", "cells per axis (integers)").required = true;
  b.number("lattices[].spacing", "m", std::nullopt, 0, kInf, "distance between neighbouring centres", true).required = true;
  b.key("lattices[].origin", ValueKind::Numbers, "m", "first centre (default: the origin)");
  b.number("lattices[].jitter", "m", 0.0, 0, kInf, "uniform random displacement of each centre, up to this");
  b.choice("lattices[].shape", {"ball", "grow", "element"}, std::string("ball"), "shape of each cell, as in [[cells]]");
  b.key("lattices[].elements", ValueKind::Integer, "", "elements of a ball (default: the type's N)").min = 1;
  b.number("lattices[].element_spacing", "r_eq", 0.95, 0, kInf, "nearest-neighbour distance in a ball", true);
  b.number("lattices[].element_jitter", "r_eq", 0.05, 0, kInf, "displacement of the elements, up to this");

  b.table(K::Fixed, "initial", "Initial state taken from another run.");
  b.key("initial.checkpoint", ValueKind::String, "",
        "a checkpoint file (DIR/checkpoint/state.ckpt); its elements and cells start this run");

  b.table(K::Array, "stages", "The protocol: stages run in order, each with its own time step and settings.");
  b.key("stages[].name", ValueKind::String, "", "name used in output and by --set stages.NAME.key (default: stage index)");
  b.number("stages[].duration", "s", std::nullopt, 0, kInf, "simulated time of the stage", true).required = true;
  b.number("stages[].dt", "s", std::nullopt, 0, kInf, "time step", true).required = true;
  b.key("stages[].walls", ValueKind::Strings, "", "walls present during the stage (default: all)");
  b.key("stages[].intra_cell_forces", ValueKind::Boolean, "", "pair forces within cells").default_value = true;
  b.key("stages[].inter_cell_forces", ValueKind::Boolean, "", "pair forces between cells").default_value = true;
  b.key("stages[].mechanics", ValueKind::Boolean, "",
        "false: no element moves during the stage (no forces, no noise; phi ramps follow the clock), a fixed "
        "geometry for processes such as juxtacrine signaling; dt is then only the processes' clock")
      .default_value = true;
  b.key("stages[].constraints", ValueKind::Strings, "", "constraints active during the stage").default_value =
      std::vector<std::string>{};
  b.number("stages[].temperature", "K", std::nullopt, 0, kInf, "overrides system.temperature during the stage");
  b.number("stages[].diffusion", "m^2/s", std::nullopt, 0, kInf, "overrides the noise with a fixed D during the stage");
  KeySpec& procs = b.key("stages[].processes", ValueKind::Strings, "", "processes running during the stage");
  procs.default_value = std::vector<std::string>{};
  for (const ProcessInfo& p : process_registry()) procs.choices.push_back(p.name);
  b.number("stages[].frame_interval", "s", std::nullopt, 0, kInf, "overrides output.frame_interval");
  b.number("stages[].observable_interval", "s", std::nullopt, 0, kInf, "overrides output.observable_interval");
  b.number("stages[].checkpoint_interval", "s", std::nullopt, 0, kInf, "overrides output.checkpoint_interval");

  b.table(K::Fixed, "output", "What the run writes to its output directory, and how often (simulated time).");
  b.key("output.frames", ValueKind::Boolean, "", "write VTK frames").default_value = true;
  b.number("output.frame_interval", "s", 10.0, 0, kInf, "between frames (0: first and last step of each stage)");
  b.number("output.observable_interval", "s", 1.0, 0, kInf, "between rows of observables.csv and cells.csv");
  b.number("output.checkpoint_interval", "s", 100.0, 0, kInf,
           "between checkpoints (0: only at the end of each stage, where one is always written)");

  b.table(K::Fixed, "ensemble",
          "Replicas and parameter variations for `sempp ensemble` (`sempp run` ignores this table); the command "
          "line's --replicas and --vary replace these.");
  b.key("ensemble.replicas", ValueKind::Integer, "",
        "runs per variation; replica k has seed base + k (base: --seed or system.seed), the same in every variation")
      .default_value = std::int64_t{1};
  b.s.keys.back().min = 1;
  b.key("ensemble.vary", ValueKind::Strings, "",
        "varied keys, each \"KEY.PATH=V1,V2,...\" as for --vary; several: every combination")
      .default_value = std::vector<std::string>{};

  b.table(K::Fixed, "processes", "One table per process, [processes.NAME], with the process's settings.");
  for (const ProcessInfo& p : process_registry()) {
    b.table(K::Fixed, "processes." + p.name, p.doc);
    for (KeySpec k : p.keys) {
      k.path = "processes." + p.name + "." + k.path;
      b.s.keys.push_back(k);
    }
  }
  return b.s;
}

}  // namespace

const Schema& scenario_schema() {
  static const Schema schema = build();
  return schema;
}

}  // namespace sempp
