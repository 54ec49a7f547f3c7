// `sempp view`'s pure parts: frame selection (--frames, --every), zlib and base64, the frame
// blocks (encoded and decoded back), palettes taken from render's, the size warning and the page's
// slots. The page in a browser: tests/figures/test_view.py.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "sempp/core/error.hpp"
#include "sempp/viz/view.hpp"

using namespace sempp;

namespace {

// n elements of two cells in a 20 um box; the last a nucleus; phi, polar distance and phase.
io::Frame frame_of(int n, double shift = 0) {
  io::Frame f;
  f.time = 3.5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10e-6, 10e-6);
  for (int k = 0; k < n; ++k) {
    f.points.push_back({u(rng) + shift, u(rng), u(rng)});
    f.fields["id"].push_back(1000 + k);
    f.fields["cell"].push_back(k % 2 ? 9 : 2);
    f.fields["type"].push_back(0);
    f.fields["kind"].push_back(k == n - 1 ? 1 : 0);
    f.fields["radius"].push_back(k == n - 1 ? 2.5e-6 : 0);
    f.fields["phi"].push_back(k / static_cast<double>(n));
    f.fields["polar_distance"].push_back((k - n / 2) * 1e-7);
    f.fields["phase"].push_back(k % 3 - 1);
  }
  return f;
}

viz::RenderOptions options() {
  viz::RenderOptions o;
  o.three_d = true;
  o.r_eq_of_type = {1.2e-6};
  o.phase_names = {"G1", "S"};
  return o;
}

const std::vector<double>& array(const viz::DecodedFrame& d, const std::string& name) {
  for (const auto& [n, v] : d.arrays)
    if (n == name) return v;
  throw std::runtime_error("no array " + name);
}

}  // namespace

TEST(ViewFrames, RangesAndStrides) {
  using V = std::vector<std::size_t>;
  EXPECT_EQ(viz::select_frames(5, "", 1), (V{0, 1, 2, 3, 4}));
  EXPECT_EQ(viz::select_frames(5, "", 2), (V{0, 2, 4}));
  EXPECT_EQ(viz::select_frames(10, "2:7", 1), (V{2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(viz::select_frames(10, "2:7", 3), (V{2, 5}));
  EXPECT_EQ(viz::select_frames(10, "7:", 1), (V{7, 8, 9}));
  EXPECT_EQ(viz::select_frames(10, ":2", 1), (V{0, 1, 2}));
  EXPECT_EQ(viz::select_frames(10, "-3:-1", 1), (V{7, 8, 9}));
  EXPECT_EQ(viz::select_frames(10, "4", 1), (V{4}));
  EXPECT_EQ(viz::select_frames(10, ":", 4), (V{0, 4, 8}));
  EXPECT_TRUE(viz::select_frames(0, "", 1).empty());
}

TEST(ViewFrames, BadSelectionsAreExplained) {
  for (const char* bad : {"a:b", "3:1", "0:10", "1:2:3", "x", "-11:", "1.5:2"}) {
    try {
      viz::select_frames(10, bad, 1);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--frames expects A:B"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0, 9]"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(viz::select_frames(10, "", 0), InputError);
  try {
    viz::select_frames(10, "", -2);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--every must be a positive"), std::string::npos);
  }
}

TEST(ViewEncoding, ZlibAndBase64RoundTrip) {
  EXPECT_EQ(viz::base64_encode(""), "");
  EXPECT_EQ(viz::base64_encode("f"), "Zg==");
  EXPECT_EQ(viz::base64_encode("fo"), "Zm8=");
  EXPECT_EQ(viz::base64_encode("foo"), "Zm9v");
  EXPECT_EQ(viz::base64_encode("foobar"), "Zm9vYmFy");
  std::string bytes;
  for (int k = 0; k < 100000; ++k) bytes += static_cast<char>((k * 7919) % 251);
  EXPECT_EQ(viz::base64_decode(viz::base64_encode(bytes)), bytes);
  const std::string z = viz::deflate_bytes(bytes);
  EXPECT_EQ(static_cast<unsigned char>(z[0]), 0x78);  // a zlib stream, as DecompressionStream('deflate') reads
  EXPECT_EQ(viz::inflate_bytes(z), bytes);
  EXPECT_THROW(viz::inflate_bytes("not zlib"), RuntimeError);
  EXPECT_THROW(viz::base64_decode("ab$c"), RuntimeError);
}

TEST(ViewEncoding, FrameBlockRoundTrip) {
  const io::Frame f = frame_of(500);
  const viz::RenderOptions o = options();
  viz::ColoringScan scan(o);
  scan.add(f);
  const auto colorings = scan.colorings();
  const viz::Bounds box = viz::fit_bounds({f}, 0.6e-6);
  const viz::EncodedFrame e = viz::encode_frame(f, o, box, colorings);
  EXPECT_EQ(e.n, 500u);
  EXPECT_DOUBLE_EQ(e.time, 3.5);
  for (const auto& a : e.arrays) EXPECT_EQ(a.offset % 4, 0u) << a.name;  // typed arrays' alignment
  EXPECT_LT(e.block.size(), e.raw_bytes);
  const viz::DecodedFrame d = viz::decode_frame(e, box);
  ASSERT_EQ(d.points.size(), 500u);
  for (std::size_t k = 0; k < 500; ++k)
    for (int a = 0; a < 3; ++a)  // 16 bits over the box
      EXPECT_NEAR(d.points[k][a], f.points[k][a], (box.hi[a] - box.lo[a]) / 65535.0) << k;
  EXPECT_NEAR(d.radius[0], 0.6e-6, 1e-12);      // r_eq / 2
  EXPECT_NEAR(d.radius[499], 2.5e-6, 1e-12);    // the nucleus' own radius
  for (std::size_t k = 0; k < 500; ++k) {
    EXPECT_EQ(array(d, "id")[k], 1000.0 + static_cast<double>(k));
    EXPECT_EQ(array(d, "cell")[k], f.fields.at("cell")[k]);
    EXPECT_EQ(array(d, "kind")[k], f.fields.at("kind")[k]);
    EXPECT_EQ(array(d, "phase")[k], f.fields.at("phase")[k]);
  }
  // One palette index array per colouring of the frame's fields, as palette_index() gives.
  std::vector<std::string> names;
  for (const auto& c : colorings) {
    names.push_back(c.name);
    for (std::size_t k = 0; k < 500; ++k) EXPECT_EQ(array(d, "c:" + c.name)[k], viz::palette_index(f, c, k));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"cell", "phase", "polarity", "phi"}));
}

TEST(ViewEncoding, TwoDimensionalFramesKeepZero) {
  io::Frame f = frame_of(20);
  for (auto& p : f.points) p.z = 0;
  viz::RenderOptions o = options();
  o.three_d = false;
  viz::Bounds box = viz::fit_bounds({f}, 0);
  box.lo.z = box.hi.z = 0;  // a flat box: no extent along z
  viz::ColoringScan scan(o);
  scan.add(f);
  const viz::DecodedFrame d = viz::decode_frame(viz::encode_frame(f, o, box, scan.colorings()), box);
  for (const Vec3& p : d.points) EXPECT_EQ(p.z, 0.0);
}

TEST(ViewColors, PalettesAreRendersOwn) {
  const io::Frame f = frame_of(101);
  viz::RenderOptions o = options();
  viz::ColoringScan scan(o);
  scan.add(f);
  scan.add(frame_of(101, 5e-6));
  for (const auto& c : scan.colorings()) {
    ASSERT_EQ(c.palette.size(), 256u) << c.name;
    EXPECT_EQ(c.palette[255].r, viz::nucleus_color().r) << c.name;
    for (std::size_t k = 0; k + 1 < 101; ++k) {  // each element's palette colour is render's colour of its value
      o.color = c.color;
      const double v = f.field(viz::field_info(c.color).field)[k];
      const viz::Rgb want = viz::field_color(c.color, viz::palette_of(o), v, c.lo, c.hi);
      const viz::Rgb got = c.palette[viz::palette_index(f, c, k)];
      const double tol = viz::is_categorical(c.color) ? 1e-12 : 0.02;  // 255 levels of a ramp
      EXPECT_NEAR(got.r, want.r, tol) << c.name << " " << k;
      EXPECT_NEAR(got.g, want.g, tol) << c.name << " " << k;
      EXPECT_NEAR(got.b, want.b, tol) << c.name << " " << k;
    }
    if (c.name == "phi") {
      EXPECT_EQ(c.lo, 0.0);
      EXPECT_EQ(c.hi, 1.0);
    }
    if (c.name == "polarity") {
      EXPECT_EQ(c.lo, -c.hi);
      EXPECT_NEAR(c.hi, 5e-6, 1e-12);
    }
    if (c.name == "phase") {
      EXPECT_EQ(c.labels[0], "no cycle");
      EXPECT_EQ(c.labels[1], "G1");
      EXPECT_EQ(c.labels[3], "phase 2");
    }
    if (c.name == "cell") {
      EXPECT_EQ(c.cycle, 7);  // Okabe-Ito in 3D
    }
  }
  // --range: that of --color only.
  o.color = viz::ColorBy::Phi;
  o.range = std::pair{0.2, 0.4};
  viz::ColoringScan ranged(o);
  ranged.add(f);
  for (const auto& c : ranged.colorings()) {
    if (c.name == "phi") {
      EXPECT_EQ(c.lo, 0.2);
      EXPECT_EQ(c.hi, 0.4);
    }
    if (c.name == "polarity") {
      EXPECT_NEAR(c.hi, 5e-6, 1e-12);
    }
  }
  // A field missing from one frame is not offered.
  io::Frame g = frame_of(10);
  g.fields.erase("phase");
  viz::ColoringScan partial(options());
  partial.add(f);
  partial.add(g);
  for (const auto& c : partial.colorings()) EXPECT_NE(c.name, "phase");
}

TEST(ViewPage, SizeWarningAbove50MB) {
  EXPECT_EQ(viz::size_warning(1000), "");
  EXPECT_EQ(viz::size_warning(50'000'000), "");
  const std::string w = viz::size_warning(73'400'000);
  EXPECT_NE(w.find("73.4 MB"), std::string::npos) << w;
  EXPECT_NE(w.find("--every"), std::string::npos) << w;
  EXPECT_NE(w.find("--frames"), std::string::npos) << w;
}

TEST(ViewPage, ScriptsAndDataInlined) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "sempp-test-view-three";
  fs::create_directories(dir / "examples/js/controls");
  std::ofstream(dir / "three.min.js") << "var THREE_STUB = 1; /*@DATA@*/";
  std::ofstream(dir / "examples/js/controls/OrbitControls.js") << "var ORBIT_STUB = 2;";
  const io::Frame f = frame_of(30);
  viz::ViewPage page;
  page.title = "run </script> <b>";
  page.box = viz::fit_bounds({f}, 1e-6);
  viz::ColoringScan scan(options());
  scan.add(f);
  page.colorings = scan.colorings();
  page.frames.push_back(viz::encode_frame(f, options(), page.box, page.colorings));
  const std::string html = viz::view_html(page, dir.string());
  EXPECT_NE(html.find("var THREE_STUB = 1; /*@DATA@*/"), std::string::npos);  // slots filled once, in order
  EXPECT_NE(html.find("var ORBIT_STUB = 2;"), std::string::npos);
  EXPECT_EQ(html.find("/*@THREE_JS@*/"), std::string::npos);
  EXPECT_EQ(html.find("/*@ORBIT_CONTROLS@*/"), std::string::npos);
  EXPECT_NE(html.find(viz::base64_encode(page.frames[0].block)), std::string::npos);
  EXPECT_EQ(html.find("run </script>"), std::string::npos);  // '<' of the data escaped
  EXPECT_NE(html.find("run \\u003c/script> \\u003cb>"), std::string::npos);
  EXPECT_NE(html.find("DecompressionStream"), std::string::npos);  // the template itself
  fs::remove(dir / "three.min.js");
  try {
    viz::view_html(page, dir.string());
    FAIL();
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
