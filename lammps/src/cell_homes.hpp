#pragma once
// Per-cell work under domain decomposition, shared by the fixes that change cells' atoms (sem/cycle,
// sem/migration, sem/remodeling, sem/growth, sem/nucleus): each cell (molecule m, cell id m - 1)
// has a home rank, id mod P, which alone decides for it.
//  - home_cells: the homes learn their cells and their atom counts;
//  - gather_at_homes: the atoms of chosen cells go to their homes (MPI_Alltoallv), in id order;
//  - insert_atoms: new atoms decided by the homes, the same list on every rank (in the order that
//    gives them ids: largest id ever used + 1, ...), each rank keeping those in its subdomain
//    (Atom::data_atoms, as read_data), with phi ramping 0 -> 1 from t;
//  - apply_coupled_events: the copies and removals of remodeling events (migration, density-aware
//    remodeling), decided at the homes, carried out by every rank.
// The atoms sent follow the cells involved; the decisions go to every rank (data_atoms needs them
// there), a few dozen bytes per cell and event.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fix.h"
#include "lammps.h"
#include "lmptype.h"
#include "sempp/core/box.hpp"
#include "sempp/core/vec.hpp"

namespace sempp::lammps {

inline int home_of(int cell, int ranks) { return cell % ranks; }

// What a fix that changes cells' atoms declares to LAMMPS: it forces reneighboring at the steps it
// sets in next_reneighbor (none yet), and it has a global vector of `values` intensive entries.
void declare_cell_fix(LAMMPS_NS::Fix& fix, int values);

// The homes' geometry is on unwrapped coordinates (CellAtom::x): no minimum images.
inline Box unwrapped_box(int dim) {
  Box b;
  b.dim = dim;
  return b;
}
inline Vec3 vec(const double* x) { return {x[0], x[1], x[2]}; }

// Why a fix that changes cells' atoms cannot run, or "" when it can: the LAMMPS domain must be
// `dim`-D, atoms need molecule ids (a cell is a molecule), atom types at most the scenario's
// `cell_types`, fix sem/ramp defined (it runs the phi ramps) and the property/atom columns.
std::string cell_fix_problem(LAMMPS_NS::LAMMPS* lmp, int dim, std::size_t cell_types);

// The largest atom id and the largest cell id (molecule - 1) present, all ranks together.
std::int64_t largest_tag(LAMMPS_NS::LAMMPS* lmp);
int largest_cell(LAMMPS_NS::LAMMPS* lmp);

// An atom of a cell, sent to the cell's home.
struct CellAtom {
  int cell, type, mask, state;  // state: i_phistate (0 steady, 1 polymerizing, 2 depolymerizing)
  std::int64_t tag;
  double x[3];  // unwrapped (m)
  double radius;  // d_radius (> 0: a nucleus)
  double value;   // what the gathering fix asked for (0 unless it did)
};

// On each home, the atoms of its cells that the ranks keep (local atoms i with keep(i)), by cell,
// in atom id order; with `value`, CellAtom::value = value(i).
std::map<int, std::vector<CellAtom>> gather_at_homes(LAMMPS_NS::LAMMPS* lmp, const std::function<bool(int)>& keep,
                                                     const std::function<double(int)>& value = {});
// The atoms of the cells `cells` (sorted ids: the same list on every rank).
std::map<int, std::vector<CellAtom>> gather_at_homes(LAMMPS_NS::LAMMPS* lmp, const std::vector<int>& cells);

// The cells this rank is home to among the molecules with atoms of the types `types` (atom type
// - 1 -> wanted), with their cell type (atom type - 1) and their numbers of atoms and of SCEs
// (d_radius = 0), all ranks together.
struct AtomCount {
  int cell, type;
  std::uint32_t atoms, sces;
};
std::map<int, AtomCount> home_cells(LAMMPS_NS::LAMMPS* lmp, const std::vector<bool>& types);

// A new atom at x (unwrapped: a copy of an SCE, or a nucleus when radius > 0), phi 0 -> 1 over
// `ramp` (s).
struct NewAtom {
  int cell, type, mask;
  double x[3];
  double radius, ramp;
};

// Inserts `atoms` (the same list on every rank) at time t (s, the sem/ramp clock) with ids
// max_tag + 1, ... (max_tag: the caller's largest id ever used, raised to the largest present
// first, so another fix's insertions are not reused); fails with a message naming `who` when one
// falls outside the box. Returns the local index of the first new atom on this rank (new atoms
// are [that, nlocal); their id order is the list's). Call it from pre_exchange: it drops the
// ghosts (as fix deposit), so a fix reading ghosts on the same step must read them before
// (post_integrate).
int insert_atoms(LAMMPS_NS::LAMMPS* lmp, const std::vector<NewAtom>& atoms, double t, std::int64_t& max_tag,
                 const std::string& who);

// The removal of atom `tag`: phi ramps from its value to 0 over `ramp` (s); fix sem/ramp deletes it.
struct Removal {
  std::int64_t tag;
  double ramp;
};

// Every rank: the homes' coupled events (each home passes its own): the removals begun on the
// atoms it holds, then the copies inserted in cell order (their ids follow from it, whatever the
// rank count). Returns the number of copies, all ranks together.
std::size_t apply_coupled_events(LAMMPS_NS::LAMMPS* lmp, const std::vector<NewAtom>& copies,
                                 const std::vector<Removal>& removals, double t, std::int64_t& max_tag,
                                 const std::string& who);

// The first step n after the current one whose time (n - 1) dt reaches t, less tol (s).
LAMMPS_NS::bigint first_step_at(LAMMPS_NS::LAMMPS* lmp, double t, double tol);

// Events k = 1, 2, ... of every cell at start + k interval (the native processes' event clock).
struct EventSchedule {
  double start = 0.0, interval = 1.0;  // s
  std::uint32_t done = 0;              // events so far
  LAMMPS_NS::bigint next_step(LAMMPS_NS::LAMMPS* lmp) const {
    return first_step_at(lmp, start + (done + 1) * interval, 1e-9 * interval);
  }
};

}  // namespace sempp::lammps
