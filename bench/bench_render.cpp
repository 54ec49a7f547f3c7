// Rendering a frame of 100,000 elements at 1024 x 1024 (issue #26 target: under 0.5 s on one core),
// 2D and 3D (default iso camera, shaded spheres).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "sempp/sim/initial_state.hpp"
#include "sempp/viz/render.hpp"

namespace {

sempp::io::Frame big_frame(int dim, int n) {
  sempp::io::Frame f;
  const auto pts = sempp::close_packed_ball(dim, n, 1e-6);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    f.points.push_back(pts[k]);
    f.fields["cell"].push_back(static_cast<double>(k / 1000));
    f.fields["type"].push_back(0);
    f.fields["kind"].push_back(0);
    f.fields["radius"].push_back(0);
    f.fields["phi"].push_back(1);
    f.fields["membrane"].push_back(k % 3 == 0);
  }
  return f;
}

void BM_Render(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const auto frame = big_frame(dim, 100000);
  sempp::viz::RenderOptions o;
  o.width = o.height = 1024;
  o.r_eq_of_type = {1e-6};
  o.three_d = dim == 3;
  const auto view = sempp::viz::fit_view({frame}, 1e-6);
  const std::string path = (std::filesystem::temp_directory_path() / "sempp-bench-render.png").string();
  for (auto _ : state) sempp::viz::render_png(frame, o, view, path);
  state.counters["elements"] = static_cast<double>(frame.points.size());
}

}  // namespace

BENCHMARK(BM_Render)->Arg(2)->Arg(3)->ArgName("dim")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
