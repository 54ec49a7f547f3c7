#pragma once
// `sempp view`: one self-contained HTML page of a run (docs/visualisation.md).
//
// The page holds the frames, compressed, three.js (Debian's libjs-three, inlined) and the viewer
// (view_template.html, embedded at build time). Each frame is one binary block of typed arrays
// (positions quantised to 16 bits in the run's box, radii, ids, cells, kinds, phases and one
// palette index per element for each colouring), deflated (zlib) and base64-encoded; the page
// inflates it with DecompressionStream('deflate'). The colours are those of `sempp render`:
// each colouring carries a 256-entry palette built from render's palettes (index 255: nucleus).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sempp/io/frame_reader.hpp"
#include "sempp/viz/render.hpp"

namespace sempp::viz {

// The frames of a run to put in the page: indices of `count` frames, those of the inclusive range
// "A:B" (either end may be left out; negative counts from the end; "" is every frame), every k-th
// from A. Throws InputError naming --frames or --every.
std::vector<std::size_t> select_frames(std::size_t count, const std::string& range, int every);

// zlib (RFC 1950) and base64 (RFC 4648), both ways.
std::string deflate_bytes(const std::string& raw);
std::string inflate_bytes(const std::string& compressed);  // throws RuntimeError on corrupt data
std::string base64_encode(const std::string& bytes);
std::string base64_decode(const std::string& text);  // throws RuntimeError on a bad character

// One colouring offered by the page: the field, its labels, range and palette.
struct ViewColoring {
  ColorBy color = ColorBy::Cell;
  std::string name;               // the --color name
  double lo = 0, hi = 1;          // continuous: the range over the page's frames (stored unit)
  std::vector<Rgb> palette;       // 256 entries; 255: nucleus
  std::vector<std::string> labels;  // categorical: the label of each palette index in use ("" none)
  int cycle = 0;                  // cell: the ids' colours cycle over this many entries (7 Okabe-Ito, 255 classic)
};

// The colourings of a page: add() every frame, then colorings(): those whose field every frame
// has, continuous ranges over all the frames (the options' range for the options' colour),
// palettes from `sempp render`'s (the options' palette, else its default for the dimension).
class ColoringScan {
 public:
  explicit ColoringScan(const RenderOptions& options);
  void add(const io::Frame& frame);
  std::vector<ViewColoring> colorings() const;

 private:
  RenderOptions options_;
  bool first_ = true;
  std::vector<ViewColoring> found_;  // ranges so far
};

// The palette index of element k of a frame for a colouring.
std::uint8_t palette_index(const io::Frame& frame, const ViewColoring& coloring, std::size_t k);

// A typed array in a frame's block: name, element type ("u8", "i8", "u16", "u32", "f32"), byte
// offset (a multiple of 4) and number of values.
struct ArrayInfo {
  std::string name, type;
  std::size_t offset = 0, count = 0;
};

struct EncodedFrame {
  double time = 0;     // s
  std::size_t n = 0;   // elements
  std::vector<ArrayInfo> arrays;
  std::string block;   // deflated binary block (not yet base64)
  std::size_t raw_bytes = 0;
};

// The block of one frame: "pos" (u16, 3 per element, x = lo + q / 65535 (hi - lo) per axis, in the
// box `box`), "radius" (f32, um), "id", "cell" (u32), "kind" (u8), "phase" (i8, where the frame has
// it) and "c:NAME" (u8) per colouring.
EncodedFrame encode_frame(const io::Frame& frame, const RenderOptions& options, const Bounds& box,
                          const std::vector<ViewColoring>& colorings);

// The inverse, for tests: positions (m), radii (m) and the named arrays as doubles.
struct DecodedFrame {
  std::vector<Vec3> points;
  std::vector<double> radius;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;  // id, cell, kind, phase, c:NAME
};
DecodedFrame decode_frame(const EncodedFrame& frame, const Bounds& box);

// The page's size warning: above 50 MB, a line saying so and how to make the page smaller; "" else.
std::string size_warning(std::size_t bytes);

// What the page shows: the run's name, dimension, the frames' box (m), the scenario's walls, the
// initial colouring, the phase names.
struct ViewPage {
  std::string title;
  bool three_d = true;
  Bounds box;
  std::vector<WallShape> walls;
  std::string color = "cell";
  std::vector<ViewColoring> colorings;
  std::vector<EncodedFrame> frames;
  std::vector<std::size_t> frame_numbers;  // the frames' indices in the run
};

// The HTML page: the template with three.js and OrbitControls from `three_dir` (Debian:
// /usr/share/javascript/three) and the data inlined. Throws RuntimeError naming libjs-three when
// the scripts are missing.
std::string view_html(const ViewPage& page, const std::string& three_dir);

// The folder of three.js: $SEMPP_THREE_DIR, else Debian's /usr/share/javascript/three.
std::string three_js_dir();
// Throws RuntimeError naming libjs-three unless the folder holds three.min.js and
// examples/js/controls/OrbitControls.js.
void check_three_js(const std::string& three_dir);

}  // namespace sempp::viz
