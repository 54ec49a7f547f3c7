#pragma once
// fix ID all sem/migration FILE: polarity (Sec. 2.2.2) and polarity-driven migration (Sec. 4.2,
// Eq. 17) of FILE's [processes.polarity] and [processes.migration] under LAMMPS, safe under
// domain decomposition (the home ranks of cell_homes.hpp):
//  - the migrating cells are the molecules of `migration.types` present at the first run's setup;
//    each one's polarity and track live on its home only;
//  - every polarity interval (from the first run's first step) the ranks send each migrating
//    cell's partial shape sums (cell::ShapeSums of their SCEs, unwrapped) to its home, which fits
//    the shape and takes the next polarity (next_polarity: the shape's major axis with its sign
//    kept, or the imposed direction with rotational noise keyed by seed, step, cell);
//  - event k of every migrating cell falls at k `interval` after that start (the step forced to
//    reneighbor): the cell's atoms go to its home, which picks among its steady SCEs, in atom id
//    order, one front and one rear element (cell::polar_pick, the native noise keys); every rank
//    starts the rear's removal (phi 1 -> 0 over T_p; fix sem/ramp deletes it at 0) and inserts the
//    copies of the fronts (ids in cell order, whatever the rank count).
// Native picks are made in the engine's slot order, so a LAMMPS run follows the native one in
// distribution, not pick for pick. Needs fix sem/ramp and the property/atom columns; not
// supported: restart files, cells made after the first run (they do not migrate, as natively
// those born after the stage's start). Clock: t = (step - 1) dt, as fix sem/ramp's.
// Global vector: [1] coupled events, [2] migrating cells, [3] mean net displacement of their
// centroids since the start (m), [4] mean path length (m), [5] mean |predicted displacement| (m).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cell_homes.hpp"
#include "fix.h"
#include "sempp/cell/anatomy.hpp"
#include "sempp/sim/processes/anatomy.hpp"
#include "sempp/sim/processes/remodeling.hpp"

namespace sempp::lammps {

class FixSemMigration : public LAMMPS_NS::Fix {
 public:
  FixSemMigration(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  void pre_exchange() override;
  double compute_vector(int) override;

 private:
  // A migrating cell, on its home rank.
  struct Track {
    Vec3 polarity{};           // unit, 0 before the first evaluation
    Vec3 origin{}, last{};     // centroid at the start and at the last event (m, unwrapped)
    double path = 0.0;         // sum of the centroid's moves between events (m)
    Vec3 predicted{};          // sum over events of (y_front - y_rear) / N (m)
  };

  [[noreturn]] void fail(const std::string& message);
  double now() const;
  bool migrates(int i) const;
  std::map<int, cell::Shape> home_shapes();
  void update_polarity();
  void migrate(double t);
  void schedule_next_event();

  PolaritySettings polarity_;
  MigrationSettings migration_;
  std::uint64_t seed_ = 1;
  int dim_ = 3;

  std::map<int, Track> tracks_;  // cell id -> track, for the cells this rank is home to
  bool started_ = false;
  LAMMPS_NS::bigint first_step_ = 0;     // the first run's first step
  LAMMPS_NS::bigint polarity_every_ = 1; // steps between polarity evaluations
  EventSchedule events_;                 // from the first run's first step
  LAMMPS_NS::bigint next_event_ = -1;
  std::int64_t max_tag_ = 0;  // largest atom id ever used (every rank)
  int last_cell_ = -1;        // largest cell id at the first setup (every rank)
  double moves_ = 0.0;        // coupled events made (every rank)
};

}  // namespace sempp::lammps
