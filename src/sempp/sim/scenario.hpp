#pragma once
// A scenario: the plain definition of a system and its protocol, as read from a scenario file
// (io/scenario_file.hpp) after defaults and unit conversion. SI units throughout.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/ids.hpp"
#include "sempp/potentials/wall_lj93.hpp"
#include "sempp/sim/schema.hpp"

namespace sempp {

struct NoiseDef {
  std::optional<double> temperature;  // K
  std::optional<double> diffusion;    // m^2/s
};

struct SystemDef {
  int dimension = 3;
  Box box{};
  NoiseDef noise;
  std::uint64_t seed = 1;
  double skin = 0.3;  // in units of the smallest r_eq
  double max_step_displacement = 0.5;  // in units of the smallest r_eq; 0: unchecked
};

struct CellTypeDef {
  std::string name;
  double radius = 10e-6;     // R_cell, m
  int elements = 1000;       // N
  double stiffness = 5e-3;   // kappa_0, N/m
  double viscosity = 5e-3;   // eta_0, N s/m
  double rho = 2.0;
  double alpha = 2.0;
  double lambda = 0.75;
  double inter_strength = 0.4;  // u0_inter / u0_intra
  double inter_alpha = 2.0;
  double cutoff = 2.5;          // r_c / r_eq
  double nucleus_drag = 50.0;   // nucleus drag / element drag
  double nucleus_r_min = 0.5;   // r_min / r_eq
  double nucleus_strength = 1.0;  // u0 of the nucleus law in its cell / the intra law's u0
};

struct HeterotypicDef {
  std::string type_a, type_b;
  double strength = 0.0;               // u0 / sqrt(u0_intra,a u0_intra,b)
  std::optional<double> alpha;
};

struct WallDef {
  std::string name;
  bool cylinder = false;  // false: a plane normal to `axis`; true: a cylinder along `axis`
  int axis = 2;
  double position = 0.0;  // plane, m
  int side = 1;           // plane: +1 elements above, -1 below
  Vec3 center{};          // cylinder: a point on its axis, m
  double radius = 0.0;    // cylinder, m (elements inside)
  potentials::Lj93Form form = potentials::Lj93Form::Lammps;
  double epsilon = 0.28;  // in u0_intra of `type`
  double sigma = 0.58;    // in r_eq of `type`
  double cutoff = 2.5;    // in r_eq of `type`
  std::string type;       // reference cell type for the units
};

enum class CellShape { Ball, Grow, Element };

struct CellDef {
  std::string type;
  Vec3 center{};
  CellShape shape = CellShape::Ball;
  std::optional<int> elements;  // default: the type's N
  double spacing = 0.95;        // r_eq, ball lattice spacing
  double jitter = 0.05;         // r_eq
};

struct LatticeDef {
  std::string type;
  std::string kind = "hexagonal";  // hexagonal, square (2D); cubic, fcc (3D)
  std::array<int, 3> count{1, 1, 1};
  double spacing = 20e-6;  // m, between cell centres
  Vec3 origin{};
  double jitter = 0.0;  // m, of cell centres
  CellShape shape = CellShape::Ball;
  std::optional<int> elements;
  double element_spacing = 0.95;  // r_eq
  double element_jitter = 0.05;   // r_eq
};

// Elements inside the slab min <= x[axis] <= max when a stage listing the constraint starts
// (optionally only those of the given cells) are held fixed during that stage.
struct ConstraintDef {
  std::string name;
  int axis = 2;
  double min = 0.0, max = 0.0;  // m
  std::vector<CellId> cells;    // empty: every cell
};

// Most steps a stage may have (2^53: counts exact in a double, far beyond a run that ends).
inline constexpr double kMaxStageSteps = 9007199254740992.0;

struct StageDef {
  std::string name;
  double duration = 0.0;  // s
  double dt = 1e-3;       // s
  std::optional<std::vector<std::string>> walls;  // active walls; default: all
  bool intra_cell_forces = true;                  // pair forces within cells
  bool inter_cell_forces = true;                  // pair forces between cells (adhesion)
  bool mechanics = true;                          // false: elements held where they are (Engine::hold_step)
  std::vector<std::string> constraints;           // active constraints
  NoiseDef noise;                                 // overrides the system's
  std::vector<std::string> processes;
  std::optional<double> frame_interval, observable_interval, checkpoint_interval;  // s
};

struct OutputDef {
  bool frames = true;
  double frame_interval = 10.0;       // s; 0: stage start and end only
  double observable_interval = 1.0;   // s
  double checkpoint_interval = 100.0; // s of simulated time; checkpoints also end every stage
};

// Values of a process's table ([processes.NAME]), already validated and with defaults.
using ProcessConfig = std::map<std::string, ParamValue>;

struct Scenario {
  SystemDef system;
  std::vector<CellTypeDef> types;
  std::vector<HeterotypicDef> heterotypic;
  std::vector<WallDef> walls;
  std::vector<ConstraintDef> constraints;
  std::vector<CellDef> cells;
  std::vector<LatticeDef> lattices;
  std::optional<std::string> initial_checkpoint;  // elements and cells loaded from another run
  std::vector<StageDef> stages;
  OutputDef output;
  std::map<std::string, ProcessConfig> processes;

  int type_index(const std::string& name) const;  // -1 if unknown
};

}  // namespace sempp
