#pragma once
// Registers sempp's styles (pair_style sem, fix sem/bd) into a LAMMPS instance's style maps:
// Debian's LAMMPS has no plugin loader, and its installed headers expose the maps.
namespace LAMMPS_NS {
class LAMMPS;
}

namespace sempp::lammps {

void register_styles(LAMMPS_NS::LAMMPS* lmp);

}  // namespace sempp::lammps
