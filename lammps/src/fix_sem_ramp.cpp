#include "fix_sem_ramp.h"

#include <mpi.h>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "sempp/core/element_store.hpp"
#include "property_columns.hpp"
#include "update.h"

namespace sempp::lammps {

using namespace LAMMPS_NS;

namespace {
constexpr const char* kRemovedGroup = "sem_ramp_removed";
constexpr int kSteady = 0, kDepolymerizing = 2;  // i_phistate; 1 polymerizing
}  // namespace

FixSemRamp::FixSemRamp(LAMMPS* host, int narg, char** arg) : Fix(host, narg, arg) {
  if (narg != 3) fail("expected fix ID all sem/ramp");
  if (igroup != 0) fail("use the group all (every atom's ramp is advanced)");
  comm_forward = 2;  // phi, phi state
  force_reneighbor = 1;
  next_reneighbor = -1;
  removed_group_ = group->find_or_create(kRemovedGroup);
}

void FixSemRamp::fail(const std::string& message) { error->all(FLERR, std::string("fix sem/ramp: ") + message); }

int FixSemRamp::setmask() { return FixConst::PRE_FORCE | FixConst::END_OF_STEP; }

double* FixSemRamp::dvector(const char* name) {
  double* column = real_column(atom, name);
  if (!column)
    fail(std::string("needs the per-atom value d_") + name + " (fix property/atom d_phi i_phistate d_radius, and " +
         "d_ramp_from d_ramp_to d_ramp_start d_ramp_duration; see lammps/README.md)");
  return column;
}

void FixSemRamp::init() {
  phi_ = dvector("phi");
  from_ = dvector("ramp_from");
  to_ = dvector("ramp_to");
  start_ = dvector("ramp_start");
  duration_ = dvector("ramp_duration");
  state_ = integer_column(atom, "phistate");
  if (!state_) fail("needs the per-atom value i_phistate (fix property/atom)");
}

// t of the step about to be taken: LAMMPS counts it from 1, the native clock from 0.
void FixSemRamp::pre_force(int) { advance(static_cast<double>(update->ntimestep - 1) * update->dt); }

// The setup's forces (step 0) see phi as read: the first step advances the ramps.
void FixSemRamp::setup_pre_force(int) { comm->forward_comm_fix(this); }

void FixSemRamp::advance(double t) {
  // Pointers can move when atoms migrate or are deleted: look them up again.
  init();
  const int bit = group->bitmask[removed_group_];
  removed_here_ = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    atom->mask[i] &= ~bit;
    if (state_[i] == kSteady) continue;
    const RampPoint p = ramp_point(from_[i], to_[i], start_[i], duration_[i], t);
    phi_[i] = p.phi;
    if (!p.done) continue;
    if (state_[i] == kDepolymerizing && to_[i] == 0.0) {
      atom->mask[i] |= bit;  // removed at the end of this step; phi = 0 exerts no force meanwhile
      ++removed_here_;
    }
    state_[i] = kSteady;
  }
  comm->forward_comm_fix(this);
}

void FixSemRamp::end_of_step() {
  int removed = 0;
  MPI_Allreduce(&removed_here_, &removed, 1, MPI_INT, MPI_SUM, world);
  if (removed == 0) return;
  // ids are noise keys: kept. Quietly: delete_atoms would report every removal.
  FILE *to_screen = lmp->screen, *to_log = lmp->logfile;
  lmp->screen = lmp->logfile = nullptr;
  input->one(std::string("delete_atoms group ") + kRemovedGroup + " compress no");
  lmp->screen = to_screen, lmp->logfile = to_log;
  next_reneighbor = update->ntimestep + 1;
}

int FixSemRamp::pack_forward_comm(int n, int* list, double* buf, int, int*) {
  for (int k = 0; k < n; ++k) {
    buf[2 * k] = phi_[list[k]];
    buf[2 * k + 1] = state_[list[k]];
  }
  return 2 * n;
}

void FixSemRamp::unpack_forward_comm(int n, int first, double* buf) {
  for (int k = 0; k < n; ++k) {
    phi_[first + k] = buf[2 * k];
    state_[first + k] = static_cast<int>(buf[2 * k + 1]);
  }
}

}  // namespace sempp::lammps
