#include "fix_sem_cycle.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <set>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "cell_homes.hpp"
#include "exchange.hpp"
#include "memory.h"
#include "modify.h"
#include "sempp/cell/anatomy.hpp"
#include "sempp/cell/growth.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/processes/cell_cycle.hpp"
#include "sempp/sim/processes/common.hpp"
#include "sempp/sim/simulation.hpp"
#include "property_columns.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;
using cell::PhaseAction;

namespace {

constexpr int kPolymerizing = 1, kDepolymerizing = 2;

// Decisions of the homes, applied by every rank to its own atoms.
struct Insertion {  // a copy of an atom at its position, phi 0 -> 1 over `ramp`
  int cell, seq, type, mask;
  double x[3];
  double radius, ramp;
};
struct Division {  // `mother` splits; its daughter (id assigned in order) starts with `timer`
  int mother;
  FixSemCycle::Timer timer;
};
struct Move {  // the atom goes to the daughter of `mother`
  int mother;
  std::int64_t tag;
};
struct Ramp {  // atom `tag` (phi set to phi0 first when >= 0), or else the SCEs of the cell not
               // being removed (`daughter`: of the daughter of `cell`), ramp to `to` over `duration`
  int cell, daughter;
  std::int64_t tag;
  double phi0, to, duration;
};
struct Release {  // the pair's cytokinesis ended: the spindle is gone
  int mother;
  std::int64_t a, b;
};

// The nuclei's drive: partial SCE sums and nuclei of each body, sent to its home, and the answer.
struct BodySum {
  int body, count;
  double x[3];
};
struct BodyNucleus {
  int body, cell, type;
  std::int64_t tag;
  double x[3];
  double radius, phi;
};
struct Drive {
  int body;
  double counter[3];  // on each of the body's SCEs
  std::int64_t tag[2];
  double f[2][3];     // on nuclei tag[0], tag[1] (tag 0: none)
};

void put(double* x, const Vec3& v) { x[0] = v.x, x[1] = v.y, x[2] = v.z; }

}  // namespace

FixSemCycle::FixSemCycle(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/cycle FILE");
  if (igroup != 0) fail("use the group all (cells are molecules of any group)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    const ProcessConfig& c = sc.processes.at("cell_cycle");  // defaults where FILE has no table
    settings_ = cell_cycle_settings(c);
    types_ = acting_types(c, sc, "cell_cycle");
    scaled_ = scaled_parameters(sc);
    if (settings_.growth_centre_fraction < 1.0)
      fail("processes.cell_cycle.growth_centre_fraction < 1 is not supported under LAMMPS (use 1)");
    seed_ = sc.system.seed;
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  declare_cell_fix(*this, 3 + static_cast<int>(settings_.model.phases.size()));
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; ++i) drive_[i][0] = drive_[i][1] = drive_[i][2] = 0.0;
}

FixSemCycle::~FixSemCycle() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(drive_);
}

void FixSemCycle::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/cycle: ") + message); }

int FixSemCycle::setmask() { return FixConst::PRE_EXCHANGE | FixConst::POST_FORCE; }

void FixSemCycle::bind_columns() {
  auto column = [&](const char* name, int want) -> void* {
    void* found = want ? static_cast<void*>(real_column(atom, name)) : static_cast<void*>(integer_column(atom, name));
    if (!found)
      fail(std::string("needs the per-atom value ") + (want ? "d_" : "i_") + name +
           " (fix property/atom d_phi i_phistate d_radius d_ramp_from d_ramp_to d_ramp_start d_ramp_duration; "
           "see lammps/README.md)");
    return found;
  };
  phi_ = static_cast<double*>(column("phi", 1));
  radius_ = static_cast<double*>(column("radius", 1));
  from_ = static_cast<double*>(column("ramp_from", 1));
  to_ = static_cast<double*>(column("ramp_to", 1));
  ramp_start_ = static_cast<double*>(column("ramp_start", 1));
  ramp_duration_ = static_cast<double*>(column("ramp_duration", 1));
  state_ = static_cast<int*>(column("phistate", 0));
}

void FixSemCycle::init() {
  if (const std::string why = cell_fix_problem(lmp, dim_, types_.size()); !why.empty()) fail(why);
  if (atom->map_style == Atom::MAP_NONE) fail("needs the atom map (atom_modify map array or hash)");
  bind_columns();
}

// t of the step being taken (LAMMPS counts steps from 1, the native clock from 0).
double FixSemCycle::now() const { return static_cast<double>(update->ntimestep - 1) * update->dt; }

int FixSemCycle::home(int cell) const { return home_of(cell, comm->nprocs); }

int FixSemCycle::body(int cell) const {
  const auto it = body_of_.find(cell);
  return it == body_of_.end() ? cell : it->second;
}

// The first run: every home learns its cells (molecules of cycling types) and the largest ids;
// the cycle begins at the run's first step, as the native process at its stage's start.
void FixSemCycle::setup(int) {
  if (started_) {
    schedule_next_event();
    return;
  }
  started_ = true;
  bind_columns();
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->molecule[i] < 1)
      fail("atom " + std::to_string(atom->tag[i]) + " has no molecule id: every atom belongs to a cell");
  max_tag_ = largest_tag(lmp);
  max_cell_ = largest_cell(lmp);
  const std::map<int, AtomCount> cells = home_cells(lmp, types_);  // the cycling cells this rank is home to
  // growth_target = type: twice the SCEs of the type's first cell (lowest id) at the cycle's start.
  std::vector<AtomCount> firsts;
  for (const auto& [c, n] : cells)
    if (std::none_of(firsts.begin(), firsts.end(), [&](const AtomCount& f) { return f.type == n.type; }))
      firsts.push_back(n);
  reference_.assign(types_.size(), 0);
  std::vector<int> first_cell(types_.size(), std::numeric_limits<int>::max());
  for (const AtomCount& f : gather_to_all(world, firsts))
    if (f.cell < first_cell[f.type]) first_cell[f.type] = f.cell, reference_[f.type] = f.sces;
  // Every cycling cell begins the cycle at the run's first step (phase -1 ends then).
  const double t = static_cast<double>(update->ntimestep) * update->dt;
  for (const auto& [c, n] : cells) {
    Timer& tr = timers_[c];
    tr.start = tr.born = t;
  }
  schedule_next_event();
}

void FixSemCycle::schedule_next_event() {
  const double dt = update->dt;
  double t_next = std::numeric_limits<double>::infinity();
  for (const auto& [c, tr] : timers_) t_next = std::min({t_next, cell::phase_end(tr), cell::next_copy(settings_.model, tr)});
  bigint step = std::numeric_limits<bigint>::max();
  if (std::isfinite(t_next)) {  // the first step n with t = (n - 1) dt >= t_next - 1e-9
    step = std::max<bigint>(update->ntimestep + 1, static_cast<bigint>(std::ceil((t_next - 1e-9) / dt)) + 1);
    while (static_cast<double>(step - 1) * dt < t_next - 1e-9) ++step;
    while (step - 1 > update->ntimestep && static_cast<double>(step - 2) * dt >= t_next - 1e-9) --step;
  }
  bigint first = 0;
  MPI_Allreduce(&step, &first, 1, MPI_LMP_BIGINT, MPI_MIN, world);
  next_event_ = first == std::numeric_limits<bigint>::max() ? -1 : first;
  next_reneighbor = next_event_;
}

void FixSemCycle::pre_exchange() {
  if (update->ntimestep != next_event_) return;
  process_events(now());
  schedule_next_event();
}

// One event step: growth insertions due and phases ending, as the native process's step.
void FixSemCycle::process_events(double t) {
  bind_columns();
  const Box box = unwrapped_box(dim_);
  // 1. The homes' due cells; every rank sends the atoms of those cells to their homes.
  std::vector<int> due_here;
  for (const auto& [c, tr] : timers_)
    if (cell::due(cell::next_copy(settings_.model, tr), t) || cell::due(cell::phase_end(tr), t)) due_here.push_back(c);
  std::vector<int> due = gather_to_all(world, due_here);
  std::sort(due.begin(), due.end());
  std::map<int, std::vector<CellAtom>> members = gather_at_homes(lmp, due);  // by cell, in id order

  // 2. The homes decide.
  std::vector<Insertion> insertions;
  std::vector<Division> divisions;
  std::vector<Move> moves;
  std::vector<Ramp> ramps;
  std::vector<Release> releases;
  for (const int c : due_here) {
    Timer& tr = timers_.at(c);
    const std::vector<CellAtom>& atoms = members[c];
    int seq = 0;
    auto copy_of = [&](const CellAtom& a, double ramp) {
      Insertion in{c, seq++, a.type, a.mask, {a.x[0], a.x[1], a.x[2]}, a.radius, ramp};
      insertions.push_back(in);
    };
    // Growth (I): a random SCE not being removed is duplicated at its position, phi over T_I / n.
    if (cell::due(cell::next_copy(settings_.model, tr), t)) {
      std::vector<const CellAtom*> pool;
      for (const CellAtom& a : atoms)
        if (a.radius <= 0.0 && a.state != kDepolymerizing) pool.push_back(&a);
      if (!pool.empty()) {
        const auto step = static_cast<std::uint64_t>(update->ntimestep - 1);
        copy_of(*pool[cell::growth_pick(seed_, step, static_cast<std::uint64_t>(c), pool.size())],
                cell::copy_interval(tr));
        ++tr.grown;
      }
    }
    if (!cell::due(cell::phase_end(tr), t)) continue;
    // The phase ends: the next begins.
    const cell::PhaseEntry entry = cell::enter_next_phase(settings_.model, tr, t, seed_, static_cast<std::uint64_t>(c));
    if (entry.released[1] != 0)
      releases.push_back({c, static_cast<std::int64_t>(entry.released[0]), static_cast<std::int64_t>(entry.released[1])});
    std::vector<Vec3> sces;
    const CellAtom* nucleus = nullptr;
    for (const CellAtom& a : atoms)
      if (a.radius > 0.0) nucleus = &a;
      else sces.push_back(vec(a.x));
    switch (entry.action) {
      case PhaseAction::Rest: break;
      case PhaseAction::Grow:
        cell::start_growth(tr, static_cast<std::uint32_t>(sces.size()),
                           atoms.empty() ? 0 : reference_[atoms.front().type - 1], settings_.to_type);
        break;
      case PhaseAction::Mitosis: {
        if (!nucleus)
          error->one(FLERR, "fix sem/cycle: cell " + std::to_string(c) +
                                " enters mitosis without a nucleus (an atom of its molecule with d_radius > 0)");
        ramps.push_back({c, 0, nucleus->tag, 0.0, 1.0, tr.duration});
        copy_of(*nucleus, tr.duration);
        tr.first_nucleus = static_cast<ElementId>(nucleus->tag);  // the copy, the second pole: with the insertions
        tr.spindle_axis = cell::spindle_axis(cell::fit_shape(sces, box), dim_, seed_, tr, static_cast<std::uint64_t>(c));
        ramps.push_back({c, 0, 0, -1.0, settings_.swelling, tr.duration});
        break;
      }
      case PhaseAction::Cytokinesis: {
        const CellAtom *a = nullptr, *b = nullptr;
        std::vector<const CellAtom*> sce_atoms;
        for (const CellAtom& x : atoms) {
          if (static_cast<ElementId>(x.tag) == tr.first_nucleus) a = &x;
          else if (static_cast<ElementId>(x.tag) == tr.second_nucleus) b = &x;
          if (x.radius <= 0.0) sce_atoms.push_back(&x);
        }
        if (!a || !b) error->one(FLERR, "fix sem/cycle: cell " + std::to_string(c) + " lost a nucleus in mitosis");
        std::vector<Vec3> to_a, to_b;
        for (const CellAtom* x : sce_atoms) to_a.push_back(vec(x->x) - vec(a->x)), to_b.push_back(vec(x->x) - vec(b->x));
        const double link = cell::division_link(settings_.swelling, scaled_[a->type - 1].r_eq);
        const auto side = cell::split_mother(to_a, to_b, link, settings_.min_daughter_fraction);
        moves.push_back({c, b->tag});
        for (std::size_t k = 0; k < sce_atoms.size(); ++k)
          if (side[k]) moves.push_back({c, sce_atoms[k]->tag});
        divisions.push_back({c, cell::divide(tr, t)});
        ramps.push_back({c, 0, 0, -1.0, 1.0, tr.duration});
        ramps.push_back({c, 1, 0, -1.0, 1.0, tr.duration});
        break;
      }
    }
  }

  // 3. Every rank: the decisions in cell order (ids follow from it, whatever the rank count).
  auto by_cell = [](auto key) { return [key](const auto& x, const auto& y) { return key(x) < key(y); }; };
  auto all_insertions = gather_to_all(world, insertions);
  std::sort(all_insertions.begin(), all_insertions.end(),
            by_cell([](const Insertion& x) { return std::pair{x.cell, x.seq}; }));
  auto all_divisions = gather_to_all(world, divisions);
  std::sort(all_divisions.begin(), all_divisions.end(), by_cell([](const Division& x) { return x.mother; }));
  const auto all_moves = gather_to_all(world, moves);
  const auto all_ramps = gather_to_all(world, ramps);
  const auto all_releases = gather_to_all(world, releases);

  std::map<int, int> daughter_of;
  for (const Division& d : all_divisions) {
    const int daughter = ++max_cell_;
    daughter_of[d.mother] = daughter;
    body_of_[daughter] = d.mother;
    if (home(daughter) == comm->me) timers_[daughter] = d.timer;
  }
  divisions_ += static_cast<double>(all_divisions.size());
  std::map<std::int64_t, int> move_to;
  for (const Move& m : all_moves) move_to[m.tag] = daughter_of.at(m.mother);
  std::set<std::int64_t> released;
  for (const Release& r : all_releases) {
    released.insert(r.a), released.insert(r.b);
    for (auto it = body_of_.begin(); it != body_of_.end();) it = it->second == r.mother ? body_of_.erase(it) : std::next(it);
  }
  for (int i = 0; i < atom->nlocal; ++i) {
    if (const auto it = move_to.find(atom->tag[i]); it != move_to.end()) atom->molecule[i] = it->second + 1;
    if (released.count(atom->tag[i])) drive_[i][0] = drive_[i][1] = drive_[i][2] = 0.0;
  }

  // Insertions: ids max + 1, ... in cell order; each rank keeps those in its subdomain.
  if (!all_insertions.empty()) {
    std::vector<NewAtom> atoms;
    for (const Insertion& in : all_insertions)
      atoms.push_back({in.cell, in.type, in.mask, {in.x[0], in.x[1], in.x[2]}, in.radius, in.ramp});
    const int first = insert_atoms(lmp, atoms, t, max_tag_, "fix sem/cycle");
    const std::int64_t first_tag = max_tag_ - static_cast<std::int64_t>(atoms.size()) + 1;
    for (std::size_t k = 0; k < atoms.size(); ++k)
      if (atoms[k].radius > 0.0 && home(atoms[k].cell) == comm->me)
        timers_.at(atoms[k].cell).second_nucleus = static_cast<ElementId>(first_tag + static_cast<std::int64_t>(k));
    bind_columns();  // the columns may have grown
    for (int i = first; i < atom->nlocal; ++i) drive_[i][0] = drive_[i][1] = drive_[i][2] = 0.0;
    inserted_ += static_cast<double>(atoms.size());
  }

  // Ramps (after the insertions: a copy made this step in a cell entering mitosis swells too, as natively).
  auto start_ramp = [&](int i, double to, double duration) {
    state_[i] = kPolymerizing, from_[i] = phi_[i], to_[i] = to, ramp_start_[i] = t, ramp_duration_[i] = duration;
    if (duration <= 0.0) phi_[i] = to;
  };
  std::map<std::int64_t, const Ramp*> atom_ramps;
  std::map<int, const Ramp*> cell_ramps;
  for (const Ramp& r : all_ramps)
    if (r.tag != 0) atom_ramps[r.tag] = &r;
    else cell_ramps[r.daughter ? daughter_of.at(r.cell) : r.cell] = &r;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (const auto it = atom_ramps.find(atom->tag[i]); it != atom_ramps.end()) {
      if (it->second->phi0 >= 0.0) phi_[i] = it->second->phi0;
      start_ramp(i, it->second->to, it->second->duration);
      continue;
    }
    const auto it = cell_ramps.find(static_cast<int>(atom->molecule[i]) - 1);
    if (it != cell_ramps.end() && radius_[i] <= 0.0 && state_[i] != kDepolymerizing)
      start_ramp(i, it->second->to, it->second->duration);
  }
}

void FixSemCycle::post_force(int) {
  const auto every = std::max<bigint>(1, std::llround(cell::kDriveInterval / update->dt));
  if ((update->ntimestep - 1) % every == 0) refresh_drive();
  double** f = atom->f;
  for (int i = 0; i < atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) f[i][a] += drive_[i][a];
}

// The nuclei's drive (the native process's drive_nuclei): SCE centroids of every body (a cell, or
// a dividing pair) and its nuclei at the body's home, forces back to the ranks holding its atoms.
void FixSemCycle::refresh_drive() {
  bind_columns();
  const Box box = unwrapped_box(dim_);
  std::map<int, BodySum> sums;
  std::vector<std::vector<BodyNucleus>> nuclei_out(comm->nprocs);
  for (int i = 0; i < atom->nlocal; ++i) {
    const int c = static_cast<int>(atom->molecule[i]) - 1, b = body(c);
    double x[3];
    domain->unmap(atom->x[i], atom->image[i], x);
    if (radius_[i] > 0.0) {
      nuclei_out[home(b)].push_back({b, c, atom->type[i], atom->tag[i], {x[0], x[1], x[2]}, radius_[i], phi_[i]});
      continue;
    }
    BodySum& s = sums.try_emplace(b, BodySum{b, 0, {0.0, 0.0, 0.0}}).first->second;
    ++s.count;
    for (int a = 0; a < 3; ++a) s.x[a] += x[a];
  }
  std::vector<std::vector<BodySum>> sums_out(comm->nprocs);
  for (const auto& [b, s] : sums) sums_out[home(b)].push_back(s);
  const auto got_sums = send_to_ranks(world, sums_out);
  const auto got_nuclei = send_to_ranks(world, nuclei_out);
  struct Gathered {
    int count = 0;
    Vec3 sum{};
    std::vector<BodyNucleus> nuclei;
    std::set<int> ranks;
  };
  std::map<int, Gathered> bodies;
  for (const auto& r : got_sums) {
    Gathered& g = bodies[r.value.body];
    g.count += r.value.count, g.sum += vec(r.value.x), g.ranks.insert(r.from);
  }
  for (const auto& r : got_nuclei) {
    Gathered& g = bodies[r.value.body];
    g.nuclei.push_back(r.value), g.ranks.insert(r.from);
  }
  std::vector<std::vector<Drive>> replies(comm->nprocs);
  for (auto& [b, g] : bodies) {
    const auto it = timers_.find(b);
    if (it == timers_.end()) continue;
    const Timer& tr = it->second;
    std::sort(g.nuclei.begin(), g.nuclei.end(), [](const BodyNucleus& x, const BodyNucleus& y) { return x.tag < y.tag; });
    Drive d{b, {0.0, 0.0, 0.0}, {0, 0}, {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}};
    Vec3 total{};
    const BodyNucleus* own = nullptr;
    for (const BodyNucleus& n : g.nuclei)
      if (n.cell == b) own = &n;
    if (g.count > 0 && own && tr.phase >= 0) {
      const Vec3 centroid = (1.0 / g.count) * g.sum;
      const potentials::ScaledParams& p = scaled_[own->type - 1];
      if (cell::spindle_drives(settings_.model, tr)) {
        const BodyNucleus *na = nullptr, *nb = nullptr;
        for (const BodyNucleus& n : g.nuclei) {
          if (static_cast<ElementId>(n.tag) == tr.first_nucleus) na = &n;
          if (static_cast<ElementId>(n.tag) == tr.second_nucleus) nb = &n;
        }
        if (na && nb) {
          const auto f = cell::spindle_forces(box, centroid, {vec(na->x), na->radius, na->phi},
                                              {vec(nb->x), nb->radius, nb->phi}, tr.spindle_axis,
                                              settings_.spindle_force, p.u0, p.r_eq);
          d.tag[0] = na->tag, d.tag[1] = nb->tag;
          put(d.f[0], f[0]), put(d.f[1], f[1]);
          total = f[0] + f[1];
        }
      } else if (settings_.centering_force > 0.0) {
        const Vec3 f =
            cell::centering_force(box, centroid, vec(own->x), own->radius, settings_.centering_force, p.u0, p.r_eq);
        d.tag[0] = own->tag;
        put(d.f[0], f);
        total = f;
      }
    }
    if (g.count > 0) put(d.counter, (-1.0 / g.count) * total);
    for (const int r : g.ranks) replies[r].push_back(d);
  }
  std::map<int, Drive> drive_of;
  std::map<std::int64_t, Vec3> nucleus_force;
  for (const auto& r : send_to_ranks(world, replies)) {
    drive_of[r.value.body] = r.value;
    for (int k = 0; k < 2; ++k)
      if (r.value.tag[k] != 0) nucleus_force[r.value.tag[k]] = vec(r.value.f[k]);
  }
  for (int i = 0; i < atom->nlocal; ++i) {
    if (radius_[i] > 0.0) {
      if (const auto it = nucleus_force.find(atom->tag[i]); it != nucleus_force.end()) put(drive_[i], it->second);
      continue;
    }
    const auto it = drive_of.find(body(static_cast<int>(atom->molecule[i]) - 1));
    if (it != drive_of.end()) put(drive_[i], vec(it->second.counter));
  }
}

// [0] divisions, [1] atoms inserted, [2] cells in the cycle, [3 + k] cells in phase k.
double FixSemCycle::compute_vector(int n) {
  if (n < 2) return n == 0 ? divisions_ : inserted_;
  double mine = 0.0, all = 0.0;
  for (const auto& [c, tr] : timers_) mine += n == 2 || tr.phase == n - 3;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixSemCycle::memory_usage() { return 3.0 * sizeof(double) * atom->nmax; }

void FixSemCycle::grow_arrays(int nmax) { memory->grow(drive_, nmax, 3, "sem/cycle:drive"); }

void FixSemCycle::copy_arrays(int i, int j, int) {
  for (int a = 0; a < 3; ++a) drive_[j][a] = drive_[i][a];
}

int FixSemCycle::pack_exchange(int i, double* buf) {
  for (int a = 0; a < 3; ++a) buf[a] = drive_[i][a];
  return 3;
}

int FixSemCycle::unpack_exchange(int i, double* buf) {
  for (int a = 0; a < 3; ++a) drive_[i][a] = buf[a];
  return 3;
}

}  // namespace sempp::lammps
