#include "sempp/io/run.hpp"

#include <omp.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "sempp/core/error.hpp"
#include "sempp/io/checkpoint.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/io/vtk.hpp"
#include "sempp/sim/memory_estimate.hpp"
#include "sempp/sim/simulation.hpp"

namespace sempp::io {

namespace fs = std::filesystem;

namespace {

std::string duration_text(double seconds) {
  const long s = std::lround(seconds);
  std::ostringstream o;
  if (s >= 3600) o << s / 3600 << "h" << (s % 3600) / 60 << "m";
  else if (s >= 60) o << s / 60 << "m" << s % 60 << "s";
  else o << s << "s";
  return o.str();
}

class RunOutput final : public RunObserver {
 public:
  RunOutput(std::string dir, const LoadedScenario& loaded, const RunOptions& options, const Checkpoint* resume,
            const std::vector<std::string>& warnings)
      : dir_(std::move(dir)), scenario_json_(to_json_text(loaded.resolved)), options_(options) {
    const bool resuming = resume != nullptr;
    if (resuming) {
      truncate_file(path("observables.csv"), resume->meta.observables_bytes);
      truncate_file(path("cells.csv"), resume->meta.cells_bytes);
      // performance.csv is not cut back: its rows are this machine's, not the state's.
      frames_ = resume->meta.frames;
      if (file_exists(path("manifest.json"))) {
        manifest_ = nlohmann::json::parse(read_file(path("manifest.json")), nullptr, false);
        if (manifest_.is_discarded()) manifest_ = {};
      }
      manifest_["resumed"].push_back(now_iso());
      std::error_code ec;
      fs::remove(path("frames/interrupted.vtp"), ec);
    } else {
      manifest_["started"] = now_iso();
      manifest_["stages"] = nlohmann::json::array();
    }
    observables_ = std::make_unique<AppendFile>(path("observables.csv"), !resuming);
    cells_ = std::make_unique<AppendFile>(path("cells.csv"), !resuming);
    const bool had_performance = resuming && file_exists(path("performance.csv"));
    performance_ = std::make_unique<AppendFile>(path("performance.csv"), !had_performance);
    if (!had_performance)
      performance_->write("process,step,time,elements,wall_seconds,steps_per_second,resident_bytes,peak_resident_bytes,"
                          "neighbour_list_bytes\n");
    process_ = resuming ? manifest_["resumed"].size() : 0;
    header_written_ = resuming;
    manifest_["sempp_version"] = SEMPP_VERSION;
    manifest_["scenario_file"] = options.scenario_path;
    manifest_["scenario"] = nlohmann::json::parse(scenario_json_);
    manifest_["overrides"] = options.overrides;
    manifest_["seed"] = loaded.scenario.system.seed;
    manifest_["threads"] = omp_get_max_threads();
    manifest_["status"] = "running";
    manifest_["warnings"] = warnings;
    write_manifest();
    terminal_ = !options.quiet && options.terminal.value_or(::isatty(STDERR_FILENO) == 1);
    progress_every_ = options.quiet ? 0.0 : terminal_ ? 0.5 : options.progress_seconds;
    clear_ = terminal_ ? "\r\033[K" : "";
    write_file_atomic(path("scenario.toml"), to_toml_text(loaded.resolved) + "\n");
  }

  void stage_begin(const Simulation& sim) override {
    if (!began_) first_step_ = sim.engine().step_index(), began_ = true;
    stage_clock_ = Clock::now();
    stage_first_step_ = sim.engine().step_index();
  }

  void stage_end(const Simulation& sim) override {
    const double wall = seconds_since(stage_clock_);
    const auto steps = sim.engine().step_index() - stage_first_step_;
    const StageDef& st = sim.scenario().stages[sim.stage()];
    nlohmann::json entry = {{"name", st.name},
                            {"steps", steps},
                            {"wall_seconds", wall},
                            {"steps_per_second", wall > 0 ? static_cast<double>(steps) / wall : 0.0}};
    if (resumed_stage_ == sim.stage()) entry["resumed"] = true;
    manifest_["stages"].push_back(entry);
    write_manifest();
    if (terminal_) {
      std::fprintf(stderr, "%s[%zu/%zu %s] done: %llu steps in %s\n", clear_, sim.stage() + 1, sim.scenario().stages.size(),
                   st.name.c_str(), static_cast<unsigned long long>(steps), duration_text(wall).c_str());
    }
  }

  void event(const Simulation& sim, const std::string& text) override {
    const StageDef& st = sim.scenario().stages[sim.stage()];
    std::fprintf(stderr, "%s[%s] t = %s s: %s\n", clear_, st.name.c_str(),
                 format_double(sim.engine().time()).c_str(), text.c_str());
    manifest_["events"].push_back({{"time", sim.engine().time()}, {"stage", st.name}, {"text", text}});
    write_manifest();
  }

  void frame(const Simulation& sim) override {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%06llu.vtp", static_cast<unsigned long long>(sim.frames_written()));
    write_file_atomic(path(name), vtp_frame(sim));
    frames_.emplace_back(sim.engine().time(), fs::path(name).filename().string());
    last_frame_ = path(name);
    write_file_atomic(path("frames/trajectory.pvd"), pvd_collection(frames_));
  }

  void observables(const Simulation& sim) override {
    const Observation o = sim.observe();
    const int dim = sim.scenario().system.dimension;
    if (!header_written_) {
      std::string h;
      for (const auto& [name, v] : o.system) {
        if (!h.empty()) h += ',';
        h += name;
      }
      observables_->write(h + "\n");
      std::string ch = dim == 3 ? "time,cell,type,elements,x,y,z,rg,phi_sum" : "time,cell,type,elements,x,y,rg,phi_sum";
      for (const std::string& c : o.cell_columns) {
        ch += ',';
        ch += c;
      }
      cells_->write(ch + "\n");
      header_written_ = true;
    }
    std::string row;
    for (const auto& [name, v] : o.system) {
      if (!row.empty()) row += ',';
      row += format_double(v);
    }
    observables_->write(row + "\n");
    const std::string t = format_double(sim.engine().time());
    std::string rows;
    for (const auto& c : o.cells) {
      rows += t + "," + std::to_string(c.cell) + "," + std::to_string(c.type) + "," + std::to_string(c.elements) + "," +
              format_double(c.centroid.x) + "," + format_double(c.centroid.y) + "," +
              (dim == 3 ? format_double(c.centroid.z) + "," : "") + format_double(c.rg) + "," + format_double(c.phi_sum);
      for (double v : c.extra) {
        rows += ',';
        rows += format_double(v);
      }
      rows += "\n";
    }
    cells_->write(rows);
    performance_row(sim);
    // Each observation reaches the files at once (`tail -f`); their sizes, which checkpoints
    // record, do not depend on it.
    observables_->flush();
    cells_->flush();
    performance_->flush();
  }

  // One row of performance.csv per observables row: this process's wall time and speed since
  // its previous row, its memory, and the neighbour lists' share of it.
  void performance_row(const Simulation& sim) {
    const double wall = seconds_since(process_clock_);
    const std::uint64_t step = sim.engine().step_index();
    const double rate = wall > last_row_wall_ && last_row_step_ ? static_cast<double>(step - *last_row_step_) / (wall - last_row_wall_) : 0.0;
    const ProcessMemory m = process_memory();
    performance_->write(std::to_string(process_) + "," + std::to_string(step) + "," + format_double(sim.engine().time()) +
                        "," + std::to_string(sim.engine().elements.live()) + "," + format_double(wall) + "," +
                        format_double(rate) + "," + std::to_string(m.resident) + "," + std::to_string(m.peak) + "," +
                        std::to_string(sim.engine().neighbor_list().bytes()) + "\n");
    last_row_wall_ = wall;
    last_row_step_ = step;
  }

  void checkpoint(const Simulation& sim) override {
    observables_->flush();
    cells_->flush();
    performance_->flush();  // before the checkpoint: a reader that sees it finds the rows up to it
    Checkpoint c;
    c.meta.scenario_json = scenario_json_;
    c.meta.observables_bytes = observables_->size();
    c.meta.cells_bytes = cells_->size();
    c.meta.frames = frames_;
    c.state = sim.save_state();
    // The one before stays as state.previous.ckpt: the fallback should the newest be damaged.
    std::error_code ec;
    if (fs::exists(path("checkpoint/state.ckpt"), ec))
      fs::rename(path("checkpoint/state.ckpt"), path("checkpoint/state.previous.ckpt"), ec);
    write_file_atomic(path("checkpoint/state.ckpt"), encode_checkpoint(c));
  }

  // Every step: counts the element-steps; at most every progress_every_ seconds a line: on a
  // terminal rewritten in place, elsewhere one more line of the log.
  void progress(const Simulation& sim) override {
    const auto live = static_cast<double>(sim.engine().elements.live());
    element_steps_ += live;
    if (progress_every_ <= 0 || (++calls_ & 63) != 0) return;
    const auto now = Clock::now();
    if (now - last_print_ < std::chrono::duration<double>(progress_every_)) return;
    const double since = std::chrono::duration<double>(now - last_print_).count();
    last_print_ = now;
    const double rate = (element_steps_ - printed_element_steps_) / since;
    printed_element_steps_ = element_steps_;
    std::uint64_t done = sim.stage_step(), total = 0;
    for (std::size_t k = 0; k < sim.scenario().stages.size(); ++k) {
      total += sim.stage_steps(k);
      if (k < sim.stage()) done += sim.stage_steps(k);
    }
    const double steps_per_second = static_cast<double>(sim.engine().step_index() - first_step_) / seconds_since(process_clock_);
    const double left = static_cast<double>(total - done) / std::max(steps_per_second, 1e-9);
    const StageDef& st = sim.scenario().stages[sim.stage()];
    const auto& rows = sim.engine().cells.rows;
    const auto cells = static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const Cell& c) { return c.alive; }));
    std::fprintf(stderr, "%s[%zu/%zu %s] t = %.4g s of %.4g s | %.1f %% of the run | %zu cells, %.0f elements | %.3g element-steps/s | ETA %s%s",
                 clear_, sim.stage() + 1, sim.scenario().stages.size(), st.name.c_str(),
                 static_cast<double>(sim.stage_step()) * st.dt, st.duration, 100.0 * static_cast<double>(done) / static_cast<double>(std::max<std::uint64_t>(total, 1)),
                 cells, live, rate, duration_text(left).c_str(), terminal_ ? "" : "\n");
    std::fflush(stderr);
  }

  bool stop(const Simulation&, bool exact) override {
    if (options_.stop == nullptr || options_.stop->load(std::memory_order_relaxed) == 0) return false;
    if (!stop_seen_) {
      stop_seen_ = Clock::now();
      std::fprintf(stderr, "%ssempp: stopping at the next step the run can resume exactly from (at most %s; "
                   "interrupt again to quit at once, without a checkpoint)\n",
                   clear_, duration_text(options_.stop_grace_seconds).c_str());
    }
    return exact || seconds_since(*stop_seen_) >= options_.stop_grace_seconds;
  }

  void stopped(const Simulation& sim, bool exact) override {
    write_file_atomic(path("frames/interrupted.vtp"), vtp_frame(sim));
    manifest_["status"] = "interrupted";
    manifest_["interruptions"].push_back({{"at", now_iso()}, {"time", sim.engine().time()}, {"stage", sim.scenario().stages[sim.stage()].name},
                                          {"exact_resume", exact}});
    write_manifest();
    std::fprintf(stderr, "%ssempp: interrupted at t = %s s (stage %s); checkpoint and frames/interrupted.vtp written; "
                 "--resume continues it%s\n",
                 clear_, format_double(sim.engine().time()).c_str(),
                 sim.scenario().stages[sim.stage()].name.c_str(),
                 exact ? " exactly as if never stopped" : " (the last bits will differ from an uninterrupted run: no exact stop point came in time)");
  }

  void finish() {
    observables_->flush();
    cells_->flush();
    performance_->flush();
    manifest_["finished"] = now_iso();
    manifest_["status"] = "finished";
    double wall = 0;
    for (const auto& s : manifest_["stages"]) wall += s["wall_seconds"].get<double>();
    manifest_["wall_seconds"] = wall;
    write_manifest();
  }

  void fail(const std::string& message) {
    manifest_["status"] = "failed";
    manifest_["error"] = message;
    try {
      write_manifest();
    } catch (...) {
    }
  }

  void mark_resumed_stage(std::size_t stage) { resumed_stage_ = stage; }

  RunSummary summary(const Simulation& sim, RunSummary::End end) const {
    RunSummary r;
    r.end = end;
    r.wall_seconds = seconds_since(process_clock_);
    r.steps = sim.engine().step_index() - first_step_;
    r.element_steps = element_steps_;
    r.frames = frames_.size();
    r.warnings = manifest_["warnings"].size();
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir_, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_regular_file(ec)) r.bytes += it->file_size(ec);
    return r;
  }
  const std::string& last_frame() const { return last_frame_; }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }
  std::string path(const std::string& rel) const { return (fs::path(dir_) / rel).string(); }
  void write_manifest() { write_file_atomic(path("manifest.json"), manifest_.dump(2) + "\n"); }

  std::string dir_;
  std::string scenario_json_;
  RunOptions options_;
  nlohmann::json manifest_;
  std::unique_ptr<AppendFile> observables_, cells_, performance_;
  std::size_t process_ = 0;  // 0 for the first process of a run, k for its k-th resume
  bool header_written_ = false;
  std::vector<std::pair<double, std::string>> frames_;
  std::string last_frame_;
  bool terminal_ = false;
  double progress_every_ = 0.0;  // s between progress lines; 0: none
  const char* clear_ = "";       // erases the terminal's progress line before a line of text
  double element_steps_ = 0.0, printed_element_steps_ = 0.0;
  std::uint64_t first_step_ = 0;  // of this process
  bool began_ = false;
  std::optional<Clock::time_point> stop_seen_;
  Clock::time_point stage_clock_ = Clock::now(), last_print_ = Clock::now(), process_clock_ = Clock::now();
  double last_row_wall_ = 0.0;
  std::optional<std::uint64_t> last_row_step_;
  std::uint64_t stage_first_step_ = 0, calls_ = 0;
  std::size_t resumed_stage_ = ~std::size_t{0};
};

std::string gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, bytes < 1e9 ? "%.0f MB" : "%.1f GB", bytes < 1e9 ? bytes / 1e6 : bytes / 1e9);
  return buf;
}

std::optional<fs::path> initial_checkpoint_path(const LoadedScenario& loaded, const std::string& scenario_path) {
  if (!loaded.scenario.initial_checkpoint) return std::nullopt;
  fs::path p(*loaded.scenario.initial_checkpoint);
  if (p.is_relative()) p = fs::path(scenario_path).parent_path() / p;
  return p;
}

// A JSON pointer as a key path: "/stages/1/dt" -> "stages[1].dt".
std::string key_of_pointer(const std::string& pointer) {
  std::string key;
  std::istringstream in(pointer);
  for (std::string part; std::getline(in, part, '/');) {
    if (part.empty()) continue;
    const bool index = std::all_of(part.begin(), part.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
    key += index ? "[" + part + "]" : (key.empty() ? "" : ".") + part;
  }
  return key;
}

// The keys where two resolved scenarios (JSON text) differ: "stages[1].dt, system.seed".
std::string changed_keys(const std::string& before, const std::string& after) {
  const auto a = nlohmann::json::parse(before, nullptr, false), b = nlohmann::json::parse(after, nullptr, false);
  if (a.is_discarded() || b.is_discarded()) return "its resolved scenario";
  std::string out;
  std::size_t shown = 0;
  for (const auto& op : nlohmann::json::diff(a, b)) {
    if (shown++ == 4) {
      out += ", ...";
      break;
    }
    const std::string key = key_of_pointer(op["path"].get<std::string>());
    out += (out.empty() ? "" : ", ") + (key.empty() ? std::string("the whole scenario") : key);
  }
  return out.empty() ? "its resolved scenario" : out;
}

// The checkpoint at `path`; when it cannot be used and a previous one exists, the error says so
// and how to continue from that one.
Checkpoint decode_checkpoint_or_offer(const std::string& path, const std::string& previous) {
  try {
    return decode_checkpoint(read_file(path), path);
  } catch (const std::exception& e) {
    if (previous.empty()) throw;
    throw InputError(std::string(e.what()) + "; the checkpoint before it, " + previous +
                     ", is kept: --resume --previous-checkpoint continues from it");
  }
}

void prepare_directory(const std::string& dir, bool resume, bool force) {
  std::error_code ec;
  const bool had_run = fs::exists(fs::path(dir) / "manifest.json", ec);
  if (!resume && had_run && !force)
    throw InputError("output directory " + dir + " already holds a run: use --resume to continue it or --force to "
                     "overwrite it");
  if (!resume && had_run) {  // --force: clear the old run's files, keep anything else
    for (const char* f : {"manifest.json", "observables.csv", "cells.csv", "performance.csv", "scenario.toml"}) fs::remove(fs::path(dir) / f, ec);
    fs::remove_all(fs::path(dir) / "frames", ec);
    fs::remove_all(fs::path(dir) / "checkpoint", ec);
  }
  for (const char* sub : {"", "frames", "checkpoint"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) throw InputError("cannot create output directory " + (fs::path(dir) / sub).string() + ": " + ec.message());
  }
  // Writable? Probe with a real write, before any simulation work.
  try {
    const std::string probe = (fs::path(dir) / ".write-test").string();
    write_file_atomic(probe, "ok\n");
    fs::remove(probe, ec);
  } catch (const RuntimeError& e) {
    throw InputError(std::string("output directory is not writable: ") + e.what());
  }
}

}  // namespace

std::unique_ptr<Simulation> make_simulation(const LoadedScenario& loaded, const std::string& scenario_path) {
  std::string initial;
  if (const auto path = initial_checkpoint_path(loaded, scenario_path)) {
    const fs::path& p = *path;
    if (!file_exists(p.string())) throw InputError("initial.checkpoint: no file " + p.string());
    Checkpoint c = decode_checkpoint(read_file(p.string()), p.string());
    // Positions keep their three components in any dimension: a 3D state would be flattened.
    const auto written = nlohmann::json::parse(c.meta.scenario_json, nullptr, false);
    const bool known = written.is_object() && written.contains("system") && written["system"].is_object();
    const int dim = known ? written["system"].value("dimension", 0) : 0;
    if (dim != loaded.scenario.system.dimension)
      throw InputError("initial.checkpoint: " + p.string() + " holds a " + std::to_string(dim) + "D state and this scenario is " +
                       std::to_string(loaded.scenario.system.dimension) + "D");
    initial = std::move(c.state);
  }
  return std::make_unique<Simulation>(loaded.scenario, initial);
}

int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(1, CPU_COUNT(&set));
}

int checked_thread_count(int requested, const std::string& option) {
  const int cpus = usable_cpus();
  if (requested < 0) throw InputError(option + " must be >= 0 (0: every usable CPU; got " + std::to_string(requested) + ")");
  if (requested > cpus)
    throw InputError(option + " " + std::to_string(requested) + ": this process may use " + std::to_string(cpus) +
                     (cpus == 1 ? " CPU" : " CPUs") + " (its affinity mask); more threads than CPUs only slow a run down");
  return requested == 0 ? cpus : requested;
}

double available_memory() {
  double bytes = std::numeric_limits<double>::infinity();
  std::istringstream meminfo(file_exists("/proc/meminfo") ? read_file("/proc/meminfo") : "");
  for (std::string line; std::getline(meminfo, line);)
    if (line.starts_with("MemAvailable:")) bytes = std::stod(line.substr(13)) * 1024.0;  // "MemAvailable: N kB"
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit limit{};
    if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) bytes = std::min(bytes, static_cast<double>(limit.rlim_cur));
  }
  return bytes;
}

std::vector<std::string> check_memory(const LoadedScenario& loaded, const std::string& scenario_path, MemoryEstimate* out) {
  std::size_t initial = 0;
  if (const auto p = initial_checkpoint_path(loaded, scenario_path)) {
    std::error_code ec;
    initial = static_cast<std::size_t>(fs::file_size(*p, ec));
    if (ec) initial = 0;  // reported when it is read
  }
  const MemoryEstimate m = estimate_memory(loaded.scenario, initial);
  if (out) *out = m;
  const double free = available_memory();
  if (m.bytes <= free) return {};
  std::ostringstream what;
  what << "the run needs about " << gigabytes(m.bytes) << " (" << format_double(std::round(m.elements)) << " elements, "
       << format_double(std::round(m.cells)) << " cells" << (m.bounded ? "" : " expected by the end of its cell cycle stages")
       << ") and this process can take " << gigabytes(free) << " (MemAvailable, ulimit)";
  if (!m.bounded) return {what.str() + ": it may run out of memory before it ends"};
  throw InputError(what.str() + ": use fewer or smaller cells (cells, lattices, cell_types.*.elements) or a machine with "
                   "more memory");
}

std::string output_directory(const RunOptions& o) {
  if (!o.out_dir.empty()) return o.out_dir;
  return (fs::path("out") / fs::path(o.scenario_path).stem()).string();
}

RunSummary run_scenario(const RunOptions& options) {
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit then fails the write with EFBIG, reported like a full disk
  std::vector<std::string> overrides = options.overrides;
  if (options.seed) overrides.push_back("system.seed=" + std::to_string(*options.seed));
  const LoadedScenario loaded = load_scenario(options.scenario_path, overrides);
  if (options.threads) omp_set_num_threads(checked_thread_count(*options.threads, "--threads"));

  const std::string dir = output_directory(options);
  // One writer: the lock comes before anything in the directory is read or changed. Bad input
  // found before the run starts leaves no directory behind when this run made it.
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  const DirectoryLock lock(dir);
  std::optional<Checkpoint> resume;
  std::unique_ptr<Simulation> simulation;
  std::vector<std::string> warnings;
  try {
    const fs::path newest = fs::path(dir) / "checkpoint" / "state.ckpt", previous = fs::path(dir) / "checkpoint" / "state.previous.ckpt";
    const std::string ck = (options.previous_checkpoint ? previous : newest).string();
    if (options.resume) {
      if (!file_exists(ck)) throw InputError("cannot resume: no checkpoint at " + ck);
      resume = decode_checkpoint_or_offer(ck, !options.previous_checkpoint && file_exists(previous.string()) ? previous.string() : "");
      if (const std::string now = to_json_text(loaded.resolved); resume->meta.scenario_json != now)
        throw InputError("cannot resume: the scenario (file and --set overrides) differs from the one that wrote " + ck +
                         " in " + changed_keys(resume->meta.scenario_json, now));
    }
    warnings = check_memory(loaded, options.scenario_path);
    simulation = make_simulation(loaded, options.scenario_path);
    if (resume) {
      simulation->load_state(resume->state);
      std::string().swap(resume->state);  // loaded: only the metadata is needed from here on
      if (options.previous_checkpoint)  // the damaged newest is kept aside, not rotated into the fallback
        fs::rename(newest, fs::path(dir) / "checkpoint" / "state.damaged.ckpt", ec);
    }
    // The lists (box size), the first stage's walls and the time steps, before any output exists.
    for (std::string& w : simulation->check_start()) warnings.push_back(std::move(w));
    prepare_directory(dir, options.resume, options.force);
  } catch (const std::exception&) {
    if (!existed) fs::remove_all(dir, ec);
    throw;
  }
  Simulation& sim = *simulation;
  for (const std::string& w : warnings) std::cerr << "sempp: warning: " << w << "\n";

  RunOutput out(dir, loaded, options, resume ? &*resume : nullptr, warnings);
  if (resume) out.mark_resumed_stage(sim.stage());
  try {
    if (!sim.run(out)) return out.summary(sim, RunSummary::End::Interrupted);
  } catch (const GuardError& e) {  // Simulation::run wrote the state it stopped in as a frame
    const std::string message = std::string(e.what()) + "; final frame: " + out.last_frame();
    out.fail(message);
    throw GuardError(message);
  } catch (const std::exception& e) {
    out.fail(e.what());
    throw;
  }
  out.finish();
  return out.summary(sim, RunSummary::End::Finished);
}

std::string RunSummary::text() const {
  char rate[32], size[32];
  std::snprintf(rate, sizeof rate, "%.3g", wall_seconds > 0 ? element_steps / wall_seconds : 0.0);
  const double mb = static_cast<double>(bytes) / 1e6;
  std::snprintf(size, sizeof size, mb < 10 ? "%.2f MB" : "%.0f MB", mb);
  std::ostringstream o;
  o << duration_text(wall_seconds) << ", " << steps << " steps, " << rate << " element-steps/s, " << frames
    << (frames == 1 ? " frame, " : " frames, ") << size << " written, " << warnings << (warnings == 1 ? " warning" : " warnings");
  return o.str();
}

}  // namespace sempp::io
