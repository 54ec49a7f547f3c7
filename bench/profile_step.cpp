// The steps that bench/profile-step samples with perf: the Cells1000 workload of
// bench/workloads.hpp (L fcc cells per axis), 20 warm-up steps, then `steps` steps of a growing
// colony (`inserts` copies of random elements per 1,000 steps, phi ramped over 400 steps, as in
// bench_engine's Growth). With PERF_CTL_FIFO and PERF_ACK_FIFO set (perf record --control), perf
// samples those steps only.
//   usage: profile_step L steps inserts_per_1000_steps
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "sempp/integrate/rng.hpp"
#include "workloads.hpp"

namespace {

// Sends a command ("enable", "disable") to perf record --control and waits for its "ack".
void perf_control(const char* command) {
  const char* ctl = std::getenv("PERF_CTL_FIFO");
  const char* ack = std::getenv("PERF_ACK_FIFO");
  if (!ctl || !ack) return;
  std::ofstream(ctl) << command << std::endl;
  std::string reply;
  std::ifstream(ack) >> reply;
}

__attribute__((noinline)) void run_profiled_steps(sempp::Engine& e, int steps, double rate) {
  double due = 0.0;
  std::uint64_t k = 0;
  for (int n = 0; n < steps; ++n) {
    for (due += rate; due >= 1.0; due -= 1.0) {
      const auto r = sempp::rng::uniforms({7, sempp::rng::Stream::Growth, k++, 0});
      const auto slots = static_cast<sempp::Slot>(e.elements.slots());
      auto s = std::min<sempp::Slot>(slots - 1, static_cast<sempp::Slot>(r[0] * slots));
      while (!e.elements.alive(s)) s = (s + 1) % slots;
      e.insert_copy(s, 400 * e.dt());
    }
    e.step();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: profile_step L steps inserts_per_1000_steps\n");
    return 2;
  }
  omp_set_num_threads(1);
  auto e = sempp::bench::fcc_workload(std::atoi(argv[1]), true);
  e->run(20);
  const auto builds = e->neighbor_list().builds();
  perf_control("enable");
  run_profiled_steps(*e, std::atoi(argv[2]), std::atof(argv[3]) / 1000.0);
  perf_control("disable");
  std::printf("elements=%zu rebuilds=%zu\n", e->elements.live(), e->neighbor_list().builds() - builds);
  return 0;
}
