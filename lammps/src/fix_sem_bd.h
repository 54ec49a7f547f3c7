#pragma once
// fix ID GROUP sem/bd FILE [seed S]: overdamped Brownian dynamics (Eq. 5) with the drags and the
// noise (temperature or fixed D) of the sempp scenario FILE, stepped by the native engine's
// brownian_displacement. The noise is keyed by (seed, step, atom id - 1), so a run gives the same
// trajectory on any number of ranks, and the native engine's from the same state and step.
// Atoms with d_radius > 0 (fix property/atom) are nuclei: drag nucleus_drag x eta.
#include <memory>
#include <string>

#include "atom.h"
#include "fix.h"
#include "scenario_dynamics.hpp"

namespace sempp::lammps {

class FixSemBd : public LAMMPS_NS::Fix {
 public:
  FixSemBd(LAMMPS_NS::LAMMPS* host, int narg, char** arg);

  int setmask() override;
  void init() override;
  void final_integrate() override;

 private:
  [[noreturn]] void fail(const std::string& message);

  std::unique_ptr<ScenarioDynamics> dynamics_;
};

}  // namespace sempp::lammps
