#pragma once
// Per-cell work under domain decomposition, shared by fix sem/cycle and fix sem/migration: each
// cell (molecule m, cell id m - 1) has a home rank, id mod P, which alone decides for it.
//  - gather_at_homes: the atoms of chosen cells go to their homes (MPI_Alltoallv), in id order;
//  - insert_atoms: new atoms decided by the homes, the same list on every rank (in the order that
//    gives them ids: largest id ever used + 1, ...), each rank keeping those in its subdomain
//    (Atom::data_atoms, as read_data), with phi ramping 0 -> 1 from t.
// The cost follows the cells involved and the ranks holding their atoms, not cells x ranks.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lammps.h"

namespace sempp::lammps {

inline int home_of(int cell, int ranks) { return cell % ranks; }

// An atom of a cell, sent to the cell's home.
struct CellAtom {
  int cell, type, mask, state;  // state: i_phistate (0 steady, 1 polymerizing, 2 depolymerizing)
  std::int64_t tag;
  double x[3];  // unwrapped (m)
  double radius;  // d_radius (> 0: a nucleus)
};

// On each home, the atoms of its cells among `cells` (sorted ids), by cell, in atom id order.
std::map<int, std::vector<CellAtom>> gather_at_homes(LAMMPS_NS::LAMMPS* lmp, const std::vector<int>& cells);

// A copy of an atom at x (unwrapped), phi 0 -> 1 over `ramp` (s).
struct NewAtom {
  int cell, type, mask;
  double x[3];
  double radius, ramp;
};

// Inserts `atoms` (the same list on every rank) at time t (s, the sem/ramp clock) with ids
// max_tag + 1, ... (max_tag: the caller's largest id ever used, raised to the largest present
// first, so another fix's insertions are not reused); fails with a message naming `who` when one
// falls outside the box. Returns the local index of the first new atom on this rank (new atoms
// are [that, nlocal); their id order is the list's).
int insert_atoms(LAMMPS_NS::LAMMPS* lmp, const std::vector<NewAtom>& atoms, double t, std::int64_t& max_tag,
                 const std::string& who);

}  // namespace sempp::lammps
