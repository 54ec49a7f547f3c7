#include "sempp/viz/render.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "sempp/core/error.hpp"

namespace sempp::viz {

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

View fit_view(const std::vector<io::Frame>& frames, double margin) {
  View v{1e300, -1e300, 1e300, -1e300};
  for (const auto& f : frames)
    for (const Vec3& p : f.points) v.xmin = std::min(v.xmin, p.x), v.xmax = std::max(v.xmax, p.x),
                                   v.ymin = std::min(v.ymin, p.y), v.ymax = std::max(v.ymax, p.y);
  if (v.xmin > v.xmax) return View{};
  return {v.xmin - margin, v.xmax + margin, v.ymin - margin, v.ymax + margin};
}

namespace {

constexpr double kBarWidth = 110;  // pixels kept free on the right for the colour bar

double scale_of(const View& v, double w, double h) {
  return std::min(w / (v.xmax - v.xmin), h / (v.ymax - v.ymin));
}

double element_radius(const io::Frame& f, const RenderOptions& o, std::size_t k) {
  const int t = static_cast<int>(f.field("type")[k]);
  const double r_eq = t < static_cast<int>(o.r_eq_of_type.size()) ? o.r_eq_of_type[t] : 0.0;
  return f.field("kind")[k] == 1 ? f.field("radius")[k] : 0.5 * r_eq;
}

}  // namespace

// Occlusion culling for the 3D projection: a depth buffer of pixel centres holds the nearest
// element disc over each; an element is drawn when it is the nearest at one pixel centre at least.
// The image differs from drawing every element only in the anti-aliased edges between nearer
// discs (tested: 1.2 % of the pixels of a 3000-element ball, by more than 10/255). Nuclei are
// translucent: always drawn, never hiding.
std::vector<std::size_t> visible_elements(const io::Frame& f, const RenderOptions& o, const View& view, int plot_width,
                                          const std::vector<std::size_t>& order) {
  const int w = plot_width, h = o.height;
  std::vector<double> depth(static_cast<std::size_t>(w) * h, -1e300);
  const double scale = std::min(plot_width / (view.xmax - view.xmin), o.height / (view.ymax - view.ymin));
  const auto& kind = f.field("kind");
  // Visits the pixels whose centres lie within the element's disc (grown by `grow` pixels).
  auto for_each_pixel = [&](std::size_t k, double grow, auto&& g) {
    const auto [cx, cy] = to_pixel(view, plot_width, o.height, f.points[k].x, f.points[k].y);
    const double r = std::max(0.75, element_radius(f, o, k) * scale) + grow;
    if (r <= 0.0) return false;
    const int x0 = std::max(0, static_cast<int>(std::ceil(cx - r - 0.5))), x1 = std::min(w - 1, static_cast<int>(cx + r - 0.5));
    const int y0 = std::max(0, static_cast<int>(std::ceil(cy - r - 0.5))), y1 = std::min(h - 1, static_cast<int>(cy + r - 0.5));
    bool any = false;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        if (dx * dx + dy * dy <= r * r) any = true, g(static_cast<std::size_t>(y) * w + x);
      }
    return any;
  };
  for (std::size_t k : order)
    if (kind[k] != 1) for_each_pixel(k, 0.0, [&](std::size_t p) { depth[p] = std::max(depth[p], f.points[k].z); });
  std::vector<std::size_t> out;
  for (std::size_t k : order) {
    bool visible = kind[k] == 1;
    const bool inside = for_each_pixel(k, 0.0, [&](std::size_t p) { visible = visible || depth[p] <= f.points[k].z; });
    if (visible || !inside) out.push_back(k);  // elements smaller than a pixel centre: keep
  }
  return out;
}

std::pair<double, double> to_pixel(const View& view, int width, int height, double x, double y) {
  const double s = scale_of(view, width, height);
  const double ox = 0.5 * (width - s * (view.xmax - view.xmin)), oy = 0.5 * (height - s * (view.ymax - view.ymin));
  return {ox + s * (x - view.xmin), height - (oy + s * (y - view.ymin))};
}

void render_png(const io::Frame& frame, const RenderOptions& o, const View& view, const std::string& path) {
  const bool continuous = o.color == ColorBy::Signal || o.color == ColorBy::Phi;
  const int plot_width = continuous ? std::max(1, o.width - static_cast<int>(kBarWidth)) : o.width;
  const std::size_t n = frame.points.size();
  const auto& kind = frame.field("kind");
  const std::vector<double>* membrane = frame.has("membrane") ? &frame.field("membrane") : nullptr;

  // The colour of each element.
  std::vector<double> value(n, 0.0);
  std::string field_name;
  switch (o.color) {
    case ColorBy::Cell: value = frame.field("cell"); break;
    case ColorBy::Polarity:
      if (!frame.has("polar_distance")) throw RuntimeError("--color polarity needs the polarity process in the run");
      value = frame.field("polar_distance");
      break;
    case ColorBy::Phase:
      if (!frame.has("phase")) throw RuntimeError("--color phase needs the cell-cycle process in the run");
      value = frame.field("phase");
      break;
    case ColorBy::Signal:
      field_name = "b";
      if (!frame.has(field_name)) throw RuntimeError("--color signal needs the signalling process in the run");
      value = frame.field(field_name);
      break;
    case ColorBy::Phi:
      field_name = "phi";
      value = frame.field("phi");
      break;
  }
  double lo = 0.0, hi = 1.0, p_max = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    if (kind[k] == 0) p_max = std::max(p_max, std::abs(value[k]));
  if (continuous) {
    lo = 1e300, hi = -1e300;
    for (std::size_t k = 0; k < n; ++k)
      if (kind[k] == 0) lo = std::min(lo, value[k]), hi = std::max(hi, value[k]);
    if (o.color == ColorBy::Phi) lo = 0.0, hi = std::max(hi, 1.0);
    if (o.range) lo = o.range->first, hi = o.range->second;
    if (!(hi > lo)) hi = lo + 1.0;
  }
  auto color_of = [&](std::size_t k) -> Rgb {
    switch (o.color) {
      case ColorBy::Cell: return cell_color(static_cast<std::uint32_t>(value[k]));
      case ColorBy::Polarity: return polarity_color(value[k], p_max);
      case ColorBy::Phase: return phase_color(static_cast<int>(value[k]));
      default: return ramp_color((value[k] - lo) / (hi - lo));
    }
  };

  // Draw order: far to near in 3D, slab cut applied.
  std::vector<std::size_t> order;
  double zmin = 1e300, zmax = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    const double z = frame.points[k].z;
    if (o.three_d && o.slab && (z < o.slab->first || z > o.slab->second)) continue;
    order.push_back(k);
    zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  }
  if (o.three_d) {
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return frame.points[a].z < frame.points[b].z; });
    if (o.cull) order = visible_elements(frame, o, view, plot_width, order);
  }

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, o.width, o.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double scale = scale_of(view, plot_width, o.height);
  for (int pass = 0; pass < 2; ++pass)  // elements, then nuclei on top (translucent)
    for (std::size_t k : order) {
      const bool nucleus = kind[k] == 1;
      if ((pass == 1) != nucleus) continue;
      const double r = element_radius(frame, o, k);
      const auto [px, py] = to_pixel(view, plot_width, o.height, frame.points[k].x, frame.points[k].y);
      cairo_new_path(cr);
      cairo_arc(cr, px, py, std::max(0.75, r * scale), 0, 2 * M_PI);
      if (nucleus) {
        cairo_set_source_rgba(cr, 0.55, 0.05, 0.10, 0.55);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.45, 0.0, 0.05);
        cairo_set_line_width(cr, 2.0);
        cairo_stroke(cr);
        continue;
      }
      Rgb c = color_of(k);
      if (o.three_d && zmax > zmin) {
        const double shade = 0.45 + 0.55 * (frame.points[k].z - zmin) / (zmax - zmin);
        c = {c.r * shade, c.g * shade, c.b * shade};
      }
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

  // Annotations: time (top left), scale bar (bottom left), colour bar (right).
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const double font = std::max(10.0, o.height / 40.0);
  cairo_set_font_size(cr, font);
  cairo_set_source_rgb(cr, 0, 0, 0);
  char text[128];
  std::snprintf(text, sizeof text, "t = %.4g s", frame.time);
  cairo_move_to(cr, 0.6 * font, 1.4 * font);
  cairo_show_text(cr, text);
  const double target = 0.2 * (view.xmax - view.xmin);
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
  if (continuous) {
    const double x0 = plot_width + 20, y0 = 2.5 * font, h = o.height - 5 * font, w = 22;
    cairo_pattern_t* gradient = cairo_pattern_create_linear(0, y0 + h, 0, y0);  // bottom = low
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {  // the ramp's anchors: the same piecewise-linear colours
      const Rgb c = ramp_color(t);
      cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
    }
    cairo_set_source(cr, gradient);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_fill(cr);
    cairo_pattern_destroy(gradient);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_stroke(cr);
    for (auto [v, y] : {std::pair{hi, y0 + 0.35 * font}, std::pair{lo, y0 + h + 0.35 * font}}) {
      std::snprintf(text, sizeof text, "%.3g", v);
      cairo_move_to(cr, x0 + w + 6, y);
      cairo_show_text(cr, text);
    }
    cairo_move_to(cr, x0 - 6, y0 - 0.8 * font);
    cairo_show_text(cr, field_name.c_str());
  }
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw RuntimeError("cannot write " + path + ": " + cairo_status_to_string(status));
}

}  // namespace sempp::viz
