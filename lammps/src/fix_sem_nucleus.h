#pragma once
// fix ID all sem/nucleus FILE: nucleus creation (Sec. 4.1) of FILE's [processes.nucleus] under
// LAMMPS, as the native process does it when its first stage starts: at the first step of the
// first run, every cell (molecule) without a nucleus (an atom with d_radius > 0) and with at least
// two SCEs gets one at the centroid of its SCEs, of the radius and with the removals of
// cell::plan_nucleus (the round(f N) SCEs closest to the centroid, ties in atom id order), phi
// 0 -> 1 over `ramp`. Each cell is planned at its home rank (cell_homes.hpp); the removed SCEs take
// phi = 0 at once and are deleted at the end of that step by fix sem/ramp (they exert no force
// meanwhile). Needs fix sem/ramp; fix sem/bd gives the nucleus FILE's drag (nucleus_drag x eta).
// Global scalar: nuclei made.
#include <cstdint>
#include <string>
#include <vector>

#include "fix.h"
#include "sempp/sim/processes/anatomy.hpp"

namespace sempp::lammps {

class FixSemNucleus : public LAMMPS_NS::Fix {
 public:
  FixSemNucleus(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_exchange() override;
  double compute_scalar() override { return made_; }

 private:
  [[noreturn]] void fail(const std::string& message);
  void make_nuclei(double t);

  NucleusSettings settings_;
  std::vector<double> r_eq_;                               // per cell type (m)
  int dim_ = 3;
  bool done_ = false;
  LAMMPS_NS::bigint at_ = -1;  // the step making them
  std::int64_t max_tag_ = 0;
  double made_ = 0.0;
};

}  // namespace sempp::lammps
