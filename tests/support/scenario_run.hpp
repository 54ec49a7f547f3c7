#pragma once
// Running the scenario files of scenarios/ from tests: load with overrides, watch every step,
// read observables and cell columns, count a cell's connected pieces.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

namespace sempp::test_support {

// scenarios/NAME.toml with --set style overrides, checked as `sempp run` checks it.
inline std::unique_ptr<Simulation> load(const std::string& name, const std::vector<std::string>& overrides = {}) {
  auto loaded = io::load_scenario(std::string(SEMPP_SOURCE_DIR) + "/scenarios/" + name + ".toml", overrides);
  auto sim = std::make_unique<Simulation>(loaded.scenario);
  sim->check_start();
  return sim;
}

// Runs the simulation, calling `each` after every step.
inline void run_each_step(Simulation& sim, std::function<void(const Simulation&)> each) {
  struct EachStep : RunObserver {
    std::function<void(const Simulation&)> each;
    void progress(const Simulation& s) override { each(s); }
  } o;
  o.each = std::move(each);
  sim.run(o);
}

// A column of observables.csv.
inline double value_of(const Observation& o, const std::string& name) {
  for (const auto& [n, v] : o.system)
    if (n == name) return v;
  ADD_FAILURE() << "no observable " << name;
  return 0.0;
}

// A process's per-cell column of cells.csv, one value per cell row.
inline std::vector<double> cell_column(const Observation& o, const std::string& name) {
  const auto k = static_cast<std::size_t>(std::find(o.cell_columns.begin(), o.cell_columns.end(), name) -
                                          o.cell_columns.begin());
  std::vector<double> out;
  if (k == o.cell_columns.size()) {
    ADD_FAILURE() << "no cell column " << name;
    return out;
  }
  for (const auto& row : o.cells) out.push_back(row.extra.at(k));
  return out;
}

// Pieces of a point set linked within `link` (union-find over all pairs; open boundaries).
inline int pieces(const std::vector<Vec3>& x, double link) {
  std::vector<std::size_t> root(x.size());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](std::size_t a) {
    while (root[a] != a) a = root[a] = root[root[a]];
    return a;
  };
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = a + 1; b < x.size(); ++b)
      if (norm(x[a] - x[b]) < link) root[find(a)] = find(b);
  int n = 0;
  for (std::size_t a = 0; a < x.size(); ++a) n += find(a) == a ? 1 : 0;
  return n;
}

// Pieces of cell c's SCEs linked within `link`.
inline int clusters(const Engine& e, CellId c, double link) {
  const ElementStore& s = e.elements;
  std::vector<Vec3> x;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i) && s.cell[i] == c && s.kind[i] == ElementKind::Sce) x.push_back(s.position[i]);
  return pieces(x, link);
}

}  // namespace sempp::test_support
