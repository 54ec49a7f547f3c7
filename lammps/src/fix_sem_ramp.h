#pragma once
// fix ID all sem/ramp: polymerization ramps (Eq. 11) under LAMMPS, as the native engine runs them.
// Before each step's forces, every atom with i_phistate 1 or 2 takes phi = ramp_point(d_ramp_from,
// d_ramp_to, d_ramp_start, d_ramp_duration, t), t = (step - 1) dt, the run's first step at t = 0
// (sempp lammps-data writes ramp starts relative to the exported state's time). A completed ramp
// leaves the atom steady; an atom whose depolymerization reached phi = 0 is removed at the end of
// that step (delete_atoms, ids kept), as the native engine removes it. phi and i_phistate are then
// sent to the ghost atoms, which pair_style sem reads.
#include <string>

#include "fix.h"

namespace sempp::lammps {

class FixSemRamp : public LAMMPS_NS::Fix {
 public:
  FixSemRamp(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void end_of_step() override;
  int pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
  void unpack_forward_comm(int n, int first, double* buf) override;

 private:
  [[noreturn]] void fail(const std::string& message);
  double* dvector(const char* name);
  void advance(double t);

  double *phi_ = nullptr, *from_ = nullptr, *to_ = nullptr, *start_ = nullptr, *duration_ = nullptr;
  int* state_ = nullptr;
  int removed_group_ = -1;  // atoms whose removal ramp ended this step
  int removed_here_ = 0;
};

}  // namespace sempp::lammps
