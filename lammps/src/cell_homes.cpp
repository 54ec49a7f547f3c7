#include "cell_homes.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "exchange.hpp"
#include "modify.h"
#include "property_columns.hpp"
#include "update.h"

namespace sempp::lammps {

void declare_cell_fix(LAMMPS_NS::Fix& fix, int values) {
  fix.force_reneighbor = 1;
  fix.next_reneighbor = -1;
  fix.vector_flag = 1;
  fix.size_vector = values;
  fix.global_freq = 1;
  fix.extvector = 0;
}

using namespace LAMMPS_NS;

namespace {
constexpr int kPolymerizing = 1, kDepolymerizing = 2;
}

std::string cell_fix_problem(LAMMPS* lmp, int dim, std::size_t cell_types) {
  Atom* atom = lmp->atom;
  if (lmp->domain->dimension != dim)
    return "the scenario is " + std::to_string(dim) + "D, the LAMMPS domain " + std::to_string(lmp->domain->dimension) +
           "D";
  if (!atom->molecule_flag) return "needs molecule ids (atom_style molecular): a cell is a molecule";
  if (atom->ntypes > static_cast<int>(cell_types))
    return std::to_string(atom->ntypes) + " atom types, but the scenario has " + std::to_string(cell_types) +
           " cell types";
  if (lmp->modify->find_fix_by_style("sem/ramp") < 0) return "needs fix sem/ramp (it runs the phi ramps this fix starts)";
  for (const char* name : {"phi", "radius", "ramp_from", "ramp_to", "ramp_start", "ramp_duration"})
    if (!real_column(atom, name))
      return std::string("needs the per-atom value d_") + name +
             " (fix property/atom d_phi i_phistate d_radius d_ramp_from d_ramp_to d_ramp_start d_ramp_duration; "
             "see lammps/README.md)";
  if (!integer_column(atom, "phistate")) return "needs the per-atom value i_phistate (fix property/atom)";
  return "";
}

std::int64_t largest_tag(LAMMPS* lmp) {
  std::int64_t mine = 0, all = 0;
  for (int i = 0; i < lmp->atom->nlocal; ++i) mine = std::max<std::int64_t>(mine, lmp->atom->tag[i]);
  MPI_Allreduce(&mine, &all, 1, MPI_INT64_T, MPI_MAX, lmp->world);
  return all;
}

int largest_cell(LAMMPS* lmp) {
  int mine = -1, all = -1;
  for (int i = 0; i < lmp->atom->nlocal; ++i) mine = std::max(mine, static_cast<int>(lmp->atom->molecule[i]) - 1);
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MAX, lmp->world);
  return all;
}

std::map<int, std::vector<CellAtom>> gather_at_homes(LAMMPS* lmp, const std::function<bool(int)>& keep,
                                                     const std::function<double(int)>& value) {
  Atom* atom = lmp->atom;
  int ranks = 1;
  MPI_Comm_size(lmp->world, &ranks);
  const double* radius = real_column(atom, "radius");
  const int* state = integer_column(atom, "phistate");
  std::vector<std::vector<CellAtom>> outbox(ranks);
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!keep(i)) continue;
    const int c = static_cast<int>(atom->molecule[i]) - 1;
    CellAtom a{c, atom->type[i], atom->mask[i], state ? state[i] : 0, atom->tag[i], {}, radius ? radius[i] : 0.0,
               value ? value(i) : 0.0};
    lmp->domain->unmap(atom->x[i], atom->image[i], a.x);
    outbox[home_of(c, ranks)].push_back(a);
  }
  std::map<int, std::vector<CellAtom>> members;
  for (const auto& r : send_to_ranks(lmp->world, outbox)) members[r.value.cell].push_back(r.value);
  for (auto& [c, list] : members)
    std::sort(list.begin(), list.end(), [](const CellAtom& a, const CellAtom& b) { return a.tag < b.tag; });
  return members;
}

std::map<int, std::vector<CellAtom>> gather_at_homes(LAMMPS* lmp, const std::vector<int>& cells) {
  return gather_at_homes(lmp, [&](int i) {
    return std::binary_search(cells.begin(), cells.end(), static_cast<int>(lmp->atom->molecule[i]) - 1);
  });
}

std::map<int, AtomCount> home_cells(LAMMPS* lmp, const std::vector<bool>& types) {
  Atom* atom = lmp->atom;
  int ranks = 1;
  MPI_Comm_size(lmp->world, &ranks);
  const double* radius = real_column(atom, "radius");
  std::map<int, AtomCount> mine;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!types[atom->type[i] - 1]) continue;
    const int c = static_cast<int>(atom->molecule[i]) - 1;
    AtomCount& n = mine.try_emplace(c, AtomCount{c, atom->type[i] - 1, 0, 0}).first->second;
    ++n.atoms, n.sces += !(radius && radius[i] > 0.0);
  }
  std::vector<std::vector<AtomCount>> outbox(ranks);
  for (const auto& [c, n] : mine) outbox[home_of(c, ranks)].push_back(n);
  std::map<int, AtomCount> out;
  for (const auto& r : send_to_ranks(lmp->world, outbox)) {
    AtomCount& n = out.try_emplace(r.value.cell, AtomCount{r.value.cell, r.value.type, 0, 0}).first->second;
    n.atoms += r.value.atoms, n.sces += r.value.sces;
  }
  return out;
}

int insert_atoms(LAMMPS* lmp, const std::vector<NewAtom>& atoms, double t, std::int64_t& max_tag,
                 const std::string& who) {
  Atom* atom = lmp->atom;
  if (atoms.empty()) return atom->nlocal;
  max_tag = std::max(max_tag, largest_tag(lmp));
  std::string lines;
  char line[256];
  for (const NewAtom& a : atoms) {
    std::snprintf(line, sizeof line, "%lld %d %d %.17g %.17g %.17g\n", static_cast<long long>(++max_tag), a.cell + 1,
                  a.type, a.x[0], a.x[1], a.x[2]);
    lines += line;
  }
  const std::int64_t first_tag = max_tag - static_cast<std::int64_t>(atoms.size()) + 1;
  // A shrink-wrapped box is the one of the last reneighbor, and a parent may have moved past it
  // since: refit it to the atoms now, so that a copy on its parent lands inside.
  if (lmp->domain->nonperiodic == 2) lmp->domain->reset_box();
  // As fix deposit: the ghosts are dropped first (new atoms take their places; exchange and
  // borders follow the pre_exchange this runs in and rebuild them).
  if (atom->map_style != Atom::MAP_NONE) atom->map_clear();
  atom->nghost = 0;
  const int before = atom->nlocal;
  atom->data_atoms(static_cast<int>(atoms.size()), lines.data(), 0, 0, 0, 0, nullptr);
  int made = atom->nlocal - before, made_all = 0;
  MPI_Allreduce(&made, &made_all, 1, MPI_INT, MPI_SUM, lmp->world);
  if (made_all != static_cast<int>(atoms.size()))
    lmp->error->all(FLERR, who + ": " + std::to_string(atoms.size() - made_all) + " of " +
                               std::to_string(atoms.size()) + " new atoms fell outside the box at step " +
                               std::to_string(lmp->update->ntimestep) +
                               ": give the cells room (a larger box, or periodic boundaries)");
  double* phi = real_column(atom, "phi");  // looked up after data_atoms: the columns may have grown
  double* radius = real_column(atom, "radius");
  double* from = real_column(atom, "ramp_from");
  double* to = real_column(atom, "ramp_to");
  double* start = real_column(atom, "ramp_start");
  double* duration = real_column(atom, "ramp_duration");
  int* state = integer_column(atom, "phistate");
  if (!(phi && radius && from && to && start && duration && state))
    lmp->error->all(FLERR, who + ": needs the per-atom values of fix property/atom d_phi i_phistate d_radius "
                                 "d_ramp_from d_ramp_to d_ramp_start d_ramp_duration (see lammps/README.md)");
  for (int i = before; i < atom->nlocal; ++i) {
    const NewAtom& a = atoms[static_cast<std::size_t>(atom->tag[i] - first_tag)];
    atom->mask[i] = a.mask;
    radius[i] = a.radius;
    phi[i] = 0.0;
    state[i] = kPolymerizing, from[i] = 0.0, to[i] = 1.0, start[i] = t, duration[i] = a.ramp;
  }
  atom->natoms += static_cast<bigint>(atoms.size());
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  return before;
}

std::size_t apply_coupled_events(LAMMPS* lmp, const std::vector<NewAtom>& copies, const std::vector<Removal>& removals,
                                 double t, std::int64_t& max_tag, const std::string& who) {
  Atom* atom = lmp->atom;
  std::map<std::int64_t, double> removing;
  for (const Removal& r : gather_to_all(lmp->world, removals)) removing[r.tag] = r.ramp;
  double* phi = real_column(atom, "phi");
  double *from = real_column(atom, "ramp_from"), *to = real_column(atom, "ramp_to");
  double *start = real_column(atom, "ramp_start"), *duration = real_column(atom, "ramp_duration");
  int* state = integer_column(atom, "phistate");
  if (!removing.empty() && !(phi && from && to && start && duration && state))
    lmp->error->all(FLERR, who + ": needs the per-atom values of fix property/atom d_phi i_phistate d_radius "
                                 "d_ramp_from d_ramp_to d_ramp_start d_ramp_duration (see lammps/README.md)");
  for (int i = 0; i < atom->nlocal; ++i)
    if (const auto it = removing.find(atom->tag[i]); it != removing.end())
      state[i] = kDepolymerizing, from[i] = phi[i], to[i] = 0.0, start[i] = t, duration[i] = it->second;
  auto all = gather_to_all(lmp->world, copies);
  std::stable_sort(all.begin(), all.end(), [](const NewAtom& a, const NewAtom& b) { return a.cell < b.cell; });
  insert_atoms(lmp, all, t, max_tag, who);
  return all.size();
}

bigint first_step_at(LAMMPS* lmp, double t, double tol) {
  const double dt = lmp->update->dt;
  const bigint now = lmp->update->ntimestep;
  bigint step = std::max<bigint>(now + 1, static_cast<bigint>(std::ceil((t - tol) / dt)) + 1);
  while (static_cast<double>(step - 1) * dt < t - tol) ++step;
  while (step - 1 > now && static_cast<double>(step - 2) * dt >= t - tol) --step;
  return step;
}

}  // namespace sempp::lammps
