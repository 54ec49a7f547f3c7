#include "register.h"

#include "fix_sem_bd.h"
#include "fix_sem_cycle.h"
#include "fix_sem_growth.h"
#include "fix_sem_juxtacrine.h"
#include "fix_sem_membrane.h"
#include "fix_sem_migration.h"
#include "fix_sem_nucleus.h"
#include "fix_sem_plate.h"
#include "fix_sem_ramp.h"
#include "fix_sem_remodeling.h"
#include "fix_sem_walls.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "pair_sem.h"

namespace sempp::lammps {

namespace {
// The creators LAMMPS's style maps hold.
template <class F>
LAMMPS_NS::Fix* make_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new F(lmp, narg, arg);
}
template <class P>
LAMMPS_NS::Pair* make_pair(LAMMPS_NS::LAMMPS* lmp) {
  return new P(lmp);
}
}  // namespace

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->pair_map)["sem"] = &make_pair<PairSem>;
  (*lmp->modify->fix_map)["sem/bd"] = &make_fix<FixSemBd>;
  (*lmp->modify->fix_map)["sem/ramp"] = &make_fix<FixSemRamp>;
  (*lmp->modify->fix_map)["sem/cycle"] = &make_fix<FixSemCycle>;
  (*lmp->modify->fix_map)["sem/plate"] = &make_fix<FixSemPlate>;
  (*lmp->modify->fix_map)["sem/membrane"] = &make_fix<FixSemMembrane>;
  (*lmp->modify->fix_map)["sem/juxtacrine"] = &make_fix<FixSemJuxtacrine>;
  (*lmp->modify->fix_map)["sem/walls"] = &make_fix<FixSemWalls>;
  (*lmp->modify->fix_map)["sem/migration"] = &make_fix<FixSemMigration>;
  (*lmp->modify->fix_map)["sem/remodeling"] = &make_fix<FixSemRemodeling>;
  (*lmp->modify->fix_map)["sem/growth"] = &make_fix<FixSemGrowth>;
  (*lmp->modify->fix_map)["sem/nucleus"] = &make_fix<FixSemNucleus>;
}

}  // namespace sempp::lammps
