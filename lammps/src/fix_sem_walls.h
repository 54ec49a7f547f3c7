#pragma once
// fix ID GROUP sem/walls FILE [stage NAME]: the LJ 9-3 walls of FILE (Eq. 16; [walls.NAME] tables),
// all of them or those stage NAME lists, acting on the group's SCEs (d_radius = 0, or every atom
// without that column) as the native engine applies them: F = wall_force(law, distance) along the
// wall's normal, added after the pair forces. At each run's setup an SCE on the wrong side of a
// wall is an error, as at a native stage's start. Global scalar: the walls' energy (J).
#include <string>
#include <vector>

#include "fix.h"
#include "sempp/forces/wall.hpp"

namespace sempp::lammps {

class FixSemWalls : public LAMMPS_NS::Fix {
 public:
  FixSemWalls(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;

 private:
  [[noreturn]] void fail(const std::string& message);

  std::vector<Wall> walls_;
  int dim_ = 3;
};

}  // namespace sempp::lammps
