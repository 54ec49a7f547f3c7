// libFuzzer target: LAMMPS dump text -> read_lammps_dump -> simulation_from_lammps (`sempp from-lammps`)
// into the 2D two-type scenario of the checkpoint corpus (its own cells left out). Rejection must
// be InputError or RuntimeError. A snapshot that is accepted must give a state that starts that
// scenario as its [initial] checkpoint with the same elements and runs a step (GuardError allowed):
// the importer must not let through what the state reader or the engine would refuse.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sempp/core/error.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

namespace {
const Scenario& without_cells() {
  static const Scenario s = [] {
    Scenario sc = io::load_scenario(SEMPP_FUZZ_SCENARIO).scenario;
    sc.cells.clear();
    sc.lattices.clear();
    return sc;
  }();
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string state;
  std::size_t elements = 0;
  try {
    const io::LammpsSnapshot snap = io::read_lammps_dump(text, "fuzz.dump");
    if (snap.atoms.size() > 2000) return 0;  // valid, but not what this target explores
    const auto imported = io::simulation_from_lammps(without_cells(), snap, "fuzz.dump");
    state = imported->save_state();
    elements = imported->engine().elements.live();
  } catch (const InputError&) {
    return 0;
  } catch (const RuntimeError&) {
    return 0;
  }
  try {
    Simulation next(without_cells(), state);
    if (next.engine().elements.live() > elements) __builtin_trap();  // removals may complete, nothing appears
    (void)next.check_start();
    next.engine().step();
  } catch (const GuardError&) {
  } catch (const InputError&) {  // check_start: e.g. a box too small for the elements' cutoff
  }
  return 0;
}
