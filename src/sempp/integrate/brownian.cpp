#include "sempp/integrate/brownian.hpp"

#include <cmath>

namespace sempp {

namespace {

Vec3 displacement(const ElementStore& s, Slot i, const Vec3& force, int dim, const Noise& noise,
                  const std::vector<double>& sce_drag, const StepInfo& info) {
  return brownian_displacement(force, s.drag[i], sce_drag[s.type[i]], s.id[i], dim, noise, info);
}

}  // namespace

StepResult brownian_step(ElementStore& s, const std::vector<Vec3>& force, const Box& box, const Noise& noise,
                         const std::vector<double>& sce_drag, const StepInfo& info) {
  const std::size_t n = s.slots();
  const int dim = box.dim;
  Slot bad = kNoSlot;
  double max2 = 0.0;
  bool plate = false;
#pragma omp parallel for schedule(static) reduction(min : bad) reduction(max : max2) reduction(|| : plate)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if ((s.flags[i] & (flag::kDead | flag::kFrozen)) != 0) continue;
    if ((s.flags[i] & flag::kPlate) != 0) {
      plate = true;
      continue;
    }
    const Vec3 dx = displacement(s, i, force[i], dim, noise, sce_drag, info);
    const Vec3 next = s.position[i] + dx;
    if (is_finite(next)) {
      s.position[i] = next;
      max2 = std::max(max2, norm2(dx));
    } else {
      bad = std::min(bad, i);  // keeps its last position for the report
    }
  }
  if (plate) {
    // The plate moves rigidly by the mean of its members' displacements, summed in slot order (the
    // same at any thread count). For equal drags this is each member moving with the mean force
    // f^ (forces and loads) plus the mean noise: a body of drag n eta and diffusion D / n.
    Vec3 sum{};
    std::size_t members = 0;
    for (Slot i = 0; i < n; ++i)
      if ((s.flags[i] & (flag::kDead | flag::kFrozen | flag::kPlate)) == flag::kPlate)
        sum += displacement(s, i, force[i], dim, noise, sce_drag, info), ++members;
    const Vec3 dx = (1.0 / static_cast<double>(members)) * sum;
    for (Slot i = 0; i < n; ++i)
      if ((s.flags[i] & (flag::kDead | flag::kFrozen | flag::kPlate)) == flag::kPlate) {
        const Vec3 next = s.position[i] + dx;
        if (is_finite(next)) s.position[i] = next, max2 = std::max(max2, norm2(dx));
        else bad = std::min(bad, i);
      }
  }
  return {bad, std::sqrt(max2)};
}

}  // namespace sempp
