#pragma once
// `sempp run`: a scenario run with its output directory
//
//   manifest.json     version, resolved scenario, seed, threads, times, steps/s per stage
//   scenario.toml     the resolved scenario (every key, defaults included, SI units)
//   frames/           frame_NNNNNN.vtp (VTK PolyData) and trajectory.pvd (open this in ParaView)
//   observables.csv   whole-system time series
//   cells.csv         per-cell time series, long format
//   checkpoint/       state.ckpt: the complete state, for --resume
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sempp {
class Simulation;
}

namespace sempp::io {

struct LoadedScenario;

struct RunOptions {
  std::string scenario_path;
  std::string out_dir;  // default: out/<scenario file stem>
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  int threads = 0;  // 0: OpenMP's default
  bool resume = false;
  bool force = false;            // overwrite an existing run directory
  std::optional<bool> progress;  // default: when stderr is a terminal
  // Non-zero (a signal's number, say) asks the run to stop: at the next step a resumed run
  // repeats exactly (Simulation::run), or after stop_grace_seconds at the next step, with a
  // checkpoint, frames/interrupted.vtp and the manifest's status "interrupted". The library
  // installs no signal handler: the CLI's set this, a host such as Python sets it its own way.
  const std::atomic<int>* stop = nullptr;
  double stop_grace_seconds = 5.0;
};

enum class RunEnd { Finished, Interrupted };

// Runs to completion or to a requested stop; throws InputError before any simulation work for
// bad input, RuntimeError when the run cannot continue (the last checkpoint is kept).
RunEnd run_scenario(const RunOptions& options);

// The simulation a scenario starts with, its [initial] checkpoint (a path relative to the scenario
// file) loaded.
std::unique_ptr<Simulation> make_simulation(const LoadedScenario& loaded, const std::string& scenario_path);

// The output directory run_scenario uses for these options.
std::string output_directory(const RunOptions& options);

}  // namespace sempp::io
