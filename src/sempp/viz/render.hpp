#pragma once
// Snapshots of frames (Cairo: PNG, PDF or SVG).
//
// 2D frames: elements are discs of radius r_eq/2 coloured by a field, membrane elements outlined,
// nuclei drawn at their radius; a colour bar for continuous fields, a scale bar and the simulated
// time.
//
// 3D frames: a camera (a named view or azimuth and elevation; orthographic or perspective) frames
// a box; every element is a sphere of its radius (r_eq/2, a nucleus its own radius) shaded by a
// light (diffuse plus a little specular), rasterised back to front with a depth buffer; optionally
// cut to a section (the elements within a slab); the scenario's walls as translucent planes and
// cylinder outlines; a legend (categorical colours) or a colour bar with units (continuous ones),
// a scale bar and the time.
//
// The math is in small pure functions below (projection, shading, palettes, sections, depth
// order), tested on their own.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sempp/core/vec.hpp"
#include "sempp/io/frame_reader.hpp"

namespace sempp::viz {

enum class ColorBy { Cell, Polarity, Phase, Signal, Phi, Membrane, Ligand, Receptor, DensityInt, DensityExt };

// The `--color` name of each colouring, and back (nullopt for an unknown name).
const std::vector<std::pair<std::string, ColorBy>>& color_names();
std::optional<ColorBy> color_by_name(const std::string& name);
bool is_categorical(ColorBy c);  // cell, phase, membrane: a legend; the others a colour bar

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// Palettes (pure, tested). Classic (2D default): well-separated hues by cell id, the phases in
// four fixed colours. Okabe-Ito (3D default): the eight colours of Okabe and Ito (2008), told apart
// by colour-blind readers; categories take them in order (black left out). A viridis-like ramp
// for t in [0, 1]; polarity as in Fig. 12 (magenta front p > 0, green back p < 0, grey at p = 0).
enum class Palette { Classic, OkabeIto };
Rgb okabe_ito(int k);       // k mod 8: 0 black, 1 orange, 2 sky blue, 3 bluish green, 4 yellow,
                            // 5 blue, 6 vermillion, 7 reddish purple
Rgb category_color(int k);  // k >= 0: okabe_ito(1 + k mod 7)
Rgb cell_color(std::uint32_t cell);
Rgb ramp_color(double t);
Rgb polarity_color(double p, double p_max);
Rgb phase_color(int phase);

struct View {
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;  // m
};

// An axis-aligned box (m).
struct Bounds {
  Vec3 lo{0, 0, 0}, hi{1, 1, 1};
};

// The camera of a 3D frame. Azimuth and elevation (degrees) place the camera around the centre:
// toward it from the centre is (sin A cos E, -cos A cos E, sin E); screen right is
// (cos A, sin A, 0). A = 0, E = 0 looks from -y (front), E = 90 from +z (top: x right, y up).
struct Camera {
  double azimuth = 45.0, elevation = 35.26438968;  // iso: arctan(1/sqrt 2)
  bool perspective = false;
  std::optional<Vec3> center;  // default: the centre of the framed box
  double zoom = 1.0;           // > 1 magnifies
};

// top, bottom, front, back, left, right, iso (nullopt for an unknown name).
std::optional<Camera> named_view(const std::string& name);

// Where a world point lands in the image: pixel x (right), y (down), depth toward the camera (m,
// from the centre; larger is nearer) and the perspective factor (1 when orthographic).
struct Projected {
  double x = 0, y = 0, depth = 0, factor = 1;
};

struct Projection {
  Vec3 right{1, 0, 0}, up{0, 1, 0}, toward{0, 0, 1}, center{0, 0, 0};
  double scale = 1.0;       // pixels per metre at the centre's depth
  double cx = 0, cy = 0;    // pixel of the centre
  double distance = 0.0;    // perspective: camera distance from the centre (m); 0: orthographic
  Projected operator()(const Vec3& p) const;
};

// The camera's projection for an image of width x height pixels, centred on the box (or the
// camera's centre) and scaled so that the box fits, times the camera's zoom. With `points`, those
// points grown by `margin` (m) fit instead of the box's corners: a tighter frame from oblique views.
Projection make_projection(const Camera& camera, const Bounds& box, int width, int height,
                           const std::vector<Vec3>& points = {}, double margin = 0);

// The lit colour of a sphere's surface point with unit normal n in camera coordinates (x right,
// y up, z toward the viewer): ambient + diffuse (light from the upper left front) + a little
// white specular (Blinn-Phong).
Rgb shade(const Rgb& base, double nx, double ny, double nz);

// A section: the elements with lo <= x[axis] <= hi.
struct Section {
  int axis = 2;
  double lo = 0, hi = 0;  // m
  bool contains(const Vec3& p) const {
    const double v = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
    return v >= lo && v <= hi;
  }
};

// "AXIS=VALUE[:THICKNESS]" in metres (e.g. "z=0", "x=2e-6:1e-6"); the thickness defaults to
// `default_thickness`. Throws InputError naming the option on a malformed text.
Section parse_section(const std::string& text, double default_thickness);

// Indices of the elements to draw: all, or those inside the section.
std::vector<std::size_t> section_filter(const io::Frame& frame, const std::optional<Section>& section);

// Indices of `keep` sorted far to near by `depth` (stable: ties keep their order).
std::vector<std::size_t> depth_order(const std::vector<double>& depth, std::vector<std::size_t> keep);

// A wall of the scenario, for drawing: a plane normal to `axis` at `position`, or a cylinder
// along `axis` through `center` of `radius`.
struct WallShape {
  bool cylinder = false;
  int axis = 2;
  double position = 0;
  Vec3 center{0, 0, 0};
  double radius = 0;
};

// One swatch of a legend.
struct LegendEntry {
  Rgb color;
  std::string label;
  bool swatch = true;  // false: a line of text only
};

struct RenderOptions {
  int width = 1024, height = 1024;  // pixels
  ColorBy color = ColorBy::Cell;
  std::vector<double> r_eq_of_type;  // m, disc diameter of an element of each type
  std::optional<Section> section;     // 3D only: the elements within it
  std::optional<std::pair<double, double>> range;  // colour range of a continuous field
  bool three_d = false;
  Camera camera;                          // 3D
  std::optional<Palette> palette;         // default: Classic in 2D, OkabeIto in 3D
  std::optional<bool> legend;             // legend or colour bar with units; default: 3D only
  std::vector<std::string> phase_names;   // legend labels of the phases (default: phase K)
  enum class Format { Png, Pdf, Svg } format = Format::Png;
};

// The drawn radius of element k (m): r_eq/2 of its type, a nucleus its own radius.
double element_radius(const io::Frame& frame, const RenderOptions& options, std::size_t k);

// What a colouring reads and how it is labelled.
struct FieldInfo {
  const char* field;  // VTP point data
  const char* needs;  // the error when it is missing
  const char* title;  // colour bar / legend title
  const char* unit;   // "" for none
  double unit_scale;  // value in the unit = unit_scale * stored value
};
FieldInfo field_info(ColorBy c);

Palette palette_of(const RenderOptions& options);  // the option, else OkabeIto in 3D, Classic in 2D
bool legend_of(const RenderOptions& options);

// The colour range [lo, hi] a frame is drawn with (continuous fields; polarity -p_max..p_max; the
// options' range when given). Throws RuntimeError when the field is missing.
std::pair<double, double> color_range(const io::Frame& frame, const RenderOptions& options);

// An element's colour (before shading) for a field value; [lo, hi] the range (polarity: hi is p_max).
Rgb field_color(ColorBy color, Palette palette, double value, double lo, double hi);
Rgb phase_color_of(int phase, Palette palette);  // -1: no cycle
Rgb membrane_color(bool membrane);
Rgb nucleus_color();

// The legend of a categorical colouring of a frame: one entry per colour in use, in order.
std::vector<LegendEntry> legend_entries(const io::Frame& frame, const RenderOptions& options);

// The smallest view holding every element of the frames with a margin of `margin` metres.
View fit_view(const std::vector<io::Frame>& frames, double margin);
// The same in 3D: the box holding every element, grown by `margin`, and the walls' planes.
Bounds fit_bounds(const std::vector<io::Frame>& frames, double margin, const std::vector<WallShape>& walls = {});

// Pixel position of a world point for the view in an image (uniform scale, centred).
std::pair<double, double> to_pixel(const View& view, int width, int height, double x, double y);

// What a frame is drawn in: the view (2D) or the box the camera frames (3D), and the walls.
// `framed`: 3D, the points the camera fits (with `margin`); empty: the box's corners.
struct Scene {
  View view;
  Bounds bounds;
  std::vector<WallShape> walls;
  std::vector<Vec3> framed;
  double margin = 0;
};

// The points a 3D camera frames for these frames: their elements (within the section) and a
// point on each wall near the box centre (so that a substrate stays in the picture).
std::vector<Vec3> framed_points(const std::vector<io::Frame>& frames, const std::optional<Section>& section,
                                const Bounds& box, const std::vector<WallShape>& walls);

// Draws the frame into an image file of the options' format; throws RuntimeError when a needed
// field is missing or the file cannot be written, InputError for a section on a 2D frame.
void render(const io::Frame& frame, const RenderOptions& options, const Scene& scene, const std::string& path);

// 2D (and tests): render() with the view; a 3D frame is framed by the view's rectangle in x, y
// and the frame's extent in z.
void render_png(const io::Frame& frame, const RenderOptions& options, const View& view, const std::string& path);

}  // namespace sempp::viz
