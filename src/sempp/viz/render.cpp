#include "sempp/viz/render.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

#include "sempp/core/error.hpp"

namespace sempp::viz {

// ---- Palettes --------------------------------------------------------------------------------

Rgb okabe_ito(int k) {
  static const Rgb colors[] = {{0.000, 0.000, 0.000}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914},
                               {0.000, 0.620, 0.451}, {0.941, 0.894, 0.259}, {0.000, 0.447, 0.698},
                               {0.835, 0.369, 0.000}, {0.800, 0.475, 0.655}};
  return colors[((k % 8) + 8) % 8];
}

Rgb category_color(int k) { return okabe_ito(1 + (std::max(0, k) % 7)); }

Rgb cell_color(std::uint32_t cell) {
  // Golden-angle hues, alternating lightness: neighbouring ids look different.
  const double h = std::fmod(cell * 0.618033988749895, 1.0) * 6.0;
  const double s = 0.65, v = cell % 2 ? 0.80 : 0.95;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

Rgb ramp_color(double t) {
  // Piecewise-linear through five viridis anchors.
  static const Rgb anchors[] = {{0.267, 0.005, 0.329}, {0.231, 0.322, 0.545}, {0.129, 0.569, 0.549},
                                {0.369, 0.788, 0.384}, {0.993, 0.906, 0.144}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(t));
  const double u = t - k;
  const Rgb &a = anchors[k], &b = anchors[k + 1];
  return {a.r + (b.r - a.r) * u, a.g + (b.g - a.g) * u, a.b + (b.b - a.b) * u};
}

Rgb polarity_color(double p, double p_max) {
  const Rgb grey{0.85, 0.85, 0.85}, front{0.93, 0.24, 0.62}, back{0.18, 0.70, 0.30};
  const double u = p_max > 0 ? std::clamp(std::abs(p) / p_max, 0.0, 1.0) : 0.0;
  const Rgb& c = p >= 0 ? front : back;
  return {grey.r + (c.r - grey.r) * u, grey.g + (c.g - grey.g) * u, grey.b + (c.b - grey.b) * u};
}

Rgb phase_color(int phase) {
  static const Rgb colors[] = {{0.60, 0.60, 0.60}, {0.25, 0.55, 0.85}, {0.90, 0.55, 0.15}, {0.80, 0.20, 0.25}};
  return colors[std::clamp(phase, 0, 3)];
}

const std::vector<std::pair<std::string, ColorBy>>& color_names() {
  static const std::vector<std::pair<std::string, ColorBy>> names = {
      {"cell", ColorBy::Cell},         {"phase", ColorBy::Phase},       {"membrane", ColorBy::Membrane},
      {"polarity", ColorBy::Polarity}, {"phi", ColorBy::Phi},           {"signal", ColorBy::Signal},
      {"ligand", ColorBy::Ligand},     {"receptor", ColorBy::Receptor}, {"density_int", ColorBy::DensityInt},
      {"density_ext", ColorBy::DensityExt}};
  return names;
}

std::optional<ColorBy> color_by_name(const std::string& name) {
  for (const auto& [n, c] : color_names())
    if (n == name) return c;
  return std::nullopt;
}

bool is_categorical(ColorBy c) { return c == ColorBy::Cell || c == ColorBy::Phase || c == ColorBy::Membrane; }

// ---- Camera ----------------------------------------------------------------------------------

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFov = 30.0 * kPi / 180.0;  // perspective: full opening angle fitted to the box

Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

}  // namespace

std::optional<Camera> named_view(const std::string& name) {
  static const std::map<std::string, std::pair<double, double>> views = {
      {"top", {0, 90}},    {"bottom", {0, -90}}, {"front", {0, 0}},          {"back", {180, 0}},
      {"right", {90, 0}}, {"left", {-90, 0}},   {"iso", {45, 35.26438968}}};
  const auto it = views.find(name);
  if (it == views.end()) return std::nullopt;
  Camera c;
  c.azimuth = it->second.first, c.elevation = it->second.second;
  return c;
}

Projected Projection::operator()(const Vec3& p) const {
  const Vec3 d = p - center;
  const double depth = dot(d, toward);
  const double f = distance > 0 ? distance / std::max(1e-3 * distance, distance - depth) : 1.0;
  return {cx + scale * f * dot(d, right), cy - scale * f * dot(d, up), depth, f};
}

Projection make_projection(const Camera& camera, const Bounds& box, int width, int height,
                           const std::vector<Vec3>& points, double margin) {
  const double a = camera.azimuth * kPi / 180.0, e = std::clamp(camera.elevation, -90.0, 90.0) * kPi / 180.0;
  Projection p;
  p.toward = {std::sin(a) * std::cos(e), -std::cos(a) * std::cos(e), std::sin(e)};
  p.right = {std::cos(a), std::sin(a), 0.0};
  p.up = cross(p.toward, p.right);
  p.center = camera.center ? *camera.center : 0.5 * (box.lo + box.hi);
  p.cx = 0.5 * width, p.cy = 0.5 * height;
  const double radius = 0.5 * norm(box.hi - box.lo);
  p.distance = camera.perspective ? std::max(radius, 1e-12) / std::sin(0.5 * kFov) : 0.0;
  // The largest scale at which every corner of the box (or every point, grown) lies in the image.
  double s = 1e300;
  p.scale = 1.0;
  auto fit = [&](const Vec3& q, double grow) {
    const Projected r = p(q);
    const double dx = std::abs(r.x - p.cx) + grow * r.factor, dy = std::abs(r.y - p.cy) + grow * r.factor;  // at scale 1
    if (dx > 0) s = std::min(s, 0.5 * width / dx);
    if (dy > 0) s = std::min(s, 0.5 * height / dy);
  };
  if (points.empty())
    for (int c = 0; c < 8; ++c) fit({c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y, c & 4 ? box.hi.z : box.lo.z}, 0);
  for (const Vec3& q : points) fit(q, margin);
  p.scale = (s < 1e300 ? s : 1.0) * camera.zoom;
  return p;
}

namespace {

// The light: from the upper left, in front; the viewer along +z; H the Blinn-Phong half vector.
struct Light {
  double lx, ly, lz, hx, hy, hz;
};
const Light kLight = [] {
  const double x = -0.45, y = 0.55, z = 0.85, l = std::sqrt(x * x + y * y + z * z);
  const double h = std::sqrt(x * x / (l * l) + y * y / (l * l) + (z / l + 1) * (z / l + 1));
  return Light{x / l, y / l, z / l, x / l / h, y / l / h, (z / l + 1) / h};
}();

}  // namespace

Rgb shade(const Rgb& base, double nx, double ny, double nz) {
  // Diffuse from ambient 0.35 up to the base colour itself where the normal faces the light;
  // specular 0.3 with exponent 64, narrow enough to leave the base colour there (legend swatches
  // are found in the picture).
  const Light& L = kLight;
  const double diffuse = 0.35 + 0.65 * std::max(0.0, nx * L.lx + ny * L.ly + nz * L.lz);
  double sp = std::max(0.0, nx * L.hx + ny * L.hy + nz * L.hz);
  sp *= sp, sp *= sp, sp *= sp, sp *= sp, sp *= sp, sp *= sp;  // ^64
  const double white = 0.3 * sp;
  return {std::min(1.0, base.r * diffuse + white), std::min(1.0, base.g * diffuse + white),
          std::min(1.0, base.b * diffuse + white)};
}

// ---- Sections and order ----------------------------------------------------------------------

Section parse_section(const std::string& text, double default_thickness) {
  const auto bad = [&] {
    return InputError("--section expects AXIS=VALUE[:THICKNESS] in metres, AXIS x, y or z (e.g. z=0:2e-6; got \"" +
                      text + "\")");
  };
  if (text.size() < 3 || text[1] != '=' || (text[0] != 'x' && text[0] != 'y' && text[0] != 'z')) throw bad();
  Section s;
  s.axis = text[0] - 'x';
  const std::string rest = text.substr(2);
  const auto colon = rest.find(':');
  double value = 0, thickness = default_thickness;
  try {
    std::size_t used = 0;
    value = std::stod(rest.substr(0, colon), &used);
    if (used != (colon == std::string::npos ? rest.size() : colon)) throw bad();
    if (colon != std::string::npos) {
      const std::string t = rest.substr(colon + 1);
      thickness = std::stod(t, &used);
      if (used != t.size()) throw bad();
    }
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (!std::isfinite(value) || !(thickness > 0) || !std::isfinite(thickness))
    throw InputError("--section: the thickness must be positive (got \"" + text + "\")");
  s.lo = value - 0.5 * thickness, s.hi = value + 0.5 * thickness;
  return s;
}

std::vector<std::size_t> section_filter(const io::Frame& frame, const std::optional<Section>& section) {
  std::vector<std::size_t> keep;
  keep.reserve(frame.points.size());
  for (std::size_t k = 0; k < frame.points.size(); ++k)
    if (!section || section->contains(frame.points[k])) keep.push_back(k);
  return keep;
}

std::vector<std::size_t> depth_order(const std::vector<double>& depth, std::vector<std::size_t> keep) {
  std::stable_sort(keep.begin(), keep.end(), [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  return keep;
}

// ---- Views -----------------------------------------------------------------------------------

View fit_view(const std::vector<io::Frame>& frames, double margin) {
  View v{1e300, -1e300, 1e300, -1e300};
  for (const auto& f : frames)
    for (const Vec3& p : f.points) v.xmin = std::min(v.xmin, p.x), v.xmax = std::max(v.xmax, p.x),
                                   v.ymin = std::min(v.ymin, p.y), v.ymax = std::max(v.ymax, p.y);
  if (v.xmin > v.xmax) return View{};
  return {v.xmin - margin, v.xmax + margin, v.ymin - margin, v.ymax + margin};
}

Bounds fit_bounds(const std::vector<io::Frame>& frames, double margin, const std::vector<WallShape>& walls) {
  Bounds b{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (const auto& f : frames)
    for (const Vec3& p : f.points)
      for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], p[a]), b.hi[a] = std::max(b.hi[a], p[a]);
  if (b.lo.x > b.hi.x) return Bounds{};
  for (int a = 0; a < 3; ++a) b.lo[a] -= margin, b.hi[a] += margin;
  for (const WallShape& w : walls) {
    if (!w.cylinder) {
      b.lo[w.axis] = std::min(b.lo[w.axis], w.position), b.hi[w.axis] = std::max(b.hi[w.axis], w.position);
      continue;
    }
    for (int a = 0; a < 3; ++a)
      if (a != w.axis) b.lo[a] = std::min(b.lo[a], w.center[a] - w.radius), b.hi[a] = std::max(b.hi[a], w.center[a] + w.radius);
  }
  return b;
}

std::vector<Vec3> framed_points(const std::vector<io::Frame>& frames, const std::optional<Section>& section,
                                const Bounds& box, const std::vector<WallShape>& walls) {
  std::vector<Vec3> out;
  for (const auto& f : frames)
    for (const Vec3& p : f.points)
      if (!section || section->contains(p)) out.push_back(p);
  const Vec3 mid = 0.5 * (box.lo + box.hi);
  for (const WallShape& w : walls) {
    if (!w.cylinder) {
      Vec3 q = mid;
      q[w.axis] = w.position;
      out.push_back(q);
      continue;
    }
    const int u = (w.axis + 1) % 3, v = (w.axis + 2) % 3;
    for (int k = 0; k < 4; ++k) {
      Vec3 q = w.center;
      q[w.axis] = mid[w.axis];
      (k < 2 ? q[u] : q[v]) += (k % 2 ? 1 : -1) * w.radius;
      out.push_back(q);
    }
  }
  return out;
}

std::pair<double, double> to_pixel(const View& view, int width, int height, double x, double y) {
  const double s = std::min(width / (view.xmax - view.xmin), height / (view.ymax - view.ymin));
  const double ox = 0.5 * (width - s * (view.xmax - view.xmin)), oy = 0.5 * (height - s * (view.ymax - view.ymin));
  return {ox + s * (x - view.xmin), height - (oy + s * (y - view.ymin))};
}

// ---- Colourings ------------------------------------------------------------------------------

namespace {

constexpr double kBarWidth = 110;  // 2D without a legend: pixels kept free on the right for the colour bar
const Rgb kNucleus{0.55, 0.05, 0.10};

// The colour of every element and the range of a continuous field.
struct Coloring {
  std::vector<double> value;
  double lo = 0, hi = 1, p_max = 0;
  bool continuous = false;
  FieldInfo info{};
};

Coloring coloring_of(const io::Frame& frame, const RenderOptions& o) {
  Coloring c;
  c.info = field_info(o.color);
  if (!frame.has(c.info.field)) throw RuntimeError(c.info.needs);
  c.value = frame.field(c.info.field);
  c.continuous = !is_categorical(o.color);
  const auto& kind = frame.field("kind");
  const std::size_t n = frame.points.size();
  for (std::size_t k = 0; k < n; ++k)
    if (kind[k] == 0) c.p_max = std::max(c.p_max, std::abs(c.value[k]));
  if (o.color == ColorBy::Polarity) {
    if (o.range) c.p_max = std::max(std::abs(o.range->first), std::abs(o.range->second));
    c.lo = -c.p_max, c.hi = c.p_max;
    if (!(c.hi > c.lo)) c.lo = -1e-6, c.hi = 1e-6;
    return c;
  }
  if (c.continuous) {
    c.lo = 1e300, c.hi = -1e300;
    for (std::size_t k = 0; k < n; ++k)
      if (kind[k] == 0) c.lo = std::min(c.lo, c.value[k]), c.hi = std::max(c.hi, c.value[k]);
    if (o.color == ColorBy::Phi) c.lo = 0.0, c.hi = std::max(c.hi, 1.0);
    if (o.range) c.lo = o.range->first, c.hi = o.range->second;
    if (!(c.hi > c.lo)) c.hi = c.lo + 1.0;
  }
  return c;
}

Rgb color_of(const Coloring& c, const RenderOptions& o, Palette palette, std::size_t k) {
  return field_color(o.color, palette, c.value[k], c.lo, o.color == ColorBy::Polarity ? c.p_max : c.hi);
}

}  // namespace

double element_radius(const io::Frame& f, const RenderOptions& o, std::size_t k) {
  const int t = static_cast<int>(f.field("type")[k]);
  const double r_eq = t < static_cast<int>(o.r_eq_of_type.size()) ? o.r_eq_of_type[t] : 0.0;
  return f.field("kind")[k] == 1 ? f.field("radius")[k] : 0.5 * r_eq;
}

FieldInfo field_info(ColorBy c) {
  switch (c) {
    case ColorBy::Cell: return {"cell", "", "cell", "", 1};
    case ColorBy::Phase: return {"phase", "--color phase needs the cell-cycle process in the run", "phase", "", 1};
    case ColorBy::Membrane: return {"membrane", "--color membrane needs the membrane process in the run", "element", "", 1};
    case ColorBy::Polarity:
      return {"polar_distance", "--color polarity needs the polarity process in the run", "polar distance", "um", 1e6};
    case ColorBy::Phi: return {"phi", "", "phi", "-", 1};
    case ColorBy::Signal:
      return {"b", "--color signal needs the signalling process in the run", "complex b", "molecules", 1};
    case ColorBy::Ligand:
      return {"a", "--color ligand needs the signalling process in the run", "ligand a", "molecules", 1};
    case ColorBy::Receptor:
      return {"f", "--color receptor needs the signalling process in the run", "receptor f", "molecules", 1};
    case ColorBy::DensityInt:
      return {"density_int", "--color density_int needs the density process in the run", "own cell", "elements", 1};
    case ColorBy::DensityExt:
      return {"density_ext", "--color density_ext needs the density process in the run", "other cells", "elements", 1};
  }
  return {"cell", "", "cell", "", 1};
}

Palette palette_of(const RenderOptions& o) { return o.palette ? *o.palette : o.three_d ? Palette::OkabeIto : Palette::Classic; }
bool legend_of(const RenderOptions& o) { return o.legend ? *o.legend : o.three_d; }

std::pair<double, double> color_range(const io::Frame& frame, const RenderOptions& o) {
  const Coloring c = coloring_of(frame, o);
  return {c.lo, c.hi};
}

Rgb phase_color_of(int phase, Palette palette) {
  if (palette == Palette::Classic) return phase_color(phase);
  return phase < 0 ? Rgb{0.6, 0.6, 0.6} : category_color(phase);
}

Rgb membrane_color(bool membrane) { return membrane ? okabe_ito(6) : okabe_ito(2); }

Rgb nucleus_color() { return kNucleus; }

Rgb field_color(ColorBy color, Palette palette, double v, double lo, double hi) {
  switch (color) {
    case ColorBy::Cell:
      return palette == Palette::Classic ? cell_color(static_cast<std::uint32_t>(v)) : category_color(static_cast<int>(v));
    case ColorBy::Polarity: return polarity_color(v, hi);
    case ColorBy::Phase: return phase_color_of(static_cast<int>(v), palette);
    case ColorBy::Membrane: return membrane_color(v > 0);
    default: return ramp_color((v - lo) / (hi - lo));
  }
}

std::vector<LegendEntry> legend_entries(const io::Frame& frame, const RenderOptions& o) {
  std::vector<LegendEntry> out;
  if (!is_categorical(o.color)) return out;
  const FieldInfo info = field_info(o.color);
  if (!frame.has(info.field)) throw RuntimeError(info.needs);
  const auto& value = frame.field(info.field);
  const auto& kind = frame.field("kind");
  std::set<long> present;
  bool nuclei = false;
  for (std::size_t k : section_filter(frame, o.three_d ? o.section : std::nullopt)) {
    if (kind[k] == 0) present.insert(std::lround(value[k]));
    nuclei = nuclei || kind[k] == 1;
  }
  const Palette palette = palette_of(o);
  char text[96];
  switch (o.color) {
    case ColorBy::Cell: {
      const std::size_t colors = palette == Palette::Classic ? 10 : 7;
      if (present.size() <= colors) {
        for (long id : present) out.push_back({palette == Palette::Classic ? cell_color(static_cast<std::uint32_t>(id))
                                                                           : category_color(static_cast<int>(id)),
                                               "cell " + std::to_string(id)});
        break;
      }
      if (palette == Palette::Classic) {  // a colour per id: the first ones, then the count
        for (auto it = present.begin(); out.size() + 1 < colors; ++it)
          out.push_back({cell_color(static_cast<std::uint32_t>(*it)), "cell " + std::to_string(*it)});
        out.push_back({{1, 1, 1}, std::to_string(present.size()) + " cells", false});
        break;
      }
      std::map<int, std::vector<long>> by_color;  // seven colours, cycled over the ids
      for (long id : present) by_color[static_cast<int>(id % 7)].push_back(id);
      for (const auto& [c, ids] : by_color) {
        std::snprintf(text, sizeof text, "cells %ld, %ld%s", ids[0], ids.size() > 1 ? ids[1] : ids[0],
                      ids.size() > 2 ? ", ..." : "");
        out.push_back({category_color(c), ids.size() == 1 ? "cell " + std::to_string(ids[0]) : std::string(text)});
      }
      break;
    }
    case ColorBy::Phase:
      for (long p : present) {
        std::string label = p < 0 ? "no cycle"
                            : p < static_cast<long>(o.phase_names.size()) ? o.phase_names[p]
                                                                          : "phase " + std::to_string(p);
        out.push_back({phase_color_of(static_cast<int>(p), palette), label});
      }
      break;
    default:  // membrane
      for (long m : present) out.push_back({membrane_color(m > 0), m > 0 ? "membrane" : "interior"});
      break;
  }
  if (nuclei) out.push_back({{0.55, 0.05, 0.10}, "nucleus"});  // kNucleus
  return out;
}

// ---- Drawing ---------------------------------------------------------------------------------

namespace {

// The 2D picture: discs at their places, membrane outlined, nuclei translucent on top.
void draw_2d(cairo_t* cr, const io::Frame& frame, const RenderOptions& o, const View& view, int plot_width,
             const Coloring& coloring, Palette palette) {
  const auto& kind = frame.field("kind");
  const std::vector<double>* membrane = frame.has("membrane") ? &frame.field("membrane") : nullptr;
  const double scale = std::min(plot_width / (view.xmax - view.xmin), o.height / (view.ymax - view.ymin));
  for (int pass = 0; pass < 2; ++pass)  // elements, then nuclei on top (translucent)
    for (std::size_t k = 0; k < frame.points.size(); ++k) {
      const bool nucleus = kind[k] == 1;
      if ((pass == 1) != nucleus) continue;
      const double r = element_radius(frame, o, k);
      const auto [px, py] = to_pixel(view, plot_width, o.height, frame.points[k].x, frame.points[k].y);
      cairo_new_path(cr);
      cairo_arc(cr, px, py, std::max(0.75, r * scale), 0, 2 * M_PI);
      if (nucleus) {
        cairo_set_source_rgba(cr, kNucleus.r, kNucleus.g, kNucleus.b, 0.55);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.45, 0.0, 0.05);
        cairo_set_line_width(cr, 2.0);
        cairo_stroke(cr);
        continue;
      }
      const Rgb c = color_of(coloring, o, palette, k);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      if (membrane && (*membrane)[k] > 0 && r * scale >= 2.0) {
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
        cairo_set_line_width(cr, std::clamp(0.12 * r * scale, 1.0, 3.0));
        cairo_stroke(cr);
      } else {
        cairo_fill(cr);
      }
    }
}

std::uint32_t pack(const Rgb& c) {
  const auto ch = [](double v) { return static_cast<std::uint32_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); };
  return ch(c.r) << 16 | ch(c.g) << 8 | ch(c.b);
}

std::uint32_t blend(std::uint32_t under, const Rgb& over, double a) {
  const double r = ((under >> 16) & 255) / 255.0, g = ((under >> 8) & 255) / 255.0, b = (under & 255) / 255.0;
  return pack({r + (over.r - r) * a, g + (over.g - g) * a, b + (over.b - b) * a});
}

// Spheres into an RGB24 image surface, far to near, with a depth buffer (interpenetrating spheres
// meet at their true intersection) and anti-aliased rims.
void raster_spheres(cairo_surface_t* image, const io::Frame& frame, const RenderOptions& o, const Projection& proj,
                    const std::vector<std::size_t>& order, const std::vector<Projected>& at, const Coloring& coloring,
                    Palette palette) {
  cairo_surface_flush(image);
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image) / 4;
  auto* pixels = reinterpret_cast<std::uint32_t*>(cairo_image_surface_get_data(image));
  std::vector<float> zbuf(static_cast<std::size_t>(w) * h, -std::numeric_limits<float>::infinity());
  const auto& kind = frame.field("kind");
  // Occlusion culling: near to far, the depth of the spheres' inner pixels (rims left out, so
  // that what shows through an anti-aliased rim is kept); a sphere nearest at no pixel is hidden.
  std::vector<std::size_t> visible;
  visible.reserve(order.size());
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::size_t k = *it;
    const Projected& p = at[k];
    const double rw = element_radius(frame, o, k), r = std::max(0.75, rw * proj.scale * p.factor);
    const double inner = r - 0.5, inner2 = inner * inner, inv_r2 = 1.0 / (r * r);
    bool shows = inner <= 0.5;  // tiny spheres: kept
    const int y0 = std::max(0, static_cast<int>(std::ceil(p.y - inner - 0.5))), y1 = std::min(h - 1, static_cast<int>(p.y + inner));
    for (int y = y0; y <= y1 && inner > 0.5; ++y) {
      const double dy = y + 0.5 - p.y, rest = inner2 - dy * dy;
      if (rest < 0) continue;
      const double half = std::sqrt(rest);
      const int x0 = std::max(0, static_cast<int>(std::ceil(p.x - half - 0.5))), x1 = std::min(w - 1, static_cast<int>(p.x + half - 0.5));
      float* zrow = zbuf.data() + static_cast<std::size_t>(y) * w;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - p.x;
        const float z = static_cast<float>(p.depth + rw * std::sqrt(std::max(0.0, 1.0 - (dx * dx + dy * dy) * inv_r2)));
        if (z > zrow[x]) zrow[x] = z, shows = true;
      }
    }
    if (shows || y0 > y1) visible.push_back(k);  // off-image spheres cost nothing further
  }
  std::reverse(visible.begin(), visible.end());
  std::fill(zbuf.begin(), zbuf.end(), -std::numeric_limits<float>::infinity());
  for (std::size_t k : visible) {
    const Projected& p = at[k];
    const double rw = element_radius(frame, o, k);
    const double r = std::max(0.75, rw * proj.scale * p.factor);
    const Rgb base = kind[k] == 1 ? kNucleus : color_of(coloring, o, palette, k);
    const double outer = r + 0.5, outer2 = outer * outer, inner2 = r > 0.5 ? (r - 0.5) * (r - 0.5) : 0.0;
    const double inv_r = 1.0 / r;
    const int y0 = std::max(0, static_cast<int>(std::floor(p.y - outer))), y1 = std::min(h - 1, static_cast<int>(p.y + outer));
    for (int y = y0; y <= y1; ++y) {
      const double dy = y + 0.5 - p.y, rest = outer2 - dy * dy;
      if (rest <= 0) continue;
      const double half = std::sqrt(rest);
      const int x0 = std::max(0, static_cast<int>(std::floor(p.x - half))), x1 = std::min(w - 1, static_cast<int>(p.x + half));
      std::uint32_t* row = pixels + static_cast<std::size_t>(y) * stride;
      float* zrow = zbuf.data() + static_cast<std::size_t>(y) * w;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - p.x, d2 = dx * dx + dy * dy;
        if (d2 >= outer2) continue;
        double nx = dx * inv_r, ny = -dy * inv_r;
        const double q = nx * nx + ny * ny;
        double nz = 0.0;
        if (q < 1.0) nz = std::sqrt(1.0 - q);
        else nx /= std::sqrt(q), ny /= std::sqrt(q);
        const float z = static_cast<float>(p.depth + rw * nz);
        if (z <= zrow[x]) continue;
        const Rgb c = shade(base, nx, ny, nz);
        if (d2 <= inner2) {
          row[x] = pack(c), zrow[x] = z;
          continue;
        }
        const double cover = std::clamp(outer - std::sqrt(d2), 0.0, 1.0);
        row[x] = blend(row[x], c, cover);
        if (cover >= 0.5) zrow[x] = z;
      }
    }
  }
  cairo_surface_mark_dirty(image);
}

// The corners of a plane wall's rectangle within the box, in order.
std::array<Vec3, 4> plane_corners(const WallShape& wall, const Bounds& box) {
  const int a = wall.axis, u = (a + 1) % 3, v = (a + 2) % 3;
  std::array<Vec3, 4> c;
  for (int k = 0; k < 4; ++k) {
    Vec3 p;
    p[a] = wall.position;
    p[u] = (k == 1 || k == 2) ? box.hi[u] : box.lo[u];
    p[v] = k >= 2 ? box.hi[v] : box.lo[v];
    c[k] = p;
  }
  return c;
}

// Walls: planes translucent with an outline, cylinders as their end circles and silhouette lines.
// `behind`: only the planes whose centre lies behind the framed centre (drawn before the spheres),
// else only the others and the cylinders (drawn after, on top).
void draw_walls(cairo_t* cr, const std::vector<WallShape>& walls, const Bounds& box, const Projection& proj, bool behind) {
  cairo_set_line_width(cr, 1.5);
  for (const WallShape& w : walls) {
    if (!w.cylinder) {
      const auto corners = plane_corners(w, box);
      Vec3 mid = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
      if ((proj(mid).depth < 0) != behind) continue;
      cairo_new_path(cr);
      for (const Vec3& c : corners) {
        const Projected p = proj(c);
        cairo_line_to(cr, p.x, p.y);
      }
      cairo_close_path(cr);
      cairo_set_source_rgba(cr, 0.45, 0.50, 0.60, behind ? 0.22 : 0.12);
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.25, 0.28, 0.35, 0.9);
      cairo_stroke(cr);
      continue;
    }
    if (behind) continue;
    const int a = w.axis, u = (a + 1) % 3, v = (a + 2) % 3;
    cairo_set_source_rgba(cr, 0.25, 0.28, 0.35, 0.8);
    for (double end : {box.lo[a], box.hi[a]}) {
      cairo_new_path(cr);
      for (int k = 0; k <= 96; ++k) {
        Vec3 q = w.center;
        q[a] = end, q[u] += w.radius * std::cos(2 * kPi * k / 96), q[v] += w.radius * std::sin(2 * kPi * k / 96);
        const Projected p = proj(q);
        cairo_line_to(cr, p.x, p.y);
      }
      cairo_stroke(cr);
    }
    // Silhouettes: where the surface turns away from the camera.
    Vec3 t = proj.toward;
    t[a] = 0;
    if (norm(t) < 1e-6) continue;
    Vec3 axis{0, 0, 0};
    axis[a] = 1;
    const Vec3 s = (1.0 / norm(t)) * cross(axis, t);
    for (double sign : {-1.0, 1.0}) {
      Vec3 q0 = w.center + sign * w.radius * s, q1 = q0;
      q0[a] = box.lo[a], q1[a] = box.hi[a];
      const Projected p0 = proj(q0), p1 = proj(q1);
      cairo_move_to(cr, p0.x, p0.y);
      cairo_line_to(cr, p1.x, p1.y);
      cairo_stroke(cr);
    }
  }
}

// Small axes at the bottom right: the directions of x, y and z on the screen.
void draw_axes(cairo_t* cr, const Projection& proj, double x0, double y0, double length, double font) {
  const char* names[] = {"x", "y", "z"};
  cairo_set_line_width(cr, 1.5);
  cairo_set_font_size(cr, 0.7 * font);
  for (int a = 0; a < 3; ++a) {
    Vec3 e{0, 0, 0};
    e[a] = 1;
    const double dx = dot(e, proj.right), dy = -dot(e, proj.up);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x0 + length * dx, y0 + length * dy);
    cairo_stroke(cr);
    if (dx * dx + dy * dy < 0.01) {  // seen end on
      cairo_arc(cr, x0, y0, 2.5, 0, 2 * kPi);
      cairo_fill(cr);
    }
    cairo_move_to(cr, x0 + (length + 0.5 * font) * dx - 0.2 * font, y0 + (length + 0.5 * font) * dy + 0.25 * font);
    cairo_show_text(cr, names[a]);
  }
  cairo_set_font_size(cr, font);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

std::string title_of(const FieldInfo& info) {
  return std::string(info.title) + (*info.unit ? std::string(" (") + info.unit + ")" : std::string());
}

std::string tick(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// The width the key (legend or colour bar with units) takes at the right.
double key_width(cairo_t* cr, const std::vector<LegendEntry>& legend, const Coloring& c, double font) {
  double text = 0;
  if (!c.continuous) {
    for (const auto& e : legend) text = std::max(text, text_width(cr, e.label));
    return 0.8 * font + 1.6 * font + text + 0.8 * font;
  }
  for (double v : {c.lo, 0.5 * (c.lo + c.hi), c.hi}) text = std::max(text, text_width(cr, tick(v * c.info.unit_scale)));
  return std::max(20 + 22 + 6 + text + 10, text_width(cr, title_of(c.info)) + 1.2 * font);
}

// A vertical colour bar, low at the bottom, outlined: the ramp, or polarity over [-p_max, p_max]
// when p_max >= 0. The stops are the palettes' own anchors: the same piecewise-linear colours.
void draw_gradient(cairo_t* cr, double x0, double y0, double w, double h, double p_max) {
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0, y0 + h, 0, y0);
  if (p_max >= 0) {
    for (double t : {0.0, 0.5, 1.0}) {
      const Rgb k = polarity_color((2 * t - 1) * p_max, p_max);
      cairo_pattern_add_color_stop_rgb(gradient, t, k.r, k.g, k.b);
    }
  } else {
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const Rgb k = ramp_color(t);
      cairo_pattern_add_color_stop_rgb(gradient, t, k.r, k.g, k.b);
    }
  }
  cairo_set_source(cr, gradient);
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_stroke(cr);
}

void draw_key(cairo_t* cr, const std::vector<LegendEntry>& legend, const Coloring& c, const RenderOptions& o,
              double x_left, double font) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!c.continuous) {
    double y = 2.5 * font;
    for (const auto& e : legend) {
      if (e.swatch) {
        cairo_rectangle(cr, x_left + 0.8 * font, y - 0.85 * font, font, font);
        cairo_set_source_rgb(cr, e.color.r, e.color.g, e.color.b);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
        cairo_set_line_width(cr, 1);
        cairo_stroke(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, x_left + 2.4 * font, y);
      cairo_show_text(cr, e.label.c_str());
      y += 1.5 * font;
    }
    return;
  }
  const double x0 = x_left + 20, y0 = 2.5 * font, h = o.height - 5 * font, w = 22;
  draw_gradient(cr, x0, y0, w, h, o.color == ColorBy::Polarity ? c.p_max : -1);
  for (double t : {0.0, 0.5, 1.0}) {
    const double y = y0 + h * (1 - t);
    cairo_move_to(cr, x0 + w, y);
    cairo_line_to(cr, x0 + w + 4, y);
    cairo_stroke(cr);
    cairo_move_to(cr, x0 + w + 6, y + 0.35 * font);
    cairo_show_text(cr, tick((c.lo + t * (c.hi - c.lo)) * c.info.unit_scale).c_str());
  }
  const std::string title = title_of(c.info);
  cairo_move_to(cr, std::min(x0 - 6, o.width - text_width(cr, title) - 0.4 * font), y0 - 0.8 * font);
  cairo_show_text(cr, title.c_str());
}

// The old 2D colour bar (kept as it was: no units, no middle tick).
void draw_bar_2d(cairo_t* cr, const Coloring& c, const RenderOptions& o, int plot_width, double font) {
  const double x0 = plot_width + 20, y0 = 2.5 * font, h = o.height - 5 * font, w = 22;
  draw_gradient(cr, x0, y0, w, h, -1);
  char text[64];
  for (auto [v, y] : {std::pair{c.hi, y0 + 0.35 * font}, std::pair{c.lo, y0 + h + 0.35 * font}}) {
    std::snprintf(text, sizeof text, "%.3g", v);
    cairo_move_to(cr, x0 + w + 6, y);
    cairo_show_text(cr, text);
  }
  cairo_move_to(cr, x0 - 6, y0 - 0.8 * font);
  cairo_show_text(cr, c.info.field);
}

// Time (top left) and a scale bar (bottom left) of `scale` pixels per metre over `span` metres.
void draw_time_and_scale(cairo_t* cr, const io::Frame& frame, const RenderOptions& o, double scale, double span,
                         double font) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  char text[128];
  std::snprintf(text, sizeof text, "t = %.4g s", frame.time);
  cairo_move_to(cr, 0.6 * font, 1.4 * font);
  cairo_show_text(cr, text);
  const double target = 0.2 * span;
  const double p10 = std::pow(10.0, std::floor(std::log10(target)));
  const double bar = target / p10 >= 5 ? 5 * p10 : target / p10 >= 2 ? 2 * p10 : p10;
  const double bx = 0.6 * font, by = o.height - 1.2 * font;
  cairo_rectangle(cr, bx, by - 0.3 * font, bar * scale, 0.3 * font);
  cairo_fill(cr);
  const double um = bar * 1e6;
  if (um >= 1.0) std::snprintf(text, sizeof text, "%g um", um);
  else std::snprintf(text, sizeof text, "%g nm", um * 1e3);
  cairo_move_to(cr, bx, by - 0.6 * font);
  cairo_show_text(cr, text);
}

}  // namespace

void render(const io::Frame& frame, const RenderOptions& o, const Scene& scene, const std::string& path) {
  if (o.section && !o.three_d)
    throw InputError("--section (and --slab) cut 3D frames; this run is 2D: every element is already in the plane");
  const Coloring coloring = coloring_of(frame, o);
  const Palette palette = palette_of(o);
  const bool legend = legend_of(o);
  const std::vector<LegendEntry> entries = legend ? legend_entries(frame, o) : std::vector<LegendEntry>{};

  cairo_surface_t* surface = nullptr;
  switch (o.format) {
    case RenderOptions::Format::Png: surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, o.width, o.height); break;
    case RenderOptions::Format::Pdf: surface = cairo_pdf_surface_create(path.c_str(), o.width, o.height); break;
    case RenderOptions::Format::Svg: surface = cairo_svg_surface_create(path.c_str(), o.width, o.height); break;
  }
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const double font = std::max(10.0, o.height / 40.0);
  cairo_set_font_size(cr, font);

  int plot_width = o.width;
  if (legend) plot_width = std::max(1, o.width - static_cast<int>(std::ceil(key_width(cr, entries, coloring, font))));
  else if (coloring.continuous && !o.three_d && o.color != ColorBy::Polarity)
    plot_width = std::max(1, o.width - static_cast<int>(kBarWidth));

  double scale = 1, span = 1;
  if (!o.three_d) {
    const View& view = scene.view;
    draw_2d(cr, frame, o, view, plot_width, coloring, palette);
    scale = std::min(plot_width / (view.xmax - view.xmin), o.height / (view.ymax - view.ymin));
    span = view.xmax - view.xmin;
  } else {
    const Projection proj = make_projection(o.camera, scene.bounds, plot_width, o.height, scene.framed, scene.margin);
    std::vector<Projected> at(frame.points.size());
    std::vector<double> depth(frame.points.size());
    const std::vector<std::size_t> keep = section_filter(frame, o.section);
    for (std::size_t k : keep) at[k] = proj(frame.points[k]), depth[k] = at[k].depth;
    const std::vector<std::size_t> order = depth_order(depth, keep);
    cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_RGB24, plot_width, o.height);
    cairo_t* ci = cairo_create(image);
    cairo_set_source_rgb(ci, 1, 1, 1);
    cairo_paint(ci);
    draw_walls(ci, scene.walls, scene.bounds, proj, true);
    raster_spheres(image, frame, o, proj, order, at, coloring, palette);
    draw_walls(ci, scene.walls, scene.bounds, proj, false);
    cairo_destroy(ci);
    cairo_set_source_surface(cr, image, 0, 0);
    cairo_paint(cr);
    cairo_surface_destroy(image);
    scale = proj.scale, span = plot_width / proj.scale;
    draw_axes(cr, proj, plot_width - 2.5 * font, o.height - 2.5 * font, 1.4 * font, font);
    cairo_set_font_size(cr, font);
  }

  draw_time_and_scale(cr, frame, o, scale, span, font);
  if (legend) draw_key(cr, entries, coloring, o, plot_width, font);
  else if (coloring.continuous && !o.three_d && o.color != ColorBy::Polarity) draw_bar_2d(cr, coloring, o, plot_width, font);
  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (o.format == RenderOptions::Format::Png) status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_finish(surface);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw RuntimeError("cannot write " + path + ": " + cairo_status_to_string(status));
}

void render_png(const io::Frame& frame, const RenderOptions& o, const View& view, const std::string& path) {
  Scene scene;
  scene.view = view;
  double zlo = 0, zhi = 0;
  for (const Vec3& p : frame.points) zlo = std::min(zlo, p.z), zhi = std::max(zhi, p.z);
  scene.bounds = {{view.xmin, view.ymin, zlo}, {view.xmax, view.ymax, zhi}};
  RenderOptions png = o;
  png.format = RenderOptions::Format::Png;
  render(frame, png, scene, path);
}

}  // namespace sempp::viz
