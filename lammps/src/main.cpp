// sempp-lammps: an ordinary LAMMPS executable with the SEM++ styles registered.
//   mpirun -np 4 sempp-lammps -in tissue.lmp
#include <mpi.h>

#include "input.h"
#include "lammps.h"
#include "register.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  {
    LAMMPS_NS::LAMMPS lmp(argc, argv, MPI_COMM_WORLD);
    sempp::lammps::register_styles(&lmp);
    lmp.input->file();
  }
  MPI_Finalize();
  return 0;
}
