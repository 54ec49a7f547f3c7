#pragma once
// PNG snapshots of frames (Cairo). Elements are discs of radius r_eq/2 coloured by a field,
// membrane elements outlined, nuclei drawn at their radius; a colour bar for continuous fields,
// a scale bar and the simulated time. 3D frames are projected orthographically along z, far
// elements first and darker (depth shading), optionally cut to a slab in z.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sempp/io/frame_reader.hpp"

namespace sempp::viz {

enum class ColorBy { Cell, Polarity, Phase, Signal, Phi };

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// Palettes (pure, tested): well-separated hues by cell id; viridis-like ramp for t in [0, 1];
// polarity as in Fig. 12 (pink front p > 0, green back p < 0, grey at p = 0); cell-cycle phases.
Rgb cell_color(std::uint32_t cell);
Rgb ramp_color(double t);
Rgb polarity_color(double p, double p_max);
Rgb phase_color(int phase);

struct View {
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;  // m
};

struct RenderOptions {
  int width = 1024, height = 1024;  // pixels
  ColorBy color = ColorBy::Cell;
  std::vector<double> r_eq_of_type;  // m, disc diameter of an element of each type
  std::optional<std::pair<double, double>> slab;   // 3D: only z in [lo, hi] (m)
  std::optional<std::pair<double, double>> range;  // colour range of a continuous field
  bool three_d = false;
  bool cull = true;  // 3D: skip elements hidden behind nearer ones (visible_elements)
};

// The smallest view holding every element of the frames with a margin of `margin` metres.
View fit_view(const std::vector<io::Frame>& frames, double margin);

// Pixel position of a world point for the view in an image (uniform scale, centred).
std::pair<double, double> to_pixel(const View& view, int width, int height, double x, double y);

// The elements of `order` (far to near) that show in a 3D projection: those nearest at one pixel
// centre at least.
std::vector<std::size_t> visible_elements(const io::Frame& frame, const RenderOptions& options, const View& view,
                                          int plot_width, const std::vector<std::size_t>& order);

// Draws the frame into a PNG file; throws RuntimeError when a needed field is missing or the file
// cannot be written.
void render_png(const io::Frame& frame, const RenderOptions& options, const View& view, const std::string& path);

}  // namespace sempp::viz
