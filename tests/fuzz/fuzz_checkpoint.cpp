// libFuzzer target: checkpoint bytes -> decode_checkpoint (header, version, checksum, metadata)
// -> the simulation state reader (Simulation::load_state, and the [initial] checkpoint path) ->
// the pre-run checks and one step. The input is decoded as it is, then again with its checksum
// recomputed, so that mutations reach the state reader instead of stopping at the CRC. Rejection
// must be InputError or RuntimeError; a state that loads must be runnable (GuardError allowed).
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "sempp/core/error.hpp"
#include "sempp/io/checkpoint.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

using namespace sempp;

namespace {
// The scenario whose runs wrote the corpus (checkpoint_scenario.toml, make-checkpoint-corpus).
const Scenario& scenario() {
  static const Scenario s = io::load_scenario(SEMPP_FUZZ_SCENARIO).scenario;
  return s;
}

void run_one_step(Simulation& sim) {
  (void)sim.check_start();
  if (sim.finished()) return;
  sim.engine().step();
}

void load(std::string_view bytes) {
  const io::Checkpoint c = io::decode_checkpoint(bytes, "fuzz.ckpt");
  try {
    Simulation resumed(scenario());
    resumed.load_state(c.state);
    run_one_step(resumed);
  } catch (const InputError&) {
  } catch (const RuntimeError&) {  // GuardError included
  }
  Simulation started(scenario(), c.state);  // as an [initial] checkpoint
  run_one_step(started);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {  // the same bytes with a valid checksum
      if (bytes.size() < 4) return 0;
      const auto crc = static_cast<std::uint32_t>(
          crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size() - 4)));
      std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
    }
    try {
      load(bytes);
    } catch (const InputError&) {
    } catch (const RuntimeError&) {
    }
  }
  return 0;
}
