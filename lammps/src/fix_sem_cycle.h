#pragma once
// fix ID all sem/cycle FILE: the cell cycle of FILE's [processes.cell_cycle] (Sec. 4.3, the
// native cell_cycle process) under LAMMPS, safe under domain decomposition:
//  - each cell (molecule m, cell id m - 1) has a home rank, id mod P, which alone keeps its timer:
//    phase, phase end (durations drawn from the native keys, so the same as the native run's),
//    growth progress, the spindle's nuclei;
//  - on a step with an event (growth insertion or phase end; the homes agree on the next one with
//    one MPI_Allreduce and force a reneighbor there), the atoms of the cells concerned go to their
//    homes, which decide what happens (the parent of a copy, the spindle axis, the split by
//    cell::split_mother); the decisions go to every rank (Allgatherv, sorted by cell, so new atom
//    ids and cell ids do not depend on the rank count), which apply them to their own atoms and
//    insert the new atoms with Atom::data_atoms (each rank keeps those in its subdomain);
//  - every 0.05 s the homes compute the nuclei's drive (cell::spindle_forces, centering_force) from
//    the cells' SCE centroids and send it back; it is added to the forces every step;
//  - the cost per event and per refresh follows the cells involved and the ranks holding their
//    atoms, not cells x ranks.
// Needs fix sem/ramp (the ramps it starts), the property/atom columns of sem/ramp, d_radius > 0 on
// each cycling cell's nucleus, and the atom map (atom_style molecular has one). Not supported:
// growth_centre_fraction < 1, restart files (the cycle starts anew at the first run after the fix
// is defined; later runs continue it). Its clock is t = (step - 1) dt, as fix sem/ramp's: keep the
// step count running and dt fixed.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fix.h"
#include "sempp/cell/cycle.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/sim/processes/cell_cycle.hpp"

namespace sempp::lammps {

class FixSemCycle : public LAMMPS_NS::Fix {
 public:
  FixSemCycle(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixSemCycle() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_exchange() override;
  void post_force(int) override;
  double compute_vector(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;

  double swelling() const { return settings_.swelling; }  // phi_s: pair_style sem's reach covers it

  // One cell's cycle, on its home rank (phase -1: it begins at the next event step); the spindle
  // poles are atom ids.
  using Timer = cell::CycleTimer;

 private:
  [[noreturn]] void fail(const std::string& message);
  void bind_columns();
  double now() const;
  int home(int cell) const;  // the cell's home rank
  int body(int cell) const;
  void start_cycle();
  void process_events(double t);
  void refresh_drive();
  void schedule_next_event();

  CycleSettings settings_;
  std::vector<bool> types_;                        // atom type - 1 -> cycles
  std::vector<potentials::ScaledParams> scaled_;   // per atom type - 1
  std::vector<std::uint32_t> reference_;  // per atom type - 1: SCEs of the type's first cell at the start
  std::uint64_t seed_ = 1;
  int dim_ = 3;

  std::map<int, Timer> timers_;  // cell id -> timer, for the cells this rank is home to
  std::map<int, int> body_of_;   // daughter -> mother while the pair is in cytokinesis (every rank)
  std::int64_t max_tag_ = 0;     // largest atom id ever used (every rank)
  int max_cell_ = -1;            // largest cell id (every rank)
  bool started_ = false;
  LAMMPS_NS::bigint next_event_ = -1;
  double divisions_ = 0.0, inserted_ = 0.0;

  double** drive_ = nullptr;  // per local atom: the nuclei's drive force (N), held between refreshes
  double *phi_ = nullptr, *radius_ = nullptr, *from_ = nullptr, *to_ = nullptr, *ramp_start_ = nullptr,
         *ramp_duration_ = nullptr;
  int* state_ = nullptr;
};

}  // namespace sempp::lammps
