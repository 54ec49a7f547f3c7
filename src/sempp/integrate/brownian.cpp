#include "sempp/integrate/brownian.hpp"

#include <cmath>

#include "sempp/integrate/rng.hpp"

namespace sempp {

StepResult brownian_step(ElementStore& s, const std::vector<Vec3>& force, const Box& box, const Noise& noise,
                         const std::vector<double>& sce_drag, const StepInfo& info) {
  const std::size_t n = s.slots();
  const int dim = box.dim;
  Slot bad = kNoSlot;
  double max2 = 0.0;
#pragma omp parallel for schedule(static) reduction(min : bad) reduction(max : max2)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if ((s.flags[i] & (flag::kDead | flag::kFrozen)) != 0) continue;
    const double eta = s.drag[i];
    Vec3 dx = (info.dt / eta) * force[i];
    if (noise.mode != Noise::Mode::Off) {
      const double d = noise.mode == Noise::Mode::Temperature ? kBoltzmann * noise.temperature / eta
                                                              : noise.diffusion * sce_drag[s.type[i]] / eta;
      const double amp = std::sqrt(2.0 * d * info.dt);
      const auto xi = rng::normals({info.seed, rng::Stream::BrownianNoise, info.step, s.id[i]});
      for (int a = 0; a < dim; ++a) dx[a] += amp * xi[a];
    }
    const Vec3 next = s.position[i] + dx;
    if (is_finite(next)) {
      s.position[i] = next;
      max2 = std::max(max2, norm2(dx));
    } else {
      bad = std::min(bad, i);  // keeps its last position for the report
    }
  }
  return {bad, std::sqrt(max2)};
}

}  // namespace sempp
