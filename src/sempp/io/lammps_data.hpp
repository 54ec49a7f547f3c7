#pragma once
// A native state as a LAMMPS data file (atom_style molecular) for sempp-lammps:
//   atom id = element id + 1, molecule id = cell id + 1, atom type = cell type + 1, x y z (m);
//   a Properties section for `fix ID all property/atom d_phi i_phistate d_radius d_ramp_from
//   d_ramp_to d_ramp_start d_ramp_duration ghost yes`, read by `read_data FILE fix ID NULL
//   Properties`: phi, phi state (0 steady, 1 polymerizing, 2 depolymerizing), nucleus radius (m;
//   0 for an SCE) and the phi ramp that fix sem/ramp advances (start in s on the LAMMPS clock,
//   whose 0 is this state's time). One fix for all seven: this LAMMPS reads only the first of
//   several fix sections of a data file.
// Periodic axes keep the box; open axes get the elements' extent padded by `pad` (m) on both
// sides (LAMMPS boundary f or s there). 2D states are written with z in [-pad, pad].
//
// Back: a snapshot of a LAMMPS text dump (`dump ID all custom N FILE id mol type x y z d_phi
// i_phistate d_radius`, the per-atom columns in any order, others ignored; without the last three
// every atom is a steady SCE at phi 1) becomes the elements and cells of a native state.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sempp/sim/simulation.hpp"

namespace sempp::io {

std::string lammps_data(const Engine& e, const std::string& title, double pad);

struct LammpsAtom {
  std::uint64_t id = 0, mol = 0;  // atom id = element id + 1, molecule id = cell id + 1
  int type = 0;                   // cell type + 1
  Vec3 x{};
  double phi = 1.0;
  int phi_state = 0;    // 0 steady, 1 polymerizing, 2 depolymerizing
  double radius = 0.0;  // > 0: a nucleus of this radius (m)
};

struct LammpsSnapshot {
  std::uint64_t timestep = 0;
  std::vector<LammpsAtom> atoms;  // sorted by id
};

// The snapshot at `timestep` (the last one if none is given). Errors name the file and line.
LammpsSnapshot read_lammps_dump(const std::string& text, const std::string& path, std::optional<std::uint64_t> timestep = {});

// A simulation of `scenario` without its own initial state (cells, lattices, initial checkpoint)
// whose elements (ids kept) and cells (ids kept; cells without atoms are created dead) are the
// snapshot's atoms. Drags come from the scenario's types (an SCE eta, a nucleus nucleus_drag x
// eta). An element still ramping keeps its phi and ramps on: polymerizing to max(1, phi),
// depolymerizing to 1 from above 1 (swelling reverted) or to 0 (its removal); a state loaded as a
// scenario's [initial] checkpoint completes such ramps at once, as it does for native states.
// Errors (InputError) name `path`.
std::unique_ptr<Simulation> simulation_from_lammps(const Scenario& scenario, const LammpsSnapshot& snapshot,
                                                   const std::string& path);

}  // namespace sempp::io
