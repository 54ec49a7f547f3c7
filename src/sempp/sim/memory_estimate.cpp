#include "sempp/sim/memory_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "sempp/core/element_store.hpp"
#include "sempp/sim/processes/cell_cycle.hpp"

namespace sempp {

double bytes_per_element(int dimension) { return dimension == 3 ? 1400.0 : 700.0; }

namespace {

bool runs(const StageDef& st, const char* process) {
  return std::find(st.processes.begin(), st.processes.end(), process) != st.processes.end();
}

// Elements of one cell when the run starts and at most later (growth to the type's N).
double cell_elements(const Scenario& sc, const std::string& type, CellShape shape, std::optional<int> elements) {
  const int n = sc.types[sc.type_index(type)].elements;
  return shape == CellShape::Element ? 1.0 : shape == CellShape::Grow ? n : elements.value_or(n);
}

}  // namespace

MemoryEstimate estimate_memory(const Scenario& sc, std::size_t initial_state_bytes) {
  MemoryEstimate m;
  double largest_n = 0;
  for (const CellTypeDef& t : sc.types) largest_n = std::max(largest_n, static_cast<double>(t.elements));
  for (const CellDef& c : sc.cells) m.cells += 1, m.elements += cell_elements(sc, c.type, c.shape, c.elements);
  for (const LatticeDef& l : sc.lattices) {
    const double sites = static_cast<double>(l.count[0]) * l.count[1] * (sc.system.dimension == 3 ? l.count[2] : 1);
    m.cells += sites;
    m.elements += sites * cell_elements(sc, l.type, l.shape, l.elements);
  }
  if (initial_state_bytes > 0) {  // its slots: an upper bound from the bytes a slot takes in the state
    std::size_t per_slot = 0;
    ElementStore{}.for_each_column([&](const auto& column) { per_slot += sizeof(column[0]); });
    const double slots = static_cast<double>(initial_state_bytes) / static_cast<double>(per_slot);
    m.elements += slots;
    m.cells += slots;  // at most one cell per element
  }
  double cycling = 0;
  for (const StageDef& st : sc.stages)
    if (runs(st, "cell_cycle")) cycling += st.duration;
  if (cycling > 0) {
    const auto it = sc.processes.find("cell_cycle");
    const ProcessConfig c = with_defaults(*find_process("cell_cycle"), it == sc.processes.end() ? ProcessConfig{} : it->second);
    double cycle = 0;
    for (const cell::CyclePhase& p : cell_cycle_settings(c).model.phases) cycle += p.mean;
    const double factor = std::exp2(cycling / std::max(cycle, 1e-300));
    m.cells *= factor;
    m.elements = std::max(m.elements, m.cells * 2.0 * largest_n);
    m.bounded = false;
  }
  m.bytes = kBaseBytes + m.elements * bytes_per_element(sc.system.dimension) + m.cells * kBytesPerCell;
  return m;
}

}  // namespace sempp
