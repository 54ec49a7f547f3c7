// test_lammps_pair: sempp-lammps's styles (lammps/src) against the native engine, on 1 and 2 MPI
// ranks (ctest: lammps_pair_forces_np1/2), one test file per style. GoogleTest runs on every rank
// (its output on rank 0 only); then rank 0 removes the tests' scratch directory.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "lammps_support.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) ::testing::GTEST_FLAG(output) = "";
  int result = RUN_ALL_TESTS();
  const std::string dir = sempp::lammps_test::scratch_dir();  // every rank calls it (made here if no test did)
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
    std::error_code error;
    std::filesystem::remove_all(dir, error);
    if (error) {
      std::fprintf(stderr, "cannot remove %s: %s\n", dir.c_str(), error.message().c_str());
      result = 1;
    }
  }
  MPI_Finalize();
  return result;
}
