#pragma once
// The creep test between two plates (Sec. 4.1, Figs. 9-11): when the first stage listing `creep`
// starts, the SCEs within `layer` of the lowest and of the highest one along `axis` are tagged;
// in every stage listing it the bottom layer is held fixed and the top layer moves as one rigid
// plate (flag::kPlate: each element with the mean force f^ plus its load share), loaded with the
// stress `stress` in the `loaded_stages` and unloaded otherwise. Observables: strain (from the
// height when the load is first applied), height, layer positions, stress, load, rupture.
#include <optional>
#include <string>
#include <vector>

#include "sempp/rheology/plates.hpp"
#include "sempp/sim/process.hpp"

namespace sempp {

ProcessInfo creep_process_info();

// A [processes.creep] table (validated, defaults filled) of a scenario of `dimension`, as the native
// process and fix sem/plate read it. InputError naming the key for an axis the dimension lacks or
// rule = "force" without `force`. The defaults are the keys' (creep_process_info), none here.
struct CreepSettings {
  int axis = 0;                         // 0, 1, 2: x, y, z
  rheology::LoadRule rule = rheology::LoadRule::Plate;
  double stress = 0.0;                  // sigma (Pa)
  double force = 0.0;                   // N per top-layer element (rule = "force"), on the layer ("total")
  bool extent_strain = false;           // strain = "extent": L = max - min of all elements along the axis
  std::optional<double> layer;          // m; not given: r_eq
  double link = 0.0;                    // r_eq
  std::vector<std::string> loaded_stages;
  double check_interval = 0.0;          // s
  double min_piece = 0.0;
  double flow_ratio = 0.0;
};
CreepSettings creep_settings(const ProcessConfig& c, int dimension);

}  // namespace sempp
