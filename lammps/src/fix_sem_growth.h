#pragma once
// fix ID all sem/growth FILE: growth of cells from one element (Sec. 4.1, the native growth
// process of FILE's [processes.growth]) under LAMMPS, on the home ranks of cell_homes.hpp: the
// growing cells are the molecules with fewer atoms than their target (`growth.target`, else their
// type's elements) at the first run's setup; event k of every one falls at k T / N_max after that
// run's start (N_max: the largest target among them; T: `growth.duration`, else the first stage
// of FILE running growth), when its atoms go to its home, which copies one of its SCEs, uniformly
// in atom id order with the native noise keys (seed, step, cell), phi 0 -> 1 over T_p (`ramp`,
// default T / N_max). A cell at its target stops growing. Needs fix sem/ramp. Not supported:
// restart files. Global vector: [1] atoms inserted, [2] cells still growing.
#include <cstdint>
#include <map>
#include <string>

#include "cell_homes.hpp"
#include "fix.h"
#include "sempp/sim/processes/growth.hpp"

namespace sempp::lammps {

class FixSemGrowth : public LAMMPS_NS::Fix {
 public:
  FixSemGrowth(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_exchange() override;
  double compute_vector(int) override;

 private:
  [[noreturn]] void fail(const std::string& message);
  void grow(double t);
  void schedule_next_event();

  GrowthSettings growth_;
  std::vector<std::uint32_t> target_;  // per atom type - 1
  double ramp_ = 0.0;                  // s
  std::uint64_t seed_ = 1;
  int dim_ = 3;

  std::map<int, std::uint32_t> growing_;  // cell id -> target, for the growing cells this rank is home to
  bool started_ = false;
  EventSchedule events_;
  LAMMPS_NS::bigint next_event_ = -1;
  std::int64_t max_tag_ = 0;  // largest atom id ever used (every rank)
  double inserted_ = 0.0;     // every rank
};

}  // namespace sempp::lammps
