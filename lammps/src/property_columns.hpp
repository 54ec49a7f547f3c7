#pragma once
// The per-atom columns of fix property/atom that the sem styles read (lammps/README.md): d_NAME
// (real) and i_NAME (integer) vectors. Look them up at each use: they move when LAMMPS grows its
// per-atom arrays.
#include "atom.h"

namespace sempp::lammps {

// d_NAME, or null when there is none.
inline double* real_column(LAMMPS_NS::Atom* atom, const char* name) {
  int flag = 0, cols = 0;
  const int k = atom->find_custom(name, flag, cols);
  return k >= 0 && flag == 1 && cols == 0 ? atom->dvector[k] : nullptr;
}

// i_NAME, or null when there is none.
inline int* integer_column(LAMMPS_NS::Atom* atom, const char* name) {
  int flag = 0, cols = 0;
  const int k = atom->find_custom(name, flag, cols);
  return k >= 0 && flag == 0 && cols == 0 ? atom->ivector[k] : nullptr;
}

// The nucleus radius d_radius (> 0: a nucleus), or null: every atom an SCE.
inline const double* nucleus_radius(LAMMPS_NS::Atom* atom) { return real_column(atom, "radius"); }

}  // namespace sempp::lammps
