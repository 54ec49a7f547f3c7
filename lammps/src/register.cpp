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

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->pair_map)["sem"] = &PairSem::create;
  (*lmp->modify->fix_map)["sem/bd"] = &FixSemBd::create;
  (*lmp->modify->fix_map)["sem/ramp"] = &FixSemRamp::create;
  (*lmp->modify->fix_map)["sem/cycle"] = &FixSemCycle::create;
  (*lmp->modify->fix_map)["sem/plate"] = &FixSemPlate::create;
  (*lmp->modify->fix_map)["sem/membrane"] = &FixSemMembrane::create;
  (*lmp->modify->fix_map)["sem/juxtacrine"] = &FixSemJuxtacrine::create;
  (*lmp->modify->fix_map)["sem/walls"] = &FixSemWalls::create;
  (*lmp->modify->fix_map)["sem/migration"] = &FixSemMigration::create;
  (*lmp->modify->fix_map)["sem/remodeling"] = &FixSemRemodeling::create;
  (*lmp->modify->fix_map)["sem/growth"] = &FixSemGrowth::create;
  (*lmp->modify->fix_map)["sem/nucleus"] = &FixSemNucleus::create;
}

}  // namespace sempp::lammps
