#include "scenario_dynamics.hpp"

#include "sempp/sim/simulation.hpp"

namespace sempp::lammps {

ScenarioDynamics::ScenarioDynamics(const Scenario& sc) {
  std::vector<potentials::ScaledParams> scaled;
  const EngineConfig cfg = engine_config(sc, scaled);
  noise = cfg.noise;
  seed = cfg.seed;
  dim = sc.system.dimension;
  sce_drag = cfg.sce_drag;
  for (std::size_t t = 0; t < sc.types.size(); ++t) nucleus_drag.push_back(sc.types[t].nucleus_drag * scaled[t].eta);
}

}  // namespace sempp::lammps
