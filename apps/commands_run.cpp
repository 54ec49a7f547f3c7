// `sempp run`, `sempp check`, `sempp schema` and `sempp lammps-data`: scenario files (`sempp ensemble`:
// commands_ensemble.cpp).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/checkpoint.hpp"
#include "sempp/forces/stability.hpp"
#include "sempp/io/ensemble.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/run.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/memory_estimate.hpp"
#include "sempp/sim/schema.hpp"
#include "sempp/sim/simulation.hpp"

namespace sempp::cli {

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<io::RunOptions>();
  auto seed = std::make_shared<std::int64_t>(0);  // signed: "-1" is refused, not wrapped
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario file; writes frames, tables and checkpoints");
  cmd->add_option("file", opt->scenario_path, "Scenario file (TOML)")->required();
  cmd->add_option("--out", opt->out_dir, "Output directory (default: out/<file stem>)");
  cmd->add_option("--threads", opt->threads, "Threads, at most the CPUs this process may use (default and 0: all of them)");
  auto* seed_opt = cmd->add_option("--seed", *seed, "Seed, overrides system.seed")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", opt->overrides, "Override a value: KEY.PATH=VALUE (repeatable), e.g. stages.relax.dt=1e-4")
      ->take_all();
  auto* resume = cmd->add_flag("--resume", opt->resume, "Continue the run in the output directory from its last checkpoint");
  cmd->add_flag("--previous-checkpoint", opt->previous_checkpoint,
                "With --resume: continue from the checkpoint before the last (when the last is damaged)")
      ->needs(resume);
  cmd->add_flag("--force", opt->force, "Overwrite an existing run in the output directory");
  cmd->add_option("--progress", opt->progress_seconds,
                  "Seconds between progress lines when stderr is not a terminal (default 30; 0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", opt->quiet, "No progress, stage lines or summary (warnings and errors still shown)");
  cmd->callback([opt, seed, seed_opt] {
    if (seed_opt->count() > 0) opt->seed = static_cast<std::uint64_t>(*seed);
    const std::atomic<int>& stop = stop_on_signals(true);
    opt->stop = &stop;
    const io::RunSummary summary = io::run_scenario(*opt);
    if (summary.end == io::RunSummary::End::Interrupted) throw CLI::RuntimeError(stopped_exit_code(stop.load()));
    std::cout << "sempp: run finished";
    if (!opt->quiet) std::cout << " (" << summary.text() << ")";
    std::cout << ", output in " << io::output_directory(*opt) << "\n";
  });
}

void add_check_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("check", "Validate a scenario file and print its derived parameters");
  cmd->add_option("file", *file, "Scenario file (TOML)")->required();
  cmd->add_option("--set", *overrides, "Override a value: KEY.PATH=VALUE (repeatable)")->take_all();
  cmd->callback([file, overrides] {
    const io::LoadedScenario loaded = io::load_scenario(*file, *overrides);
    const Scenario& s = loaded.scenario;
    std::vector<potentials::ScaledParams> scaled;
    const EngineConfig cfg = engine_config(s, scaled);
    MemoryEstimate memory;
    std::vector<std::string> warnings = io::check_memory(loaded, *file, &memory);  // before allocating
    const auto simulation = io::make_simulation(loaded, *file);
    Simulation& sim = *simulation;
    // The first stage's walls and processes and every stage's time step, before anything is
    // reported valid.
    for (std::string& w : sim.check_start()) warnings.push_back(std::move(w));
    for (const std::string& w : warnings) std::cerr << "sempp: warning: " << w << "\n";
    const io::EnsembleSpec ensemble = io::ensemble_spec(loaded.resolved, std::nullopt, {});
    const std::vector<io::Variation> variations = io::cartesian_product(ensemble.vary);
    io::validate_variations(*file, *overrides, ensemble.vary, variations);  // as `sempp ensemble` would
    std::cout << *file << ": valid " << s.system.dimension << "D scenario\n\ncell types (Eq. 6):\n";
    for (std::size_t t = 0; t < s.types.size(); ++t) {
      const auto& p = scaled[t];
      std::cout << "  " << s.types[t].name << ": N = " << s.types[t].elements << ", r_eq = " << format_double(p.r_eq)
                << " m, eta = " << format_double(p.eta) << " N s/m, kappa = " << format_double(p.kappa)
                << " N/m, u0_intra = " << format_double(p.u0) << " J, u0_inter = "
                << format_double(p.u0 * s.types[t].inter_strength) << " J\n";
      if (s.system.noise.diffusion)
        std::cout << "    noise: D = " << format_double(*s.system.noise.diffusion) << " m^2/s\n";
      else if (s.system.noise.temperature.value_or(0) > 0)
        std::cout << "    noise: D = k_B T / eta = " << format_double(kBoltzmann * *s.system.noise.temperature / p.eta)
                  << " m^2/s at T = " << format_double(*s.system.noise.temperature) << " K\n";
    }
    std::cout << "\nneighbour lists: skin = " << format_double(cfg.skin) << " m\n";
    std::cout << "initial state: " << sim.engine().cells.size() << " cells, " << sim.engine().elements.live()
              << " elements\n";
    char peak[96];
    std::snprintf(peak, sizeof peak, "%.3g GB for %.4g elements and %.4g cells", memory.bytes / 1e9, memory.elements, memory.cells);
    std::cout << "peak memory (estimate, docs/hardening.md): " << peak
              << (memory.bounded ? " at most\n" : " expected at the end of its cell cycle stages: divisions are random, this bounds nothing\n");
    const double bound = sim.engine().stable_time_step();
    std::cout << "stability bound of the initial state (noise-free Euler, docs/model.md): dt < "
              << format_double(bound) << " s\n";
    const TimeStepLimits limits = time_step_limits(cfg.pairs, cfg.sce_drag, s.system.dimension);
    std::cout << "stability estimate from the stiffest law (docs/hardening.md): dt < " << format_double(limits.packed)
              << " s for close-packed elements (a warning above), an isolated pair diverges above "
              << format_double(limits.pair) << " s (refused)\n\nstages:\n";
    for (std::size_t k = 0; k < s.stages.size(); ++k) {
      const StageDef& st = s.stages[k];
      std::cout << "  " << k << " " << st.name << ": " << format_double(st.duration) << " s, dt = " << format_double(st.dt)
                << " s, " << sim.stage_steps(k) << " steps";
      if (!st.processes.empty()) {
        std::cout << ", processes:";
        for (const auto& p : st.processes) std::cout << " " << p;
      }
      if (!st.mechanics) std::cout << "  (mechanics held: nothing moves)";
      else if (st.dt > bound) std::cout << "  (dt above the initial stability bound)";
      std::cout << "\n";
    }
    if (ensemble.replicas > 1 || !ensemble.vary.empty())
      std::cout << "\nensemble (sempp ensemble): " << ensemble.replicas << " replicas x " << variations.size()
                << " variations = " << ensemble.replicas * variations.size() << " runs\n";
  });
}

void add_schema_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("schema", "Print the reference of every scenario key (Markdown)");
  cmd->callback([] { std::cout << scenario_schema().markdown(); });
}

void add_lammps_data_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto state = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  auto pad = std::make_shared<double>(10e-6);
  CLI::App* cmd = app.add_subcommand(
      "lammps-data", "Write a scenario's initial state, or a run's checkpoint, as a LAMMPS data file for sempp-lammps");
  cmd->add_option("file", *file, "Scenario file (TOML); its laws are what pair_style sem reads")->required();
  cmd->add_option("--state", *state, "Checkpoint of a run of this scenario (DIR/checkpoint/state.ckpt) instead of its initial state");
  cmd->add_option("-o,--out", *out, "Data file to write")->required();
  cmd->add_option("--pad", *pad, "Margin around the elements along open axes (m, default 1e-5)");
  cmd->add_option("--set", *overrides, "Override a value: KEY.PATH=VALUE (repeatable)")->take_all();
  cmd->callback([file, state, out, overrides, pad] {
    const io::LoadedScenario loaded = io::load_scenario(*file, *overrides);
    const auto sim = io::make_simulation(loaded, *file);
    if (!state->empty()) sim->load_state(io::decode_checkpoint(io::read_file(*state), *state).state);
    io::write_file_atomic(*out, io::lammps_data(sim->engine(), "sempp " SEMPP_VERSION " state of " + *file, *pad));
    std::cout << "sempp: " << sim->engine().elements.live() << " elements written to " << *out << "\n";
  });
}

void add_from_lammps_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto dump = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  auto timestep = std::make_shared<std::optional<std::uint64_t>>();
  CLI::App* cmd = app.add_subcommand(
      "from-lammps", "Turn a snapshot of a sempp-lammps dump into a native state (a checkpoint for a scenario's initial.checkpoint)");
  cmd->add_option("file", *file, "Scenario file (TOML) whose cell types the atoms have; its own cells are not added")->required();
  cmd->add_option("dump", *dump, "LAMMPS text dump: dump custom ... id mol type x y z d_phi i_phistate d_radius")->required();
  cmd->add_option("-o,--out", *out, "Checkpoint to write")->required();
  cmd->add_option("--timestep", *timestep, "Snapshot to take (default: the last)");
  cmd->add_option("--set", *overrides, "Override a value: KEY.PATH=VALUE (repeatable)")->take_all();
  cmd->callback([file, dump, out, overrides, timestep] {
    const io::LoadedScenario loaded = io::load_scenario(*file, *overrides);
    const io::LammpsSnapshot snap = io::read_lammps_dump(io::read_file(*dump), *dump, *timestep);
    const auto sim = io::simulation_from_lammps(loaded.scenario, snap, *dump);
    io::Checkpoint c;
    c.meta.scenario_json = io::to_json_text(loaded.resolved);
    c.state = sim->save_state();
    io::write_file_atomic(*out, io::encode_checkpoint(c));
    std::cout << "sempp: " << sim->engine().elements.live() << " elements in " << sim->engine().cells.alive_count()
              << " cells (timestep " << snap.timestep << ") written to " << *out << "; start a scenario from it with\n"
              << "  [initial]\n  checkpoint = \"" << *out << "\"\n";
  });
}

}  // namespace sempp::cli
