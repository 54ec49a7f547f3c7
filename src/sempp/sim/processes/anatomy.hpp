#pragma once
// Cell anatomy processes (Sec. 2.2): membrane detection, density, polarity, and the nucleus
// element. Each recomputes its fields every `interval` seconds of its stages (0: every step).
#include <vector>

#include "sempp/cell/anatomy.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo membrane_process_info();
ProcessInfo density_process_info();
ProcessInfo polarity_process_info();
ProcessInfo nucleus_process_info();

// The detection parameters of a [processes.membrane] table (validated, defaults filled) for cell
// types with the scaled parameters `scaled` (radii in m); InputError naming the key otherwise.
cell::MembraneParams membrane_params(const ProcessConfig& c, const Scenario& sc,
                                     const std::vector<potentials::ScaledParams>& scaled);

// A [processes.polarity] table (validated, defaults filled) for a `dimension`-D scenario.
struct PolaritySettings {
  double interval = 0.0;               // s between evaluations (0: every step)
  bool imposed = false;                // `direction` with rotational noise, else the shape's major axis
  Vec3 direction{};                    // unit
  double rotational_diffusion = 0.0;   // D_r (rad^2/s)
  bool in_plane = false;               // 3D: the imposed polarity rotates about z only
};
PolaritySettings polarity_settings(const ProcessConfig& c, int dimension);

// A [processes.nucleus] table (validated, defaults filled), as the nucleus process and fix
// sem/nucleus read it: cell::plan_nucleus's fraction and radius (0: from the cell's size), the ramp.
struct NucleusSettings {
  double volume_fraction = 0.0;  // f
  double ramp = 0.0;             // T_p (s)
  double radius = 0.0;           // R_nuc (m); 0 when not given
};
NucleusSettings nucleus_settings(const ProcessConfig& c);

// One evaluation of a cell's polarity from its previous one and its fitted shape (Sec. 2.2.2):
// imposed, the direction (at the first evaluation) turned by rotational diffusion over dt (s) with
// the normals of `noise`; else the shape's major axis oriented like the previous polarity.
Vec3 next_polarity(const PolaritySettings& s, Vec3 previous, const cell::Shape& shape, const rng::Key& noise,
                   double dt, int dimension);

}  // namespace sempp
