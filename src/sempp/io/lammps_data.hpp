#pragma once
// A native state as a LAMMPS data file (atom_style molecular) for sempp-lammps:
//   atom id = element id + 1, molecule id = cell id + 1, atom type = cell type + 1, x y z (m);
//   a Properties section for `fix ID all property/atom d_phi i_phistate d_radius ghost yes`
//   read by `read_data FILE fix ID NULL Properties`: phi, phi state (0 steady, 1 polymerizing,
//   2 depolymerizing) and nucleus radius (m; 0 for an SCE).
// Periodic axes keep the box; open axes get the elements' extent padded by `pad` (m) on both
// sides (LAMMPS boundary f or s there). 2D states are written with z in [-pad, pad].
#include <string>

#include "sempp/sim/engine.hpp"

namespace sempp::io {

std::string lammps_data(const Engine& e, const std::string& title, double pad);

}  // namespace sempp::io
