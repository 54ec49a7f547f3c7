#include "fix_sem_migration.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "exchange.hpp"
#include "property_columns.hpp"
#include "sempp/cell/remodeling.hpp"
#include "sempp/io/scenario_file.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

namespace {

constexpr int kSteady = 0;

// A rank's partial shape sums of one cell, sent to its home.
struct CellSums {
  int cell;
  cell::ShapeSums sums;
};

}  // namespace

FixSemMigration::FixSemMigration(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/migration FILE");
  if (igroup != 0) fail("use the group all (cells are molecules of any group)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    polarity_ = polarity_settings(sc.processes.at("polarity"), sc.system.dimension);
    migration_ = migration_settings(sc.processes.at("migration"), sc);
    seed_ = sc.system.seed;
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  declare_cell_fix(*this, 5);
}

void FixSemMigration::fail(const std::string& message) {
  error->all(FLERR, std::string("fix sem/migration: ") + message);
}

int FixSemMigration::setmask() { return FixConst::POST_INTEGRATE | FixConst::PRE_EXCHANGE; }

void FixSemMigration::init() {
  if (const std::string why = cell_fix_problem(lmp, dim_, migration_.types.size()); !why.empty()) fail(why);
}

// Whether local atom i belongs to a migrating cell: of a migrating type and present at the first
// setup (cells made later have larger ids). Every rank decides it alone: no list of cells travels.
bool FixSemMigration::migrates(int i) const {
  return migration_.types[atom->type[i] - 1] && static_cast<int>(atom->molecule[i]) - 1 <= last_cell_;
}

// t of the step being taken (LAMMPS counts steps from 1, the native clock from 0).
double FixSemMigration::now() const { return static_cast<double>(update->ntimestep - 1) * update->dt; }

// The first run: the homes learn their migrating cells and their centroids; the polarity is first
// evaluated at the run's first step, the first event falls one interval later.
void FixSemMigration::setup(int) {
  if (!started_) {
    started_ = true;
    first_step_ = update->ntimestep + 1;
    events_.start = static_cast<double>(update->ntimestep) * update->dt;
    events_.interval = migration_.interval;
    polarity_every_ = std::max<bigint>(1, std::llround(polarity_.interval / update->dt));
    max_tag_ = largest_tag(lmp);
    last_cell_ = largest_cell(lmp);
    for (const auto& [c, count] : home_cells(lmp, migration_.types)) tracks_[c];
    for (const auto& [c, shape] : home_shapes()) tracks_[c].origin = tracks_[c].last = shape.centroid;
  }
  schedule_next_event();
}

// The shapes of the migrating cells on their homes, from the partial sums of the ranks holding
// their SCEs.
std::map<int, cell::Shape> FixSemMigration::home_shapes() {
  const Box box = unwrapped_box(dim_);
  const double* radius = real_column(atom, "radius");
  std::map<int, cell::ShapeSums> mine;
  for (int i = 0; i < atom->nlocal; ++i) {
    const int c = static_cast<int>(atom->molecule[i]) - 1;
    if ((radius && radius[i] > 0.0) || !migrates(i)) continue;
    double x[3];
    domain->unmap(atom->x[i], atom->image[i], x);
    mine[c].add(box, vec(x));
  }
  std::vector<std::vector<CellSums>> outbox(comm->nprocs);
  for (const auto& [c, sums] : mine) outbox[home_of(c, comm->nprocs)].push_back({c, sums});
  std::map<int, cell::ShapeSums> merged;  // in rank order: the same sums for the same decomposition
  for (const auto& r : send_to_ranks(world, outbox))
    if (tracks_.count(r.value.cell)) merged[r.value.cell].merge(box, r.value.sums);
  std::map<int, cell::Shape> out;
  for (const auto& [c, sums] : merged) out[c] = sums.shape(box);
  return out;
}

void FixSemMigration::post_integrate() {
  if ((update->ntimestep - first_step_) % polarity_every_ == 0) update_polarity();
}

// One evaluation of the polarity process on every home (dt of the evaluation: its interval).
void FixSemMigration::update_polarity() {
  const double dt = polarity_.interval > 0.0 ? polarity_.interval : update->dt;
  const auto step = static_cast<std::uint64_t>(update->ntimestep - 1);
  for (const auto& [c, shape] : home_shapes()) {
    Track& tr = tracks_.at(c);
    tr.polarity = next_polarity(polarity_, tr.polarity, shape,
                                {seed_, rng::Stream::Polarity, step, static_cast<std::uint64_t>(c)}, dt, dim_);
  }
}

void FixSemMigration::schedule_next_event() {
  next_event_ = events_.next_step(lmp);
  next_reneighbor = next_event_;
}

void FixSemMigration::pre_exchange() {
  if (update->ntimestep != next_event_) return;
  migrate(now());
  ++events_.done;
  schedule_next_event();
}

// Event of every migrating cell (the native migration process's step): at the home, the centroid
// of all its SCEs, the polar distances of the steady ones, one pick at each end.
void FixSemMigration::migrate(double t) {
  const Box box = unwrapped_box(dim_);
  const auto members = gather_at_homes(lmp, [&](int i) { return migrates(i); });
  std::vector<NewAtom> copies;
  std::vector<Removal> removals;
  const auto step = static_cast<std::uint64_t>(update->ntimestep - 1);
  for (auto& [c, tr] : tracks_) {
    const auto it = members.find(c);
    if (it == members.end()) continue;  // no atoms left
    const std::vector<CellAtom>& atoms = it->second;
    cell::ShapeSums sums;
    for (const CellAtom& a : atoms)
      if (a.radius <= 0.0) sums.add(box, vec(a.x));
    if (sums.n == 0) continue;
    const Vec3 centroid = sums.shape(box).centroid;
    tr.path += norm(centroid - tr.last);
    tr.last = centroid;
    std::vector<const CellAtom*> steady;
    std::vector<double> p;
    for (const CellAtom& a : atoms)
      if (a.radius <= 0.0 && a.state == kSteady) steady.push_back(&a), p.push_back(dot(vec(a.x) - centroid, tr.polarity));
    if (norm2(tr.polarity) == 0.0 || steady.size() < 3) continue;
    const auto u = rng::uniforms({seed_, rng::Stream::Remodeling, step, static_cast<std::uint64_t>(c)});
    const auto picked = cell::polar_pick(p, migration_.pi_p, migration_.pi_dp, u[0], u[1]);
    if (!picked) continue;
    const CellAtom &f = *steady[picked->front], &r = *steady[picked->rear];
    tr.predicted += (1.0 / static_cast<double>(atoms.size())) * (vec(f.x) - vec(r.x));
    copies.push_back({c, f.type, f.mask, {f.x[0], f.x[1], f.x[2]}, 0.0, migration_.ramp});
    removals.push_back({r.tag, migration_.ramp});
  }

  moves_ += static_cast<double>(apply_coupled_events(lmp, copies, removals, t, max_tag_, "fix sem/migration"));
}

// [1] coupled events made, [2] migrating cells, [3] mean net displacement of their centroids since
// the start (m), [4] mean path length (m: the centroid's moves between events and since the last),
// [5] mean |predicted displacement| (m), as the native process's cell columns.
double FixSemMigration::compute_vector(int n) {
  if (n == 0) return moves_;
  std::map<int, cell::Shape> now;
  if (n == 2 || n == 3) now = home_shapes();
  double mine[2] = {0.0, 0.0}, all[2] = {0.0, 0.0};
  for (const auto& [c, tr] : tracks_) {
    const auto it = now.find(c);
    const Vec3 centroid = it != now.end() ? it->second.centroid : tr.last;
    mine[0] += 1.0;
    mine[1] += n == 2 ? norm(centroid - tr.origin) : n == 3 ? tr.path + norm(centroid - tr.last) : n == 4 ? norm(tr.predicted) : 0.0;
  }
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (n == 1) return all[0];
  return all[0] > 0.0 ? all[1] / all[0] : 0.0;
}

}  // namespace sempp::lammps
