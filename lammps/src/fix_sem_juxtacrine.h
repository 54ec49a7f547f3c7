#pragma once
// fix ID all sem/juxtacrine FILE: juxtacrine signaling (Sec. 4.4, Eqs. 18-24) under LAMMPS, as the
// native process of FILE's [processes.juxtacrine] table runs it. Every cell (molecule) carries
// ligand a, receptor f and complex b, replicated on every rank; at the first run's setup they start
// from `initial` with the native noise keys (seed, cell). At the end of every step the signaling
// clock advances to time_scale x the time since that setup and the due RK4 steps are taken
// (signaling::advance_signals) with the contact weights of the membrane elements within r_m
// (signaling::contact_weights over the contact atoms of all ranks, gathered by atom id: SCEs that
// fix sem/membrane flagged, and the one SCE of a one-element cell), recomputed only after an atom
// moved. fix sem/membrane, where cells have several elements, must come before this fix.
// Global vector: [1] signaling time (min), [2] patterning intensity I (Eqs. 21-22), [3-5] mean a,
// f, b; per-atom array: a, f, b of the atom's cell. Restart files are not supported.
#include <cstdint>
#include <string>
#include <vector>

#include "fix.h"
#include "sempp/signaling/contacts.hpp"
#include "sempp/sim/processes/juxtacrine.hpp"

namespace sempp::lammps {

class FixSemJuxtacrine : public LAMMPS_NS::Fix {
 public:
  FixSemJuxtacrine(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixSemJuxtacrine() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;

  const std::vector<signaling::Species>& species() const { return species_; }  // by cell id

 private:
  [[noreturn]] void fail(const std::string& message);
  void advance();
  bool moved_since_weights();
  void compute_weights();
  void publish();

  JuxtacrineSettings settings_;
  std::uint64_t seed_ = 1;
  int dim_ = 3;
  LAMMPS_NS::Fix* membrane_ = nullptr;  // fix sem/membrane, when there is one

  bool started_ = false;
  LAMMPS_NS::bigint origin_ = 0;  // the step of the first setup: signaling time 0
  std::uint64_t steps_ = 0;       // RK4 steps taken
  std::vector<signaling::Species> species_;  // by cell id (molecule - 1), every rank
  std::vector<bool> alive_;                  // cells with SCEs
  signaling::ContactWeights weights_;
  bool weights_valid_ = false;
  std::vector<double> weighed_at_;  // tag, x, y, z of the local atoms when the weights were computed
  Rk4Workspace work_;

  double** cell_species_ = nullptr;  // per local atom: a, f, b of its cell
};

}  // namespace sempp::lammps
