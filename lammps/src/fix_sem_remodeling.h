#pragma once
// fix ID all sem/remodeling FILE: density-aware remodeling (Sec. 4.2) of FILE's
// [processes.remodeling] under LAMMPS, on the home ranks of cell_homes.hpp:
//  - the remodeling cells are the molecules of `remodeling.types` present at the first run's setup;
//  - event k of every one falls at k `interval` after that run's start (the step forced to
//    reneighbor): every rank counts, for its SCEs of those cells, d_int and d_ext (SCEs of the
//    same and of other cells within R_dens of [processes.density], among local and ghost atoms)
//    and sends the steady ones that take part (`where`: membrane flags of fix sem/membrane) with
//    their density (`metric`) to the cell's home, which picks, in atom id order, one at each
//    extreme (cell::density_pick, the native noise keys); every rank then copies the one and
//    starts removing the other (phi ramps over T_p; fix sem/ramp deletes it at 0).
// The densities are counted at the event (the density process's own interval is not used; the
// native scenarios evaluate it at every event). Picks follow the native rules on candidates in
// atom id order, not the native slot order: runs agree in distribution, not pick for pick. Needs
// fix sem/ramp, and fix sem/membrane unless where = "all". Not supported: restart files, cells made
// after the first run. Global vector: [1] coupled events, [2] remodeling cells. Per-atom array:
// [1] d_int, [2] d_ext at the last event (0 for atoms outside the remodeling cells).
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "cell_homes.hpp"
#include "fix.h"
#include "sempp/sim/processes/remodeling.hpp"

namespace sempp::lammps {

class FixSemRemodeling : public LAMMPS_NS::Fix {
 public:
  FixSemRemodeling(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixSemRemodeling() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  void pre_exchange() override;
  double compute_vector(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;

 private:
  [[noreturn]] void fail(const std::string& message);
  void remodel(double t);
  bool remodels(int i) const;
  std::vector<double> densities();

  RemodelingSettings remodeling_;
  std::vector<double> radius_;  // R_dens per cell type (m)
  std::uint64_t seed_ = 1;
  int dim_ = 3;

  std::set<int> cells_;  // the remodeling cells this rank is home to
  std::vector<double> density_;  // at an event step: the metric of each local atom
  bool started_ = false;
  EventSchedule events_;
  LAMMPS_NS::bigint next_event_ = -1;
  std::int64_t max_tag_ = 0;  // largest atom id ever used (every rank)
  int last_cell_ = -1;        // largest cell id at the first setup (every rank)
  double moves_ = 0.0;        // coupled events made (every rank)
  LAMMPS_NS::Fix* membrane_ = nullptr;
  double** counts_ = nullptr;  // per local atom: d_int, d_ext at the last event  // fix sem/membrane (flags in column 1 of its per-atom array)
};

}  // namespace sempp::lammps
