#include "fix_sem_juxtacrine.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "exchange.hpp"
#include "memory.h"
#include "modify.h"
#include "property_columns.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/signaling/juxtacrine.hpp"
#include "sempp/sim/simulation.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

namespace {
struct ContactAtom {  // a contact element, gathered from every rank
  std::int64_t tag;
  double x[3];
  std::int32_t cell, type;
};
}  // namespace

FixSemJuxtacrine::FixSemJuxtacrine(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 4) fail("expected fix ID all sem/juxtacrine FILE");
  if (igroup != 0) fail("use the group all (every cell signals)");
  try {  // LAMMPS has no exceptions: every sempp error becomes a LAMMPS error here
    const Scenario sc = io::load_scenario(arg[3]).scenario;
    settings_ = juxtacrine_settings(sc.processes.at("juxtacrine"), sc, scaled_parameters(sc));
    seed_ = sc.system.seed;
    dim_ = sc.system.dimension;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 3;
  peratom_freq = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

FixSemJuxtacrine::~FixSemJuxtacrine() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(cell_species_);
}

void FixSemJuxtacrine::fail(const std::string& message) {
  error->all(FLERR, std::string("fix sem/juxtacrine: ") + message);
}

int FixSemJuxtacrine::setmask() { return FixConst::END_OF_STEP; }

void FixSemJuxtacrine::init() {
  if (domain->dimension != dim_)
    fail("the scenario is " + std::to_string(dim_) + "D, the LAMMPS domain " + std::to_string(domain->dimension) + "D");
  if (!atom->molecule_flag) fail("needs molecule ids (atom_style molecular): a cell is a molecule");
  if (atom->ntypes > static_cast<int>(settings_.contact_radius.size()))
    fail(std::to_string(atom->ntypes) + " atom types, but the scenario has " +
         std::to_string(settings_.contact_radius.size()) + " cell types");
  membrane_ = nullptr;
  const int me = modify->find_fix(id);
  for (int k = 0; k < modify->nfix; ++k)
    if (std::string(modify->fix[k]->style) == "sem/membrane") {
      if (k > me) fail("define fix sem/membrane before this fix (its flags of a step are used in the same step)");
      membrane_ = modify->fix[k];
    }
  weights_valid_ = false;
}

void FixSemJuxtacrine::setup(int) {
  if (!started_) {
    started_ = true;
    origin_ = update->ntimestep;
    tagint largest = 0, cells = 0;
    for (int i = 0; i < atom->nlocal; ++i) largest = std::max(largest, atom->molecule[i]);
    MPI_Allreduce(&largest, &cells, 1, MPI_LMP_TAGINT, MPI_MAX, world);
    species_.resize(static_cast<std::size_t>(cells));
    for (std::size_t c = 0; c < species_.size(); ++c) species_[c] = initial_species(settings_, seed_, c);
  }
  advance();
}

void FixSemJuxtacrine::end_of_step() { advance(); }

// The signaling clock at this step, the due RK4 steps, then the per-atom copy.
void FixSemJuxtacrine::advance() {
  const double elapsed = settings_.time_scale * static_cast<double>(update->ntimestep - origin_) * update->dt;
  const auto due = static_cast<std::uint64_t>(std::floor(elapsed / settings_.dt + 1e-9));
  if (due > steps_ || !weights_valid_) {
    if (!weights_valid_ || moved_since_weights()) compute_weights();
    signaling::advance_signals(species_, alive_, weights_, settings_.kinetics, settings_.dt / signaling::kSecondsPerMinute,
                               due - steps_, work_);
    steps_ = due;
  }
  publish();
}

bool FixSemJuxtacrine::moved_since_weights() {
  int moved = weighed_at_.size() != 4 * static_cast<std::size_t>(atom->nlocal) ? 1 : 0;
  for (int i = 0; !moved && i < atom->nlocal; ++i) {
    const double* w = &weighed_at_[4 * static_cast<std::size_t>(i)];
    moved = w[0] != static_cast<double>(atom->tag[i]) || w[1] != atom->x[i][0] || w[2] != atom->x[i][1] ||
            w[3] != atom->x[i][2];
  }
  int any = 0;
  MPI_Allreduce(&moved, &any, 1, MPI_INT, MPI_MAX, world);
  return any != 0;
}

// The contact elements of every rank, in atom id order, and their weights (as the native
// membrane_contact_weights: flagged membrane SCEs, and the single SCE of a one-element cell).
void FixSemJuxtacrine::compute_weights() {
  const double* radius = nucleus_radius(atom);
  if (!radius) fail("needs the per-atom value d_radius (fix property/atom; lammps/README.md)");
  const std::size_t cells = species_.size();
  std::vector<int> mine(cells, 0), sces(cells, 0), flagged(cells, 0);
  double** membrane = membrane_ ? membrane_->array_atom : nullptr;
  for (int i = 0; i < atom->nlocal; ++i) {
    const auto c = static_cast<std::size_t>(atom->molecule[i] - 1);
    if (c >= cells) fail("atom " + std::to_string(atom->tag[i]) + " belongs to a cell created after the first run");
    if (radius[i] == 0.0) ++mine[c];
  }
  MPI_Allreduce(mine.data(), sces.data(), static_cast<int>(cells), MPI_INT, MPI_SUM, world);
  std::vector<ContactAtom> local;
  std::fill(mine.begin(), mine.end(), 0);
  for (int i = 0; i < atom->nlocal; ++i) {
    const auto c = static_cast<std::size_t>(atom->molecule[i] - 1);
    const bool is_membrane = membrane && membrane[i][0] == 1.0;
    if (radius[i] != 0.0 || (!is_membrane && sces[c] != 1)) continue;
    if (is_membrane) ++mine[c];
    local.push_back({atom->tag[i], {atom->x[i][0], atom->x[i][1], atom->x[i][2]}, static_cast<std::int32_t>(c),
                     atom->type[i] - 1});
  }
  MPI_Allreduce(mine.data(), flagged.data(), static_cast<int>(cells), MPI_INT, MPI_SUM, world);
  for (std::size_t c = 0; c < cells; ++c)
    if (sces[c] > 1 && flagged[c] == 0)
      fail("cell " + std::to_string(c) + " has several elements and none flagged membrane: define fix sem/membrane");

  std::vector<ContactAtom> all = gather_to_all(world, local);
  std::sort(all.begin(), all.end(), [](const ContactAtom& a, const ContactAtom& b) { return a.tag < b.tag; });
  const std::size_t n = all.size();

  Box box;
  box.dim = dim_;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = domain->boxlo[a], box.hi[a] = domain->boxhi[a];
    box.boundary[a] = domain->periodicity[a] && a < dim_ ? Boundary::Periodic : Boundary::Open;
  }
  std::vector<Vec3> position(n);
  std::vector<std::uint32_t> cell(n);
  std::vector<double> reach(n);
  for (std::size_t e = 0; e < n; ++e) {
    position[e] = box.wrap({all[e].x[0], all[e].x[1], dim_ == 2 ? 0.0 : all[e].x[2]});
    cell[e] = static_cast<std::uint32_t>(all[e].cell);
    reach[e] = settings_.contact_radius[static_cast<std::size_t>(all[e].type)];
  }
  weights_ = signaling::contact_weights(position, cell, reach, cells, box, settings_.normalisation);
  alive_.assign(cells, false);
  for (std::size_t c = 0; c < cells; ++c) alive_[c] = sces[c] > 0;
  weights_valid_ = true;
  weighed_at_.clear();
  for (int i = 0; i < atom->nlocal; ++i)
    weighed_at_.insert(weighed_at_.end(),
                       {static_cast<double>(atom->tag[i]), atom->x[i][0], atom->x[i][1], atom->x[i][2]});
}

void FixSemJuxtacrine::publish() {
  for (int i = 0; i < atom->nlocal; ++i) {
    const auto c = static_cast<std::size_t>(atom->molecule[i] - 1);
    for (int k = 0; k < 3; ++k) cell_species_[i][k] = c < species_.size() ? species_[c][k] : 0.0;
  }
}

double FixSemJuxtacrine::compute_vector(int n) {
  if (n == 0) return static_cast<double>(steps_) * settings_.dt / signaling::kSecondsPerMinute;
  if (n == 1) return signaling::patterning_intensity(species_, weights_);
  double sum = 0.0, alive = 0.0;
  for (std::size_t c = 0; c < species_.size(); ++c)
    if (alive_.empty() || alive_[c]) sum += species_[c][static_cast<std::size_t>(n - 2)], alive += 1.0;
  return alive > 0.0 ? sum / alive : 0.0;
}

double FixSemJuxtacrine::memory_usage() { return 3.0 * sizeof(double) * atom->nmax; }

void FixSemJuxtacrine::grow_arrays(int nmax) {
  memory->grow(cell_species_, nmax, 3, "sem/juxtacrine:species");
  array_atom = cell_species_;
}

}  // namespace sempp::lammps
