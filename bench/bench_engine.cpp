// Element-steps per second of the engine on the workloads of ../shared/bench/README.md,
// 1 and 2 threads. Run: build/release/bench/bench_engine (see bench/README.md).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <string>
#include <utility>

#include "sempp/cell/anatomy.hpp"
#include "sempp/integrate/rng.hpp"
#include "sempp/io/files.hpp"
#include "workloads.hpp"

namespace {

// One engine step per iteration; sets `elements` and `element_steps_per_s`, returns the element-steps.
double timed_steps(benchmark::State& state, sempp::Engine& e) {
  std::int64_t steps = 0;
  for (auto _ : state) {
    e.step();
    ++steps;
  }
  const double n = static_cast<double>(e.elements.live());
  state.counters["elements"] = n;
  state.counters["element_steps_per_s"] = benchmark::Counter(n * static_cast<double>(steps), benchmark::Counter::kIsRate);
  return n * static_cast<double>(steps);
}

void run_workload(benchmark::State& state, bool cells) {
  const int L = static_cast<int>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  auto engine = sempp::bench::fcc_workload(L, cells);
  engine->run(20);  // warm-up: first list build, memory
  const auto builds = engine->neighbor_list().builds();
  timed_steps(state, *engine);
  state.counters["rebuilds"] = static_cast<double>(engine->neighbor_list().builds() - builds);
}

// Cell anatomy passes on the Cells1000 workload, against one force evaluation of the same system.
void run_anatomy(benchmark::State& state, int what) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  auto e = sempp::bench::fcc_workload(static_cast<int>(state.range(0)), true);
  e->run(20);
  const auto& list = e->current_neighbor_list();
  sempp::cell::MembraneParams mp;
  mp.radius = {1.45};
  mp.normal_radius = {2.0};
  mp.n_int_threshold = 17;
  mp.n_ext_threshold = 0;
  mp.r_eq = {1.0};
  mp.bulk_density = {sempp::cell::bulk_density_3d(1.0)};
  for (auto _ : state) {
    switch (what) {
      case 0: e->compute_forces(); break;
      case 1: sempp::cell::detect_membrane(e->elements, list, e->config().box, mp); break;
      case 2: sempp::cell::count_density(e->elements, list, e->config().box, {1.5}); break;
      case 3: benchmark::DoNotOptimize(sempp::cell::fit_shapes(e->elements, e->cells.size(), e->config().box)); break;
    }
  }
  state.counters["elements"] = static_cast<double>(e->elements.live());
}

// A growing system (Sec. 4.3): the Cells1000 workload with `range(2)` insertions per 1,000 steps,
// each a copy of a random element with phi ramped over 400 steps (a colony's cells of ~150
// elements duplicating every 0.4 s insert about 0.5 per step per 32,000 elements). Element-steps
// per second count the live elements of each step; 0 insertions is the static reference.
void run_growth(benchmark::State& state) {
  const int L = static_cast<int>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const double rate = static_cast<double>(state.range(2)) / 1000.0;
  auto e = sempp::bench::fcc_workload(L, true);
  e->run(20);
  const auto builds = e->neighbor_list().builds(), relists = e->neighbor_list().relists();
  double element_steps = 0.0, due = 0.0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    for (due += rate; due >= 1.0; due -= 1.0) {
      const auto r = sempp::rng::uniforms({7, sempp::rng::Stream::Growth, k++, 0});
      const auto slots = static_cast<sempp::Slot>(e->elements.slots());
      auto s = std::min<sempp::Slot>(slots - 1, static_cast<sempp::Slot>(r[0] * slots));
      while (!e->elements.alive(s)) s = (s + 1) % slots;  // the next live element
      e->insert_copy(s, 400 * e->dt());
    }
    e->step();
    element_steps += static_cast<double>(e->elements.live());
  }
  state.counters["elements"] = static_cast<double>(e->elements.live());
  state.counters["element_steps_per_s"] = benchmark::Counter(element_steps, benchmark::Counter::kIsRate);
  state.counters["rebuilds"] = static_cast<double>(e->neighbor_list().builds() - builds);
  state.counters["relists"] = static_cast<double>(e->neighbor_list().relists() - relists);
}

// One full neighbour-list rebuild (compaction, sort by bin, both lists) of the Cells1000 workload.
void run_rebuild(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  auto e = sempp::bench::fcc_workload(static_cast<int>(state.range(0)), true);
  e->run(20);
  for (auto _ : state) e->rebuild_now();
  state.counters["elements"] = static_cast<double>(e->elements.live());
  state.counters["bytes_per_element"] = static_cast<double>(e->neighbor_list().bytes()) / static_cast<double>(e->elements.live());
}

// Cost per element-step against size (Cells1000, one thread) and, in its own process (filter
// '^Memory'), the peak memory of a 10^7-element system with its lists.
void run_scaling(benchmark::State& state) {
  omp_set_num_threads(1);
  auto e = sempp::bench::fcc_workload(static_cast<int>(state.range(0)), true);
  e->run(2);
  const double element_steps = timed_steps(state, *e), n = static_cast<double>(e->elements.live());
  state.counters["ns_per_element_step"] =
      benchmark::Counter(element_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["list_bytes_per_element"] = static_cast<double>(e->neighbor_list().bytes()) / n;
  state.counters["peak_rss_bytes_per_element"] = static_cast<double>(sempp::io::process_memory().peak) / n;
}

void BM_OneCell(benchmark::State& state) { run_workload(state, false); }
void BM_Cells1000(benchmark::State& state) { run_workload(state, true); }

}  // namespace

// As in the LAMMPS baseline: 300 timed steps at L = 20 (32,000 elements), 100 at L = 40 (256,000).
void register_all() {
  using Fn = void (*)(benchmark::State&);
  for (auto [name, fn] : {std::pair<const char*, Fn>{"OneCell", BM_OneCell}, std::pair<const char*, Fn>{"Cells1000", BM_Cells1000}})
    for (int L : {20, 40})
      for (int threads : {1, 2})
        benchmark::RegisterBenchmark(name, fn)
            ->Args({L, threads})
            ->ArgNames({"L", "threads"})
            ->Iterations(L <= 20 ? 300 : 100)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
  for (int threads : {1, 2})
    for (int rate : {0, 500, 2000})
      benchmark::RegisterBenchmark("Growth", run_growth)
          ->Args({20, threads, rate})
          ->ArgNames({"L", "threads", "inserts_per_1000_steps"})
          ->Iterations(1000)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  for (int L : {20, 40})
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark("Rebuild", run_rebuild)
          ->Args({L, threads})
          ->ArgNames({"L", "threads"})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  for (int L : {14, 20, 30, 40, 63})  // 10,976 to 1,000,188 elements
    benchmark::RegisterBenchmark("Scaling", run_scaling)
        ->Arg(L)
        ->ArgName("L")
        ->Iterations(L <= 20 ? 200 : L <= 40 ? 50 : 10)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  benchmark::RegisterBenchmark("Memory", run_scaling)  // 10,061,824 elements
      ->Arg(136)
      ->ArgName("L")
      ->Iterations(2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  const char* anatomy[] = {"Anatomy/Forces", "Anatomy/Membrane", "Anatomy/Density", "Anatomy/ShapeFit"};
  for (int k = 0; k < 4; ++k)
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(anatomy[k], [k](benchmark::State& st) { run_anatomy(st, k); })
          ->Args({20, threads})
          ->ArgNames({"L", "threads"})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
}

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
