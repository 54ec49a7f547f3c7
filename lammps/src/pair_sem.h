#pragma once
// pair_style sem FILE: the SEM++ pair laws (F_m, F_p1, F_p2, nucleus; Eqs. 7-15) of the sempp
// scenario FILE, evaluated by the native engine's own functions: rows of steady phi = 1 SCEs
// kLanes neighbours at a time with the native kernel's law (forces/short_kernel.hpp), every other
// pair, and all pairs on energy/virial steps, through potentials/pair_resolve.hpp.
//
//   pair_style sem tissue.toml
//   pair_coeff * *
//   fix props all property/atom d_phi i_phistate d_radius ghost yes   (optional; sempp lammps-data
//     files add d_ramp_from d_ramp_to d_ramp_start d_ramp_duration for fix sem/ramp)
//
// LAMMPS atom type k is the scenario's cell type k - 1 (in file order); the molecule id is the
// cell: two atoms of one molecule interact by the intra-cell law, others by the inter-cell law.
// Per-atom phi (default 1), phi state (0 steady, 1 polymerizing, 2 depolymerizing) and nucleus
// radius (> 0: a nucleus element) come from property/atom vectors d_phi, i_phistate, d_radius
// when they exist. The reach covers the phi of the atoms present (and the targets of their ramps),
// the largest nucleus, and the swelling fix sem/cycle will apply. Units: `units si` (m, J, N).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pair.h"
#include "sempp/potentials/pair_table.hpp"
#include "sempp/forces/short_kernel.hpp"

namespace sempp::lammps {

class PairSem : public LAMMPS_NS::Pair {
 public:
  explicit PairSem(LAMMPS_NS::LAMMPS* host);
  ~PairSem() override;

  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;

 private:
  void allocate();
  [[noreturn]] void fail(const std::string& message);
  void bind_columns();
  // Per-atom property vectors (nullptr when absent); looked up again at each compute, since
  // they move when the per-atom arrays grow.
  const double* phi_ = nullptr;
  const int* phi_state_ = nullptr;
  const double* radius_ = nullptr;

  PairTable table_;
  std::string scenario_path_;
  double reach_ = 0.0;  // largest interaction range of any pair present (m)
  template <class Other>
  void row_simd(int i, const int* jlist, int m, double** f, int nlocal, int newton, Other&& other);
  struct Site {  // an atom as the loop reads it (32 bytes)
    double x, y, z;
    std::int32_t molecule;
    std::int16_t type;   // atom type - 1
    std::int16_t plain;  // a steady SCE at phi = 1, batched (not on energy / virial steps)
  };
  std::vector<Site> sites_;          // local and ghost atoms, packed at each compute
  std::unique_ptr<LawArrays> laws_;  // per law index: the coefficients of the vectorised law
};

}  // namespace sempp::lammps
