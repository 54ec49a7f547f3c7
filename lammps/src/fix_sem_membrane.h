#pragma once
// fix ID all sem/membrane FILE: membrane detection (Sec. 2.2.4) under LAMMPS, as the native process
// of FILE's [processes.membrane] table runs it. At the setup of every run and at each step divisible
// by interval / dt (every step for interval 0), every SCE (d_radius = 0) gets the flag and outward
// normal cell::classify_membrane gives for its neighbours among the local and ghost atoms (a cell is
// a molecule) and its own cell's nuclei (atoms with d_radius > 0 and d_phi > 0), so that the result
// equals the native detection on any number of ranks. Per-atom array, 4 columns: membrane (1 or 0),
// and the normal's x, y, z (nuclei: 0 0 0 0); global scalar: the number of membrane SCEs. The ghost
// cutoff must reach the neighbourhood radius plus a nucleus ball (comm_modify cutoff otherwise).
#include <string>
#include <vector>

#include "fix.h"
#include "sempp/cell/anatomy.hpp"

namespace sempp::lammps {

class FixSemMembrane : public LAMMPS_NS::Fix {
 public:
  FixSemMembrane(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixSemMembrane() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_scalar() override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;

 private:
  [[noreturn]] void fail(const std::string& message);
  void detect();

  cell::MembraneParams params_;
  double interval_ = 0.0;  // s
  int dim_ = 3;
  double membrane_ = 0.0;  // membrane SCEs at the last detection, all ranks
  double** flags_ = nullptr;  // per local atom: membrane, nx, ny, nz
};

}  // namespace sempp::lammps
