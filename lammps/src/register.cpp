#include "register.h"

#include "force.h"
#include "lammps.h"
#include "pair_sem.h"

namespace sempp::lammps {

void register_styles(LAMMPS_NS::LAMMPS* lmp) { (*lmp->force->pair_map)["sem"] = &PairSem::create; }

}  // namespace sempp::lammps
