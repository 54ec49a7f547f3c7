#include "sempp/cell/anatomy.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace sempp::cell {

namespace {

Vec3 separation(const Box& box, const Vec3& a, const Vec3& b) {
  Vec3 d = box.minimum_image(a - b);
  if (box.dim == 2) d.z = 0.0;
  return d;
}

bool is_sce(const ElementStore& s, Slot i) { return s.alive(i) && s.kind[i] == ElementKind::Sce; }

// Largest angular gap between the directions `angles` (rad, any order) and its bisector.
std::pair<double, double> largest_gap(std::vector<double>& angles) {
  if (angles.empty()) return {2.0 * std::numbers::pi, 0.0};
  std::sort(angles.begin(), angles.end());
  double best = angles.front() + 2.0 * std::numbers::pi - angles.back();  // across +-pi
  double start = angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k)
    if (angles[k] - angles[k - 1] > best) best = angles[k] - angles[k - 1], start = angles[k - 1];
  return {best, start + 0.5 * best};
}

// Position and liveness of every slot, packed for the neighbour visits.
struct Site {
  double x, y, z, alive;
};

std::vector<Site> pack_sites(const ElementStore& s) {
  std::vector<Site> out(s.slots());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < s.slots(); ++i)
    out[i] = {s.position[i].x, s.position[i].y, s.position[i].z, s.alive(static_cast<Slot>(i)) ? 1.0 : 0.0};
  return out;
}

// Calls f(j, d = y_j - y_i, r^2, same_cell) for the live SCE neighbours j of i with r^2 < r2max.
// Whether j belongs to i's cell is read from the list's law index (intra laws come first).
template <class F>
void visit_neighbors(const std::vector<Site>& sites, const neighbors::VerletList& list, const MinimumImage& image,
                     int types, Slot i, double r2max, F&& f) {
  const Site& si = sites[i];
  const Slot* row = list.row(i);
  const std::uint8_t* law = list.law_row(i);
  for (std::uint32_t k = 0; k < list.row_size(i); ++k) {
    const Site& sj = sites[row[k]];
    const Vec3 d = image({sj.x - si.x, sj.y - si.y, sj.z - si.z});
    const double r2 = norm2(d);
    if (r2 < r2max && sj.alive != 0.0) f(row[k], d, r2, law[k] < types);
  }
}

// The nuclei of each cell: centre and ball radius (nucleus_ball_radius).
struct Core {
  Vec3 centre;
  double radius;
};

std::vector<std::vector<Core>> nuclei_by_cell(const ElementStore& s, const std::vector<double>& r_eq_of_type) {
  std::vector<std::vector<Core>> out;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i) || s.kind[i] != ElementKind::Nucleus || s.phi[i] <= 0.0) continue;
    if (out.size() <= s.cell[i]) out.resize(s.cell[i] + 1);
    out[s.cell[i]].push_back({s.position[i], nucleus_ball_radius(s.phi[i], s.radius[i], r_eq_of_type[s.type[i]])});
  }
  return out;
}

// Volume of the intersection of spheres of radii a and b whose centres are d apart.
double lens_volume(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) return 4.0 / 3.0 * std::numbers::pi * std::pow(std::min(a, b), 3);
  return std::numbers::pi * (a + b - d) * (a + b - d) * (d * d + 2.0 * d * (a + b) - 3.0 * (a - b) * (a - b)) /
         (12.0 * d);
}

// Half the angle under which, from an element, the part of a disc of radius rc at distance d that
// lies within radius R of the element is seen (0 when out of reach).
double covered_half_angle(double rc, double d, double R) {
  if (d - rc >= R || d <= 0.0) return 0.0;
  if (d <= rc) return std::numbers::pi;
  const double tangent = std::sqrt(d * d - rc * rc);
  if (tangent <= R) return std::asin(rc / d);
  return std::acos(std::clamp((d * d + R * R - rc * rc) / (2.0 * d * R), -1.0, 1.0));
}

}  // namespace

double membrane_reach(const MembraneParams& p, int type, int dim) {
  return dim == 2 ? p.radius[type] : std::max(p.radius[type], p.normal_radius[type]);
}

MembraneVerdict classify_membrane(int dim, int type, const std::vector<NeighbourOffset>& near,
                                  const std::vector<NucleusBall>& own_nuclei, const MembraneParams& p) {
  const double r2max = p.radius[type] * p.radius[type];
  if (dim == 2) {
    thread_local std::vector<double> angles;
    angles.clear();
    for (const NeighbourOffset& n : near)
      if (n.same_cell && n.r2 < r2max) angles.push_back(std::atan2(n.d.y, n.d.x));
    // The own nucleus fills the directions it covers, as neighbours would (every 10 degrees).
    for (const NucleusBall& c : own_nuclei) {
      const double half = covered_half_angle(c.radius, norm(c.d), std::sqrt(r2max));
      if (half <= 0.0) continue;
      const double centre = std::atan2(c.d.y, c.d.x), step = 10.0 * std::numbers::pi / 180.0;
      for (double a = -half; a < half; a += step) angles.push_back(std::remainder(centre + a, 2.0 * std::numbers::pi));
      angles.push_back(std::remainder(centre + half, 2.0 * std::numbers::pi));
    }
    const auto [gap, bisector] = largest_gap(angles);
    return {gap > p.beta_threshold, {std::cos(bisector), std::sin(bisector), 0.0}};
  }
  // 3D. The own nucleus counts for the neighbours whose place it takes (the bulk number density
  // times the volume of the element's neighbourhood inside the nucleus ball) -- when the element's
  // neighbours lie on its far side, i.e. when the nucleus, not the outside, is what it borders. An
  // outer-surface element of a thin shell gets no credit.
  double virtual_int = 0.0;
  Vec3 inward{}, toward_nucleus{};
  for (const NucleusBall& c : own_nuclei) {
    const double dist = norm(c.d);
    const double count = p.bulk_density[type] * lens_volume(std::sqrt(r2max), c.radius, dist);
    if (count <= 0.0 || dist <= 0.0) continue;
    virtual_int += count;
    inward += (count / dist) * c.d;
    toward_nucleus += (count / dist) * c.d;
  }
  int n_int = 0, n_ext = 0;
  Vec3 neighbours{};  // sum of unit vectors to the same-cell neighbours within R_3d
  for (const NeighbourOffset& n : near) {
    if (n.r2 >= r2max) continue;
    (n.same_cell ? n_int : n_ext) += 1;
    if (n.same_cell && virtual_int > 0.0 && n.r2 > 0.0) neighbours += (1.0 / std::sqrt(n.r2)) * n.d;
  }
  if (virtual_int > 0.0 && dot(neighbours, toward_nucleus) > 0.0) {
    virtual_int = 0.0;  // the neighbours are on the nucleus's side: this element borders the outside
    inward = Vec3{};
  }
  const bool is_membrane = n_int + virtual_int < p.n_int_threshold || n_ext > p.n_ext_threshold;
  if (is_membrane) {  // the normal, of membrane elements only (0 inside)
    const double rn2 = p.normal_radius[type] * p.normal_radius[type];
    for (const NeighbourOffset& n : near)
      if (n.same_cell && n.r2 < rn2 && n.r2 > 0.0) inward += (1.0 / std::sqrt(n.r2)) * n.d;
  }
  const double len = norm(inward);
  return {is_membrane, is_membrane && len > 0.0 ? (-1.0 / len) * inward : Vec3{}};
}

std::size_t detect_membrane(ElementStore& s, const neighbors::VerletList& list, const Box& box,
                            const MembraneParams& p) {
  const std::size_t n = s.slots();
  const auto cores = nuclei_by_cell(s, p.r_eq);
  const auto sites = pack_sites(s);
  const MinimumImage image(box);
  const int types = static_cast<int>(p.radius.size());
  std::size_t membrane = 0;
#pragma omp parallel for schedule(static) reduction(+ : membrane)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    if (!is_sce(s, i)) {
      s.flags[i] &= ~flag::kMembrane;
      continue;
    }
    thread_local std::vector<NeighbourOffset> near;
    thread_local std::vector<NucleusBall> own;
    near.clear(), own.clear();
    const double reach = membrane_reach(p, s.type[i], box.dim);
    visit_neighbors(sites, list, image, types, i, reach * reach,
                    [&](Slot, const Vec3& d, double r2, bool same) { near.push_back({d, r2, same}); });
    if (s.cell[i] < cores.size())
      for (const Core& c : cores[s.cell[i]]) own.push_back({image(c.centre - s.position[i]), c.radius});
    const MembraneVerdict v = classify_membrane(box.dim, s.type[i], near, own, p);
    s.normal[i] = v.normal;
    if (v.membrane) s.flags[i] |= flag::kMembrane;
    else s.flags[i] &= ~flag::kMembrane;
    membrane += v.membrane ? 1 : 0;
  }
  return membrane;
}

void count_density(ElementStore& s, const neighbors::VerletList& list, const Box& box,
                   const std::vector<double>& radius) {
  const std::size_t n = s.slots();
  const auto sites = pack_sites(s);
  const MinimumImage image(box);
  const int types = static_cast<int>(radius.size());
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    std::uint32_t d_int = 0, d_ext = 0;
    if (is_sce(s, i))
      visit_neighbors(sites, list, image, types, i, radius[s.type[i]] * radius[s.type[i]],
                      [&](Slot, const Vec3&, double, bool same) { (same ? d_int : d_ext) += 1; });
    s.density_int[i] = static_cast<std::uint16_t>(std::min<std::uint32_t>(d_int, 65535));
    s.density_ext[i] = static_cast<std::uint16_t>(std::min<std::uint32_t>(d_ext, 65535));
  }
}


void ShapeSums::add(const Box& box, const Vec3& y) {
  if (n == 0) ref = y;
  const Vec3 d = separation(box, y, ref);
  sum += d;
  second[0] += d.x * d.x, second[1] += d.y * d.y, second[2] += d.z * d.z;
  second[3] += d.x * d.y, second[4] += d.x * d.z, second[5] += d.y * d.z;
  ++n;
}

// Other's sums moved to this ref: d' = d + s with s = other.ref - ref, so
// sum' = sum + n s and <d'_a d'_b> sums gain s_a sum_b + s_b sum_a + n s_a s_b.
void ShapeSums::merge(const Box& box, const ShapeSums& other) {
  if (other.n == 0) return;
  if (n == 0) {
    *this = other;
    return;
  }
  const Vec3 s = separation(box, other.ref, ref), o = other.sum;
  const double k = other.n;
  const std::array<double, 6> shift{2.0 * s.x * o.x + k * s.x * s.x, 2.0 * s.y * o.y + k * s.y * s.y,
                                    2.0 * s.z * o.z + k * s.z * s.z, s.x * o.y + s.y * o.x + k * s.x * s.y,
                                    s.x * o.z + s.z * o.x + k * s.x * s.z, s.y * o.z + s.z * o.y + k * s.y * s.z};
  for (int a = 0; a < 6; ++a) second[a] += other.second[a] + shift[a];
  sum += o + k * s;
  n += other.n;
}

Shape ShapeSums::shape(const Box& box) const {
  Shape sh;
  sh.elements = n;
  if (n == 0) return sh;
  const double w = n;
  const Vec3 mean = (1.0 / w) * sum;
  sh.centroid = box.wrap(ref + mean);
  if (n < 2) return sh;
  const auto& m = second;
  Eigen::Matrix3d C;
  C << m[0] / w - mean.x * mean.x, m[3] / w - mean.x * mean.y, m[4] / w - mean.x * mean.z,
      m[3] / w - mean.x * mean.y, m[1] / w - mean.y * mean.y, m[5] / w - mean.y * mean.z,
      m[4] / w - mean.x * mean.z, m[5] / w - mean.y * mean.z, m[2] / w - mean.z * mean.z;
  const int dim = box.dim;
  const Eigen::Index k = dim;  // 2D: the x-y block only
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C.topLeftCorner(k, k));
  const Eigen::VectorXd l = eig.eigenvalues();  // ascending
  const Eigen::VectorXd v = eig.eigenvectors().col(k - 1);
  sh.major = {v(0), v(1), dim == 3 ? v(2) : 0.0};
  const double l_min = std::max(l(0), 1e-300), l_max = std::max(l(k - 1), l_min);
  sh.elongation = std::sqrt(l_max / l_min);
  return sh;
}

std::vector<Shape> fit_shapes(const ElementStore& s, std::size_t cells, const Box& box) {
  // Serial accumulation in slot order: the same sums for any thread count.
  std::vector<ShapeSums> sums(cells);
  for (Slot i = 0; i < s.slots(); ++i)
    if (is_sce(s, i)) sums[s.cell[i]].add(box, s.position[i]);
  std::vector<Shape> out(cells);
  for (std::size_t c = 0; c < cells; ++c) out[c] = sums[c].shape(box);
  return out;
}

Shape fit_shape(const std::vector<Vec3>& positions, const Box& box) {
  ShapeSums sums;
  for (const Vec3& y : positions) sums.add(box, y);
  return sums.shape(box);
}

NucleusPlan plan_nucleus(const std::vector<Vec3>& positions, const Box& box, double fraction, double radius,
                         double r_eq) {
  NucleusPlan plan;
  plan.centre = fit_shape(positions, box).centroid;
  const std::size_t n = positions.size();
  std::vector<std::pair<double, std::size_t>> by_distance;
  double rg2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d2 = norm2(separation(box, positions[k], plan.centre));
    by_distance.emplace_back(d2, k);
    rg2 += d2;
  }
  const int dim = box.dim;
  const double R = (dim == 3 ? std::sqrt(5.0 / 3.0) : std::sqrt(2.0)) * std::sqrt(rg2 / static_cast<double>(n));
  plan.radius = radius > 0.0 ? radius : std::pow(fraction, 1.0 / dim) * R + 0.5 * r_eq;
  std::sort(by_distance.begin(), by_distance.end());
  const auto remove = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
  for (std::size_t k = 0; k < remove && k + 1 < n; ++k) plan.removed.push_back(by_distance[k].second);
  return plan;
}

Vec3 orient_like(Vec3 axis, const Vec3& previous) {
  const double first = axis.x != 0.0 ? axis.x : axis.y != 0.0 ? axis.y : axis.z;
  if (norm2(previous) > 0.0 ? dot(axis, previous) < 0.0 : first < 0.0) axis = -axis;
  return axis;
}

Vec3 diffuse_polarity(Vec3 p, const std::array<double, 4>& xi, double amp, int dim) {
  if (dim == 2) {
    const double a = amp * xi[0], ca = std::cos(a), sa = std::sin(a);
    return {ca * p.x - sa * p.y, sa * p.x + ca * p.y, 0.0};
  }
  Vec3 kick{amp * xi[0], amp * xi[1], amp * xi[2]};
  kick -= dot(kick, p) * p;
  p += kick;
  return (1.0 / norm(p)) * p;
}

void set_polar_distances(ElementStore& s, const CellTable& cells, const std::vector<Shape>& shapes, const Box& box) {
  const std::size_t n = s.slots();
#pragma omp parallel for schedule(static)
  for (std::size_t ii = 0; ii < n; ++ii) {
    const Slot i = static_cast<Slot>(ii);
    const CellId c = s.cell[i];
    s.polar[i] = is_sce(s, i) && c < shapes.size()
                     ? dot(separation(box, s.position[i], shapes[c].centroid), cells[c].polarity)
                     : 0.0;
  }
}

}  // namespace sempp::cell
