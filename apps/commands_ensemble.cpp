// `sempp ensemble`: replicas of a scenario with distinct seeds, for every combination of varied
// values, each a child `sempp run` process, J at once; then DIR/ensemble.json and DIR/summary.csv.
//
//   DIR/runs/<variation>/r<k>/      the run of replica k (seed base + k, in every variation)
//   DIR/runs/<variation>/r<k>.log   its stdout and stderr
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/ensemble.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/run.hpp"
#include "sempp/io/scenario_file.hpp"

extern char** environ;

namespace sempp::cli {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct EnsembleOptions {
  std::string file, out;
  std::optional<int> replicas;
  std::vector<std::string> vary, sets;
  std::optional<int> jobs;  // default: every core
  std::optional<std::uint64_t> seed;
  bool resume = false;
};

struct Run {
  const io::Variation* variation = nullptr;
  int replica = 0;
  std::uint64_t seed = 0;
  std::string rel;       // runs/<variation>/r<k>, in DIR
  std::string dir, log;  // DIR/rel, and DIR/rel.log
  std::vector<std::string> command;
  std::string status = "pending";  // pending, running, finished, interrupted, failed
  bool kept = false;               // --resume: finished before, not rerun
  std::string failure;             // "exit 2", "signal 9 (Killed)", "cannot start: ..."
  double wall = 0;

  std::string label() const { return variation->name + " r" + std::to_string(replica); }
};

// Everything the ensemble needs, settled before anything runs.
struct Plan {
  std::string out;
  io::EnsembleSpec spec;
  std::vector<io::Variation> variations;
  std::uint64_t base_seed = 0;
  int jobs = 1;
  std::vector<Run> runs;
};

std::string self_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeError("cannot find the sempp executable (/proc/self/exe): " + ec.message());
  return exe.string();
}

std::vector<std::string> run_overrides(const EnsembleOptions& o, const io::Variation& v) {
  std::vector<std::string> all = o.sets;
  for (const std::string& s : v.overrides()) all.push_back(s);
  return all;
}

std::vector<std::string> run_command(const std::string& exe, const EnsembleOptions& o, const Run& r,
                                     const std::string& flag) {
  std::vector<std::string> c = {exe, "run", o.file, "--out", r.dir, "--seed", std::to_string(r.seed), "--threads", "1"};
  if (!flag.empty()) c.push_back(flag);
  for (const std::string& s : run_overrides(o, *r.variation)) c.insert(c.end(), {"--set", s});
  return c;
}

// --resume: keeps a run whose manifest says finished (refusing one of another scenario); returns
// the flag of `sempp run` for the others: --resume with a checkpoint, else --force (from scratch).
std::string plan_resume(const EnsembleOptions& o, Run& r) {
  const fs::path manifest = fs::path(r.dir) / "manifest.json";
  if (!io::file_exists(manifest.string())) return "";
  const auto m = nlohmann::json::parse(io::read_file(manifest.string()), nullptr, false);
  if (!m.is_discarded() && m.value("status", "") == "finished") {
    std::vector<std::string> with = run_overrides(o, *r.variation);
    with.push_back("system.seed=" + std::to_string(r.seed));
    const auto expected = nlohmann::json::parse(io::to_json_text(io::load_scenario(o.file, with).resolved));
    if (m.value("scenario", nlohmann::json()) != expected)
      throw InputError("cannot resume: " + r.dir + " holds a finished run of another scenario (the file, --set or "
                       "--vary changed): remove it or choose another --out");
    r.kept = true;
    r.status = "finished";
    r.wall = m.value("wall_seconds", 0.0);
    return "";
  }
  return io::file_exists((fs::path(r.dir) / "checkpoint" / "state.ckpt").string()) ? "--resume" : "--force";
}

Plan make_plan(const EnsembleOptions& o) {
  Plan p;
  const io::LoadedScenario loaded = io::load_scenario(o.file, o.sets);
  p.spec = io::ensemble_spec(loaded.resolved, o.replicas, o.vary);
  p.variations = io::cartesian_product(p.spec.vary);
  io::reject_set_conflicts(o.sets, p.spec.vary);
  io::validate_variations(o.file, o.sets, p.spec.vary, p.variations);
  p.base_seed = o.seed.value_or(loaded.scenario.system.seed);
  const auto max_seed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (p.base_seed > max_seed - static_cast<std::uint64_t>(p.spec.replicas - 1))
    throw InputError("--seed: base + replicas - 1 must stay below 2^63 (got " + std::to_string(p.base_seed) + ")");
  p.jobs = io::checked_thread_count(o.jobs.value_or(0), "--jobs");
  p.out = o.out.empty() ? (fs::path("out") / (fs::path(o.file).stem().string() + "-ensemble")).string() : o.out;
  if (!o.resume && (fs::exists(fs::path(p.out) / "ensemble.json") || fs::exists(fs::path(p.out) / "runs")))
    throw InputError("output directory " + p.out + " already holds an ensemble: use --resume to complete it, or remove it");

  const std::string exe = self_executable();
  for (const io::Variation& v : p.variations)
    for (int k = 0; k < p.spec.replicas; ++k) {
      Run r;
      r.variation = &v;
      r.replica = k;
      r.seed = p.base_seed + static_cast<std::uint64_t>(k);
      r.rel = "runs/" + v.name + "/r" + std::to_string(k);
      r.dir = (fs::path(p.out) / r.rel).string();
      r.log = r.dir + ".log";
      const std::string flag = o.resume ? plan_resume(o, r) : "";
      r.command = run_command(exe, o, r, flag);
      p.runs.push_back(std::move(r));
    }
  return p;
}

// Starts a run with stdin from /dev/null and stdout, stderr appended to its log.
pid_t spawn(const Run& r) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, r.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : r.command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // A process group of its own: a Ctrl-C reaches the ensemble only, which forwards it once.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0) throw RuntimeError(std::strerror(rc));
  return pid;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "signal " + std::to_string(WTERMSIG(status)) + " (" + std::string(strsignal(WTERMSIG(status))) + ")";
  return "status " + std::to_string(status);
}

// Runs every run in `todo`, `jobs` at once; `done` is called as each ends. After a stop signal
// no run starts, and each signal is forwarded to the runs going (the first stops them with a
// checkpoint, a second at once); those that stop so are "interrupted".
void run_all(const std::vector<Run*>& todo, int jobs, const std::atomic<int>& stop,
             const std::function<void(Run&)>& done) {
  std::map<pid_t, std::pair<Run*, Clock::time_point>> running;
  std::size_t next = 0;
  int forwarded = 0;
  while ((next < todo.size() && stop.load() == 0) || !running.empty()) {
    for (; forwarded < stop_signals_received(); ++forwarded)
      for (const auto& [pid, run] : running) ::kill(pid, stop.load());
    while (next < todo.size() && stop.load() == 0 && static_cast<int>(running.size()) < jobs) {
      Run& r = *todo[next++];
      try {
        running[spawn(r)] = {&r, Clock::now()};
        r.status = "running";
      } catch (const std::exception& e) {
        r.status = "failed";
        r.failure = std::string("cannot start: ") + e.what();
        done(r);
      }
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw RuntimeError(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Run& r = *it->second.first;
    r.wall = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    running.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    const bool interrupted = stop.load() != 0 && WIFEXITED(status) && WEXITSTATUS(status) == stopped_exit_code(stop.load());
    r.status = ok ? "finished" : interrupted ? "interrupted" : "failed";
    if (!ok && !interrupted) r.failure = exit_text(status);
    done(r);
  }
}

nlohmann::json ensemble_json(const EnsembleOptions& o, const Plan& p, const std::string& started, bool complete) {
  nlohmann::json j;
  j["sempp_version"] = SEMPP_VERSION;
  j["scenario_file"] = o.file;
  j["overrides"] = o.sets;
  j["replicas"] = p.spec.replicas;
  j["base_seed"] = p.base_seed;
  j["seeds"] = nlohmann::json::array();
  for (int k = 0; k < p.spec.replicas; ++k) j["seeds"].push_back(p.base_seed + static_cast<std::uint64_t>(k));
  j["varied_keys"] = nlohmann::json::array();
  for (const io::Vary& v : p.spec.vary) j["varied_keys"].push_back(v.key);
  j["variations"] = nlohmann::json::array();
  for (const io::Variation& v : p.variations) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [key, value] : v.values) values[key] = value;
    j["variations"].push_back({{"name", v.name}, {"values", values}});
  }
  j["jobs"] = p.jobs;
  j["started"] = started;
  if (complete) j["finished"] = io::now_iso();
  j["runs"] = nlohmann::json::array();
  for (const Run& r : p.runs) {
    nlohmann::json e = {{"variation", r.variation->name},
                        {"replica", r.replica},
                        {"seed", r.seed},
                        {"dir", r.rel},
                        {"log", r.rel + ".log"},
                        {"command", r.command},
                        {"status", r.status},
                        {"kept", r.kept},
                        {"wall_seconds", r.wall}};
    if (!r.failure.empty()) e["failure"] = r.failure;
    j["runs"].push_back(e);
  }
  return j;
}

void write_summary(const Plan& p) {
  std::vector<std::pair<const io::Variation*, io::ReplicaStats>> groups;
  for (const io::Variation& v : p.variations) {
    std::vector<io::Table> tables;
    std::vector<std::string> names;
    for (const Run& r : p.runs) {
      if (r.variation != &v || r.status != "finished") continue;
      const std::string path = (fs::path(r.dir) / "observables.csv").string();
      tables.push_back(io::parse_table(io::read_file(path), path));
      names.push_back(r.label());
    }
    if (!tables.empty()) groups.emplace_back(&v, io::replica_stats(tables, names));
  }
  std::vector<std::string> keys;
  for (const io::Vary& v : p.spec.vary) keys.push_back(v.key);
  io::write_file_atomic((fs::path(p.out) / "summary.csv").string(), io::summary_csv(keys, groups));
}

std::string last_line(const std::string& path) {
  if (!io::file_exists(path)) return "";
  std::string text = io::read_file(path);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const std::size_t cut = text.find_last_of('\n');
  return cut == std::string::npos ? text : text.substr(cut + 1);
}

std::string count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

// "4 done, 2 running, 1 failed, ETA 1m20s": the runs so far and the time left at their mean wall
// time, `jobs` at once.
std::string tally(const std::vector<Run*>& todo, int jobs) {
  std::size_t done = 0, running = 0, failed = 0, waiting = 0;
  double wall = 0;
  for (const Run* r : todo) {
    done += r->status == "finished" ? 1 : 0;
    running += r->status == "running" ? 1 : 0;
    failed += r->status == "failed" ? 1 : 0;
    waiting += r->status == "pending" ? 1 : 0;
    if (r->status == "finished") wall += r->wall;
  }
  std::ostringstream o;
  o << done << " done, " << running << " running, " << failed << " failed";
  if (done > 0 && running + waiting > 0) {
    const double left = wall / static_cast<double>(done) * (static_cast<double>(waiting) + 0.5 * static_cast<double>(running)) / jobs;
    o << ", ETA " << std::lround(left) << " s";
  }
  return o.str();
}

void run_ensemble(const EnsembleOptions& o) {
  Plan p = make_plan(o);  // every check before the first file
  const io::DirectoryLock lock(p.out);  // one ensemble writes here (each run also locks its own directory)
  for (const io::Variation& v : p.variations) {
    std::error_code ec;
    const fs::path dir = fs::path(p.out) / "runs" / v.name;
    fs::create_directories(dir, ec);
    if (ec) throw InputError("cannot create output directory " + dir.string() + ": " + ec.message());
  }
  const std::string started = io::now_iso();
  const std::string json_path = (fs::path(p.out) / "ensemble.json").string();
  auto save = [&](bool complete) {
    io::write_file_atomic(json_path, ensemble_json(o, p, started, complete).dump(2) + "\n");
  };
  save(false);

  std::vector<Run*> todo;
  for (Run& r : p.runs)
    if (!r.kept) todo.push_back(&r);
  std::cout << "sempp: ensemble of " << count(p.runs.size(), "run") << " (" << count(p.variations.size(), "variation")
            << " x " << count(static_cast<std::size_t>(p.spec.replicas), "replica") << "), " << p.jobs
            << " at once, output in " << p.out << "\n";
  if (todo.size() < p.runs.size())
    std::cout << "sempp: " << count(p.runs.size() - todo.size(), "finished run") << " kept\n";
  std::cout.flush();
  std::size_t ended = 0;
  const std::atomic<int>& stop = stop_on_signals(false);
  run_all(todo, p.jobs, stop, [&](Run& r) {
    std::cout << "[" << ++ended << "/" << todo.size() << "] " << r.label() << " ";
    if (r.status == "finished") std::cout << "finished (" << seconds_text(r.wall) << ")";
    else if (r.status == "interrupted") std::cout << "interrupted (" << seconds_text(r.wall) << ")";
    else std::cout << "failed (" << r.failure << ")" << (io::file_exists(r.log) ? ", see " + r.log : "");
    std::cout << " | " << tally(todo, p.jobs) << "\n";
    std::cout.flush();
    save(false);
  });
  if (stop.load() != 0) {  // the finished runs are kept, the others continue with --resume
    save(false);
    std::size_t finished = 0, interrupted = 0;
    for (const Run& r : p.runs) {
      finished += r.status == "finished" ? 1 : 0;
      interrupted += r.status == "interrupted" ? 1 : 0;
    }
    std::cerr << "sempp: ensemble interrupted: " << finished << " finished, " << interrupted << " interrupted, "
              << p.runs.size() - finished - interrupted << " not finished; the same command with --resume continues it\n";
    throw CLI::RuntimeError(stopped_exit_code(stop.load()));
  }
  save(true);
  write_summary(p);

  std::size_t failed = 0;
  for (const Run& r : p.runs) {
    if (r.status == "finished") continue;
    if (failed++ == 0) std::cerr << "sempp: failed runs:\n";
    const std::string why = last_line(r.log);
    std::cerr << "  " << r.label() << ": " << r.failure << (why.empty() ? "" : ": " + why) << " (" << r.log << ")\n";
  }
  const std::string summary = (fs::path(p.out) / "summary.csv").string();
  if (failed > 0)
    throw RuntimeError(std::to_string(failed) + " of " + std::to_string(p.runs.size()) + " runs failed; " + summary +
                       " covers the " + std::to_string(p.runs.size() - failed) + " that finished");
  std::cout << "sempp: ensemble finished, summary in " << summary << "\n";
}

}  // namespace

void add_ensemble_command(CLI::App& app) {
  auto o = std::make_shared<EnsembleOptions>();
  auto replicas = std::make_shared<int>(1);
  auto seed = std::make_shared<std::int64_t>(0);  // signed: "-1" is refused, not wrapped
  auto jobs = std::make_shared<int>(1);
  CLI::App* cmd = app.add_subcommand(
      "ensemble", "Run replicas of a scenario (seeds base + 0, 1, ...) for every combination of varied values");
  cmd->add_option("file", o->file, "Scenario file (TOML)")->required();
  auto* replicas_opt =
      cmd->add_option("--replicas", *replicas, "Runs per variation (default: ensemble.replicas of the file, else 1)");
  cmd->add_option("--vary", o->vary,
                  "Vary a key: KEY.PATH=V1,V2,... (repeatable: every combination); replaces ensemble.vary of the file")
      ->take_all();
  cmd->add_option("--out", o->out, "Output directory (default: out/<file stem>-ensemble)");
  auto* jobs_opt = cmd->add_option("--jobs", *jobs, "Runs at once, one thread each, at most the CPUs this process may use (default and 0: all of them)");
  auto* seed_opt = cmd->add_option("--seed", *seed, "Base seed, replica k gets base + k (default: system.seed)")
                        ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", o->sets, "Override a value in every run: KEY.PATH=VALUE (repeatable)")->take_all();
  cmd->add_flag("--resume", o->resume, "Keep the finished runs in the output directory, continue or redo the others");
  cmd->callback([o, replicas, replicas_opt, seed, seed_opt, jobs, jobs_opt] {
    if (replicas_opt->count() > 0) o->replicas = *replicas;
    if (jobs_opt->count() > 0) o->jobs = *jobs;
    if (seed_opt->count() > 0) o->seed = static_cast<std::uint64_t>(*seed);
    run_ensemble(*o);
  });
}

}  // namespace sempp::cli
