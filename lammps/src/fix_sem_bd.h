#pragma once
// fix ID GROUP sem/bd FILE [seed S]: overdamped Brownian dynamics (Eq. 5) with the drags and the
// noise (temperature or fixed D) of the sempp scenario FILE, stepped by the native engine's
// brownian_displacement. The noise is keyed by (seed, step, atom id - 1), so a run gives the same
// trajectory on any number of ranks, and the native engine's from the same state and step.
// Atoms with d_radius > 0 (fix property/atom) are nuclei: drag nucleus_drag x eta.
#include <string>
#include <vector>

#include "fix.h"
#include "sempp/integrate/brownian.hpp"

namespace sempp::lammps {

class FixSemBd : public LAMMPS_NS::Fix {
 public:
  FixSemBd(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void final_integrate() override;

  static LAMMPS_NS::Fix* create(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) { return new FixSemBd(lmp, narg, arg); }

 private:
  [[noreturn]] void fail(const std::string& message);

  Noise noise_{};
  std::uint64_t seed_ = 1;
  int dim_ = 3;
  std::vector<double> sce_drag_;      // eta of an SCE, per cell type (N s/m)
  std::vector<double> nucleus_drag_;  // eta of a nucleus, per cell type
  const double* radius_ = nullptr;
};

}  // namespace sempp::lammps
