# sempp-lammps: LAMMPS with the SEM++ styles registered (issue: LAMMPS integration).
# Debian's liblammps-dev and OpenMPI; the installed headers include fmt/format.h, which is not
# shipped: shim/ declares the few names they use.
find_package(LAMMPS REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

add_library(sempp_lammps_styles src/pair_sem.cpp src/cell_homes.cpp src/fix_sem_bd.cpp src/fix_sem_ramp.cpp src/fix_sem_cycle.cpp src/fix_sem_plate.cpp src/fix_sem_membrane.cpp src/fix_sem_juxtacrine.cpp src/fix_sem_walls.cpp src/fix_sem_migration.cpp src/fix_sem_remodeling.cpp src/fix_sem_growth.cpp src/fix_sem_nucleus.cpp
            src/scenario_dynamics.cpp src/register.cpp)
target_include_directories(sempp_lammps_styles PUBLIC src SYSTEM PUBLIC shim)
target_link_libraries(sempp_lammps_styles PUBLIC sempp_io LAMMPS::lammps MPI::MPI_CXX)

add_executable(sempp-lammps src/main.cpp)
target_link_libraries(sempp-lammps PRIVATE sempp_lammps_styles)
