#include "sempp/sim/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sempp/core/error.hpp"
#include "sempp/integrate/rng.hpp"

namespace sempp {

namespace {

// Lattice point with integer indices (i, j, k): hexagonal rows in 2D, fcc (sum of indices even,
// cubic period spacing sqrt 2) in 3D.
Vec3 lattice_point(int dim, int i, int j, int k, double spacing) {
  if (dim == 2) return {spacing * (i + 0.5 * (j & 1)), spacing * std::sqrt(3.0) / 2.0 * j, 0.0};
  const double h = spacing / std::sqrt(2.0);  // half the cubic period
  return {h * i, h * j, h * k};
}

bool on_lattice(int dim, int i, int j, int k) { return dim == 2 || ((i + j + k) % 2 + 2) % 2 == 0; }

}  // namespace

std::vector<Vec3> close_packed_ball(int dim, int n, double spacing) {
  require(dim == 2 || dim == 3, "dimension", "2 or 3", dim);
  require(n >= 1, "elements", ">= 1", n);
  require(spacing > 0.0, "spacing", "> 0 m", spacing);
  const double density = dim == 2 ? 2.0 / std::sqrt(3.0) : std::sqrt(2.0);  // points per spacing^dim
  const double volume_factor = dim == 2 ? std::numbers::pi : 4.0 / 3.0 * std::numbers::pi;
  const double radius = std::pow(n / (density * volume_factor), 1.0 / dim) * spacing + 3.0 * spacing;
  const int m = static_cast<int>(std::ceil(radius / spacing * 2.0)) + 2;
  struct Candidate {
    double r2;
    Vec3 p;
  };
  std::vector<Candidate> candidates;
  const int mk = dim == 3 ? m : 0;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -mk; k <= mk; ++k) {
        if (!on_lattice(dim, i, j, k)) continue;
        const Vec3 p = lattice_point(dim, i, j, k, spacing);
        if (norm2(p) <= radius * radius) candidates.push_back({norm2(p), p});
      }
  // Nearest first; ties broken by coordinates so the result is a pure function of the input.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.r2 != b.r2) return a.r2 < b.r2;
    if (a.p.x != b.p.x) return a.p.x < b.p.x;
    if (a.p.y != b.p.y) return a.p.y < b.p.y;
    return a.p.z < b.p.z;
  });
  std::vector<Vec3> out;
  for (int k = 0; k < n; ++k) out.push_back(candidates[k].p);
  return out;
}

std::vector<Vec3> close_packed_box(int dim, const Vec3& lo, const Vec3& hi, double spacing) {
  require(spacing > 0.0, "spacing", "> 0 m", spacing);
  std::vector<Vec3> out;
  const double step_x = dim == 2 ? spacing : spacing / std::sqrt(2.0);
  const double step_y = dim == 2 ? spacing * std::sqrt(3.0) / 2.0 : spacing / std::sqrt(2.0);
  const int ni = static_cast<int>(std::ceil((hi.x - lo.x) / step_x)) + 1;
  const int nj = static_cast<int>(std::ceil((hi.y - lo.y) / step_y)) + 1;
  const int nk = dim == 3 ? static_cast<int>(std::ceil((hi.z - lo.z) / step_x)) + 1 : 1;
  const double tol = 1e-9 * spacing;
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j)
      for (int k = 0; k < nk; ++k) {
        if (!on_lattice(dim, i, j, k)) continue;
        const Vec3 p = lo + lattice_point(dim, i, j, k, spacing);
        if (p.x < hi.x - tol && p.y < hi.y - tol && (dim == 2 || p.z < hi.z - tol)) out.push_back(p);
      }
  return out;
}

void jitter(std::vector<Vec3>& points, int dim, double amplitude, std::uint64_t seed, std::uint64_t key) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto u = rng::uniforms({seed, rng::Stream::Initialization, key, k});
    for (int a = 0; a < dim; ++a) points[k][a] += amplitude * (2.0 * u[a] - 1.0);
  }
}

CellId add_cell_at(Engine& engine, std::uint16_t type, const Vec3& centre, const std::vector<Vec3>& points, double drag) {
  const CellId id = engine.add_cell(type);
  for (const Vec3& p : points) {
    ElementInit init;
    init.position = centre + p;
    init.cell = id;
    init.drag = drag;
    engine.add_element(init);
  }
  return id;
}

}  // namespace sempp
