#pragma once
// fix ID GROUP sem/plate FILE [stress S]: the top plate of the creep test (Sec. 4.1; the native
// creep process) under LAMMPS. The group moves as one rigid plate: every atom takes the mean of
// the group's Brownian displacements (Eq. 5, fix sem/bd's, noise keyed by atom id and step), each
// computed with its force plus the load share along FILE's processes.creep.axis, away from the
// bottom. The load per atom follows processes.creep.rule at stress S (Pa, default 0: a free plate):
// plate = S x the group's projected area (convex hull, measured at the start of each run) / atoms,
// printed = S pi r_eq^2, force = processes.creep.force. The group must not be integrated by a
// fix sem/bd too. Global vector: [1] load per atom (N), [2] projected area (m^2), [3] atoms,
// [4] the stress they imply (Pa).
#include <memory>
#include <string>

#include "fix.h"
#include "sempp/sim/processes/creep.hpp"
#include "scenario_dynamics.hpp"

namespace sempp::lammps {

class FixSemPlate : public LAMMPS_NS::Fix {
 public:
  FixSemPlate(LAMMPS_NS::LAMMPS* host, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void final_integrate() override;
  double compute_vector(int) override;

 private:
  [[noreturn]] void fail(const std::string& message);

  std::unique_ptr<ScenarioDynamics> dynamics_;
  CreepSettings settings_;  // [processes.creep] of FILE (its stress: the keyword's)
  double stress_ = 0.0, r_eq_ = 0.0;
  double load_ = 0.0, area_ = 0.0, atoms_ = 0.0;
};

}  // namespace sempp::lammps
