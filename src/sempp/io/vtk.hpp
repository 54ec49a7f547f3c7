#pragma once
// VTK XML PolyData frames (.vtp, raw binary appended data, UInt64 headers) and the ParaView
// collection file (.pvd) that lists them with their times.
#include <string>
#include <utility>
#include <vector>

#include "sempp/sim/simulation.hpp"

namespace sempp::io {

// One frame: every live element as a vertex with point data id, cell, type, kind (0 SCE,
// 1 nucleus), phi, radius (nucleus radius, 0 for SCEs), and where their processes run membrane
// (0/1) and normal, polar_distance (m), density_int and density_ext, phase (the cell's cycle
// phase index, -1 outside the cycle), a, f, b (the cell's juxtacrine species, molecules); field
// data TimeValue (s).
// Positions are wrapped into the periodic box.
std::string vtp_frame(const Simulation& sim);

// A .pvd collection of (time, file) entries.
std::string pvd_collection(const std::vector<std::pair<double, std::string>>& frames);

}  // namespace sempp::io
