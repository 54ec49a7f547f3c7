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
struct MemoryEstimate;
}

namespace sempp::io {

struct LoadedScenario;

struct RunOptions {
  std::string scenario_path;
  std::string out_dir;  // default: out/<scenario file stem>
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;  // none: OpenMP's default; 0: every usable CPU (checked_thread_count)
  bool resume = false;
  bool previous_checkpoint = false;  // with resume: from checkpoint/state.previous.ckpt (the newest is damaged)
  bool force = false;            // overwrite an existing run directory
  // Progress on stderr: on a terminal one line kept up to date and a line as each stage ends;
  // elsewhere (a pipe, a scheduler's log) a line every progress_seconds (0: none). quiet: none of
  // them (and no summary from the CLI).
  double progress_seconds = 30.0;
  bool quiet = false;
  std::optional<bool> terminal;  // default: whether stderr is a terminal
  // Non-zero (a signal's number, say) asks the run to stop: at the next step a resumed run
  // repeats exactly (Simulation::run), or after stop_grace_seconds at the next step, with a
  // checkpoint, frames/interrupted.vtp and the manifest's status "interrupted". The library
  // installs no signal handler: the CLI's set this, a host such as Python sets it its own way.
  const std::atomic<int>* stop = nullptr;
  double stop_grace_seconds = 5.0;
};

// How a run ended, with what the end-of-run summary reports.
struct RunSummary {
  enum class End { Finished, Interrupted } end = End::Finished;
  double wall_seconds = 0;          // this process
  std::uint64_t steps = 0;          // this process
  double element_steps = 0;         // sum over its steps of the live elements
  std::uint64_t frames = 0;         // frames of the run (all processes)
  std::uint64_t bytes = 0;          // size of the output directory
  std::size_t warnings = 0;
  std::string text() const;         // "12.3 s, 60000 steps, 2.1e+06 element-steps/s, ..."
};

// Runs to completion or to a requested stop; throws InputError before any simulation work for
// bad input, RuntimeError when the run cannot continue (the last checkpoint is kept).
RunSummary run_scenario(const RunOptions& options);

// The simulation a scenario starts with, its [initial] checkpoint (a path relative to the scenario
// file) loaded.
std::unique_ptr<Simulation> make_simulation(const LoadedScenario& loaded, const std::string& scenario_path);

// CPUs this process may run on (sched_getaffinity: a scheduler's or taskset's share, not the
// machine's count).
int usable_cpus();

// The thread count for --threads or --jobs: 0 means every usable CPU; more than usable_cpus()
// is refused (InputError naming `option`): threads beyond the CPUs only slow a run down.
int checked_thread_count(int requested, const std::string& option);

// Bytes this process can still take: the smaller of the system's available memory
// (/proc/meminfo MemAvailable) and the address-space and data limits (ulimit -v, prlimit --as).
double available_memory();

// The estimated peak memory of the run (sim/memory_estimate.hpp) against available_memory(),
// before anything is allocated: above it, InputError with the estimate and what to change when
// the estimate bounds the run, a warning (returned) when cells divide (an expectation).
std::vector<std::string> check_memory(const LoadedScenario& loaded, const std::string& scenario_path, MemoryEstimate* out = nullptr);

// The output directory run_scenario uses for these options.
std::string output_directory(const RunOptions& options);

}  // namespace sempp::io
