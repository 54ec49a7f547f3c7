// Rendering: a known configuration gives an image of the requested size with the expected colours
// in the expected places (pixels read back with Cairo); the 3D camera, shading, palettes, sections
// and depth order as pure functions.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fstream>
#include <numeric>

#include "sempp/core/error.hpp"

#include "sempp/sim/initial_state.hpp"
#include "sempp/viz/render.hpp"

using namespace sempp;

namespace {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;
  viz::Rgb at(double x, double y) const {
    const std::uint32_t p = pixels[static_cast<std::size_t>(std::lround(y)) * width + std::lround(x)];
    return {((p >> 16) & 255) / 255.0, ((p >> 8) & 255) / 255.0, (p & 255) / 255.0};
  }
};

Image load(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
  Image img;
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::uint32_t p;
      std::memcpy(&p, data + y * stride + 4 * x, 4);
      img.pixels.push_back(p);
    }
  cairo_surface_destroy(s);
  return img;
}

void expect_color(const viz::Rgb& got, const viz::Rgb& want, const std::string& where) {
  // 8-bit channels.
  EXPECT_NEAR(got.r, want.r, 2.0 / 255) << where;
  EXPECT_NEAR(got.g, want.g, 2.0 / 255) << where;
  EXPECT_NEAR(got.b, want.b, 2.0 / 255) << where;
}

// Elements (x, y, z in um; cell; kind; radius in um; phi; membrane).
io::Frame frame_of(const std::vector<std::array<double, 8>>& rows) {
  io::Frame f;
  f.time = 12.5;
  for (const auto& r : rows) {
    f.points.push_back({r[0] * 1e-6, r[1] * 1e-6, r[2] * 1e-6});
    f.fields["cell"].push_back(r[3]);
    f.fields["kind"].push_back(r[4]);
    f.fields["radius"].push_back(r[5] * 1e-6);
    f.fields["phi"].push_back(r[6]);
    f.fields["membrane"].push_back(r[7]);
    f.fields["type"].push_back(0);
  }
  return f;
}

std::string temp_png(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("sempp-test-" + name + ".png")).string();
}

}  // namespace

TEST(Render, CellColoursAtTheirPlacesInAnImageOfTheRequestedSize) {
  // Two cells of two elements each; elements of 2 um diameter (r_eq = 2 um).
  const io::Frame f = frame_of({{-6, 0, 0, 0, 0, 0, 1, 0}, {-4, 2, 0, 0, 0, 0, 1, 1}, {5, -1, 0, 1, 0, 0, 1, 0},
                                {7, -3, 0, 1, 0, 0, 1, 0}});
  viz::RenderOptions o;
  o.width = 400, o.height = 200;
  o.r_eq_of_type = {2e-6};
  const viz::View view{-10e-6, 10e-6, -5e-6, 5e-6};
  const std::string path = temp_png("cells");
  viz::render_png(f, o, view, path);
  const Image img = load(path);
  EXPECT_EQ(img.width, 400);
  EXPECT_EQ(img.height, 200);
  auto px = [&](double x_um, double y_um) { return viz::to_pixel(view, o.width, o.height, x_um * 1e-6, y_um * 1e-6); };
  for (auto [x, y, cell] : {std::tuple{-6.0, 0.0, 0u}, std::tuple{-4.0, 2.0, 0u}, std::tuple{5.0, -1.0, 1u},
                            std::tuple{7.0, -3.0, 1u}}) {
    const auto [u, v] = px(x, y);
    expect_color(img.at(u, v), viz::cell_color(cell), "element at " + std::to_string(x));
  }
  expect_color(img.at(px(0, 0).first, px(0, 0).second), {1, 1, 1}, "background between the cells");
  expect_color(img.at(px(9, 4).first, px(9, 4).second), {1, 1, 1}, "background, corner");
  // The membrane element (-4, 2) is outlined: dark pixels on its rim, none on the others' rims.
  const double rim = 0.95 * 1.0;  // um, just inside the disc edge (radius 1 um)
  const auto [mu, mv] = px(-4 + rim, 2);
  EXPECT_LT(img.at(mu, mv).r, 0.3) << "membrane outline";
  const auto [nu, nv] = px(-6 + 0.9, 0);  // 2 pixels inside the edge, clear of anti-aliasing
  expect_color(img.at(nu, nv), viz::cell_color(0), "no outline on an interior element");
  EXPECT_NE(viz::cell_color(0).r, viz::cell_color(1).r);
}

TEST(Render, NucleiContinuousColoursAndColourBar) {
  // A nucleus (radius 3 um) and elements coloured by phi in [0, 1].
  const io::Frame f = frame_of({{0, 0, 0, 0, 1, 3, 1, 0}, {-8, 0, 0, 0, 0, 0, 0.0, 0}, {8, 0, 0, 0, 0, 0, 1.0, 0},
                                {8, 4, 0, 0, 0, 0, 0.5, 0}});
  viz::RenderOptions o;
  o.width = 600, o.height = 300;
  o.r_eq_of_type = {2e-6};
  o.color = viz::ColorBy::Phi;
  const viz::View view{-10e-6, 10e-6, -5e-6, 5e-6};
  const std::string path = temp_png("phi");
  viz::render_png(f, o, view, path);
  const Image img = load(path);
  const int plot = 600 - 110;  // the colour bar takes the right 110 pixels
  auto px = [&](double x_um, double y_um) { return viz::to_pixel(view, plot, o.height, x_um * 1e-6, y_um * 1e-6); };
  expect_color(img.at(px(-8, 0).first, px(-8, 0).second), viz::ramp_color(0.0), "phi = 0");
  expect_color(img.at(px(8, 0).first, px(8, 0).second), viz::ramp_color(1.0), "phi = 1");
  expect_color(img.at(px(8, 4).first, px(8, 4).second), viz::ramp_color(0.5), "phi = 0.5");
  const viz::Rgb nucleus = img.at(px(0, 0).first, px(0, 0).second);  // translucent dark red on white
  EXPECT_GT(nucleus.r, nucleus.g + 0.2);
  EXPECT_GT(nucleus.r, nucleus.b + 0.2);
  // The bar: top = high end, bottom = low end of the ramp.
  const double font = 10.0;  // max(10, height / 40)
  const double bar_x = plot + 20 + 11, top = 2.5 * font + 3, bottom = 300 - 2.5 * font - 3;
  const double y0 = 2.5 * font, h = 300 - 5 * font;  // the bar's top and height
  for (double y : {top, 0.5 * (top + bottom), bottom})  // pixel centres at y + 0.5
    expect_color(img.at(bar_x, y), viz::ramp_color((y0 + h - y - 0.5) / h), "colour bar at y = " + std::to_string(y));
}

TEST(Render, MissingFieldIsAClearError) {
  const io::Frame f = frame_of({{0, 0, 0, 0, 0, 0, 1, 0}});
  viz::RenderOptions o;
  o.r_eq_of_type = {1e-6};
  o.color = viz::ColorBy::Polarity;
  try {
    viz::render_png(f, o, viz::View{-1e-5, 1e-5, -1e-5, 1e-5}, temp_png("missing"));
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("needs the polarity process"), std::string::npos) << e.what();
  }
}

// ---- 3D: the math ------------------------------------------------------------------------------

namespace {

const viz::Bounds kCube{{-1e-6, -1e-6, -1e-6}, {1e-6, 1e-6, 1e-6}};

viz::Camera view(const std::string& name) {
  const auto c = viz::named_view(name);
  EXPECT_TRUE(c) << name;
  return c ? *c : viz::Camera{};
}

}  // namespace

TEST(RenderCamera, NamedViewsProjectTheAxesWhereExpected) {
  // Per view: the world axes that point screen right, screen up and toward the camera.
  struct Case {
    const char* name;
    Vec3 right, up, toward;
  };
  for (const Case& c : {Case{"top", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, Case{"bottom", {1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                        Case{"front", {1, 0, 0}, {0, 0, 1}, {0, -1, 0}}, Case{"back", {-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                        Case{"right", {0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, Case{"left", {0, -1, 0}, {0, 0, 1}, {-1, 0, 0}}}) {
    const viz::Projection p = viz::make_projection(view(c.name), kCube, 200, 100);
    const double s = p.scale * 1e-6;  // pixels per um
    EXPECT_NEAR(p.scale, 50e6, 1.0) << c.name << ": the cube's 2 um fill the 100 pixels of the height";
    auto expect_at = [&](const Vec3& world, double x, double y, double depth, const std::string& what) {
      const viz::Projected q = p(1e-6 * world);
      EXPECT_NEAR(q.x, x, 1e-6) << c.name << " " << what;
      EXPECT_NEAR(q.y, y, 1e-6) << c.name << " " << what;
      EXPECT_NEAR(q.depth, depth, 1e-15) << c.name << " " << what;
      EXPECT_DOUBLE_EQ(q.factor, 1.0);
    };
    expect_at(c.right, 100 + s, 50, 0, "right");
    expect_at(c.up, 100, 50 - s, 0, "up");
    expect_at(c.toward, 100, 50, 1e-6, "toward the camera");
    expect_at({0, 0, 0}, 100, 50, 0, "centre");
  }
}

TEST(RenderCamera, IsoAndAzimuthElevation) {
  // iso: from +x, -y, +z, the three axes at 120 degrees on the screen; z straight up.
  const viz::Projection p = viz::make_projection(view("iso"), kCube, 400, 400);
  const double third = 1.0 / std::sqrt(3.0);
  EXPECT_NEAR(p.toward.x, third, 1e-8);
  EXPECT_NEAR(p.toward.y, -third, 1e-8);
  EXPECT_NEAR(p.toward.z, third, 1e-8);
  EXPECT_NEAR(p.up.z, std::sqrt(2.0 / 3.0), 1e-8);
  EXPECT_NEAR(p.up.x, -1 / std::sqrt(6.0), 1e-8);
  EXPECT_NEAR(p.up.y, 1 / std::sqrt(6.0), 1e-8);
  // Any camera: right, up, toward orthonormal.
  for (double a : {0.0, 30.0, 135.0, -70.0})
    for (double e : {-90.0, -20.0, 0.0, 60.0, 90.0}) {
      viz::Camera c;
      c.azimuth = a, c.elevation = e;
      const viz::Projection q = viz::make_projection(c, kCube, 100, 100);
      EXPECT_NEAR(dot(q.right, q.up), 0, 1e-12);
      EXPECT_NEAR(dot(q.right, q.toward), 0, 1e-12);
      EXPECT_NEAR(dot(q.up, q.toward), 0, 1e-12);
      EXPECT_NEAR(norm(q.up), 1, 1e-12);
      EXPECT_GE(q.up.z, -1e-12) << "z never points down on the screen";
    }
}

TEST(RenderCamera, TheBoxFitsTheImageZoomAndCentre) {
  const viz::Bounds box{{-3e-6, -1e-6, 0}, {5e-6, 2e-6, 4e-6}};
  for (bool perspective : {false, true})
    for (const char* name : {"top", "front", "iso", "left"}) {
      viz::Camera c = view(name);
      c.perspective = perspective;
      const viz::Projection p = viz::make_projection(c, box, 300, 200);
      double edge = -1e300;  // the largest overshoot beyond the image (<= 0: inside)
      for (int k = 0; k < 8; ++k) {
        const Vec3 q{k & 1 ? box.hi.x : box.lo.x, k & 2 ? box.hi.y : box.lo.y, k & 4 ? box.hi.z : box.lo.z};
        const viz::Projected r = p(q);
        edge = std::max({edge, -r.x, r.x - 300, -r.y, r.y - 200});
        EXPECT_GE(r.x, -1e-6) << name;
        EXPECT_LE(r.x, 300 + 1e-6) << name;
        EXPECT_GE(r.y, -1e-6) << name;
        EXPECT_LE(r.y, 200 + 1e-6) << name;
        if (perspective) {
          EXPECT_EQ(r.factor > 1, r.depth > 0) << name << ": near points larger";
        }
      }
      EXPECT_NEAR(edge, 0, 1e-6) << name << ": a corner touches the edge";
    }
  // Fitted to points (grown by a margin) instead: the farthest one touches the edge.
  const std::vector<Vec3> points{{0, 0, 0}, {2e-6, 0, 0}, {0, 0, 3e-6}};
  const viz::Projection fp = viz::make_projection(view("front"), box, 300, 200, points, 1e-6);
  EXPECT_NEAR(fp.scale, 100 / 3e-6, 1e-6 / 3e-6) << "box centre z = 2 um; the point z = 3 um, grown by 1 um, at the top";
  viz::Camera c = view("top");
  const double s1 = viz::make_projection(c, box, 300, 200).scale;
  c.zoom = 2, c.center = Vec3{1e-6, 1e-6, 0};
  const viz::Projection p = viz::make_projection(c, box, 300, 200);
  EXPECT_NEAR(p.scale, 2 * s1, 1e-6 * s1);
  const viz::Projected q = p({1e-6, 1e-6, 3e-6});
  EXPECT_NEAR(q.x, 150, 1e-9);
  EXPECT_NEAR(q.y, 100, 1e-9);
}

TEST(RenderShading, LitCentreBrighterThanRimAndNeverAboveOne) {
  const viz::Rgb base{0.2, 0.5, 0.8};
  const viz::Rgb centre = viz::shade(base, 0, 0, 1), rim = viz::shade(base, 1, 0, 0), dark = viz::shade(base, 0.6, -0.8, 0);
  EXPECT_GT(centre.g, rim.g);
  EXPECT_GT(rim.g, dark.g - 1e-12);
  EXPECT_NEAR(dark.g, 0.35 * base.g, 1e-9) << "ambient only, facing away from the light";
  for (double t = 0; t < 6.3; t += 0.1)
    for (double nz : {0.0, 0.5, 0.9, 1.0}) {
      const double s = std::sqrt(1 - nz * nz);
      const viz::Rgb c = viz::shade({1, 1, 1}, s * std::cos(t), s * std::sin(t), nz);
      EXPECT_LE(c.r, 1.0);
      EXPECT_GE(c.r, 0.35 - 1e-12);
    }
  // Facing the light: the base colour itself plus a little white.
  const double l = std::sqrt(0.45 * 0.45 + 0.55 * 0.55 + 0.85 * 0.85);
  const viz::Rgb lit = viz::shade(base, -0.45 / l, 0.55 / l, 0.85 / l);
  EXPECT_NEAR(lit.r - base.r, lit.b - base.b, 1e-9);
  EXPECT_GE(lit.r, base.r);
  EXPECT_LT(lit.r, base.r + 0.01);
}

TEST(RenderDepthOrder, FarToNearStable) {
  const std::vector<double> depth{3, -1, 2, -1, 5, 0};
  EXPECT_EQ(viz::depth_order(depth, {0, 1, 2, 3, 4, 5}), (std::vector<std::size_t>{1, 3, 5, 2, 0, 4}));
  EXPECT_EQ(viz::depth_order(depth, {4, 3, 1}), (std::vector<std::size_t>{3, 1, 4}));
}

TEST(RenderSection, ParsedAndFiltered) {
  viz::Section s = viz::parse_section("z=0:2e-6", 1e-6);
  EXPECT_EQ(s.axis, 2);
  EXPECT_DOUBLE_EQ(s.lo, -1e-6);
  EXPECT_DOUBLE_EQ(s.hi, 1e-6);
  s = viz::parse_section("x=3e-6", 1e-6);
  EXPECT_EQ(s.axis, 0);
  EXPECT_DOUBLE_EQ(s.lo, 2.5e-6);
  EXPECT_DOUBLE_EQ(s.hi, 3.5e-6);
  s = viz::parse_section("y=-1e-6:4e-6", 1e-6);
  EXPECT_EQ(s.axis, 1);
  EXPECT_DOUBLE_EQ(s.lo, -3e-6);
  for (const char* bad : {"", "z", "w=0", "z=", "z=abc", "z=0:", "z=0:-1e-6", "z=0:0", "z=1e-6x", "z:0"}) {
    try {
      viz::parse_section(bad, 1e-6);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--section"), std::string::npos) << e.what();
    }
  }
  const io::Frame f = frame_of({{0, 0, -3, 0, 0, 0, 1, 0}, {0, 0, 0.5, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 0},
                                {9, 9, -1, 0, 0, 0, 1, 0}, {0, 0, 1.5, 0, 0, 0, 1, 0}});
  EXPECT_EQ(viz::section_filter(f, viz::Section{2, -1e-6, 1e-6}), (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(viz::section_filter(f, std::nullopt).size(), 5u);
}

TEST(RenderPalette, OkabeItoAndRamp) {
  auto expect = [](const viz::Rgb& c, int r, int g, int b) {
    EXPECT_NEAR(c.r * 255, r, 0.5);
    EXPECT_NEAR(c.g * 255, g, 0.5);
    EXPECT_NEAR(c.b * 255, b, 0.5);
  };
  expect(viz::okabe_ito(0), 0, 0, 0);
  expect(viz::okabe_ito(1), 230, 159, 0);
  expect(viz::okabe_ito(2), 86, 180, 233);
  expect(viz::okabe_ito(3), 0, 158, 115);
  expect(viz::okabe_ito(4), 240, 228, 66);
  expect(viz::okabe_ito(5), 0, 114, 178);
  expect(viz::okabe_ito(6), 213, 94, 0);
  expect(viz::okabe_ito(7), 204, 121, 167);
  expect(viz::category_color(0), 230, 159, 0);  // black left out: categories from orange on
  expect(viz::category_color(7), 230, 159, 0);  // seven colours, cycled
  expect(viz::category_color(6), 204, 121, 167);
  expect(viz::ramp_color(0), 68, 1, 84);   // viridis ends
  expect(viz::ramp_color(1), 253, 231, 37);
  expect(viz::ramp_color(-1), 68, 1, 84);  // clamped
  // The ramp's lightness grows monotonically (readable in grey).
  double last = -1;
  for (double t = 0; t <= 1.0001; t += 0.05) {
    const viz::Rgb c = viz::ramp_color(t);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, last) << t;
    last = y;
  }
  for (const auto& [name, c] : viz::color_names()) EXPECT_EQ(viz::color_by_name(name), c);
  EXPECT_FALSE(viz::color_by_name("rainbow"));
}

TEST(RenderLegend, OneEntryPerCategoryInUse) {
  io::Frame f = frame_of({{0, 0, 0, 3, 0, 0, 1, 1}, {1, 0, 0, 3, 0, 0, 1, 0}, {2, 0, 0, 5, 0, 0, 1, 0},
                          {0, 0, 0, 3, 1, 2, 1, 0}});  // the last one a nucleus: listed last
  f.fields["phase"] = {2, 2, 0, 2};
  viz::RenderOptions o;
  o.three_d = true;
  auto legend = viz::legend_entries(f, o);
  ASSERT_EQ(legend.size(), 3u);
  EXPECT_EQ(legend[2].label, "nucleus");
  EXPECT_EQ(legend[0].label, "cell 3");
  EXPECT_EQ(legend[1].label, "cell 5");
  EXPECT_DOUBLE_EQ(legend[1].color.r, viz::category_color(5).r);
  o.color = viz::ColorBy::Phase;
  o.phase_names = {"G0", "I", "M1", "M2"};
  legend = viz::legend_entries(f, o);
  ASSERT_EQ(legend.size(), 3u);
  EXPECT_EQ(legend[0].label, "G0");
  EXPECT_EQ(legend[1].label, "M1");
  o.color = viz::ColorBy::Membrane;
  legend = viz::legend_entries(f, o);
  ASSERT_EQ(legend.size(), 3u);
  EXPECT_EQ(legend[0].label, "interior");
  EXPECT_EQ(legend[1].label, "membrane");
  o.color = viz::ColorBy::Phi;
  EXPECT_TRUE(viz::legend_entries(f, o).empty()) << "continuous: a colour bar instead";
  // Many cells, seven colours: each entry names the cells sharing it.
  io::Frame many;
  for (int k = 0; k < 20; ++k) many.points.push_back({k * 1e-6, 0, 0}), many.fields["cell"].push_back(k),
                               many.fields["kind"].push_back(0);
  o.color = viz::ColorBy::Cell;
  legend = viz::legend_entries(many, o);
  ASSERT_EQ(legend.size(), 7u);
  EXPECT_EQ(legend[0].label, "cells 0, 7, ...");
  EXPECT_EQ(legend[6].label, "cells 6, 13");
}

// ---- 3D: pictures ------------------------------------------------------------------------------

namespace {

double brightness(const viz::Rgb& c) { return c.r + c.g + c.b; }

}  // namespace

TEST(Render3D, ShadedSphereCentreBrighterThanRimNearOnTop) {
  // Two overlapping spheres on the z axis seen from the top: the near one (larger z) covers the
  // far one; seen from the bottom, the other way round. Centres brighter than rims.
  io::Frame f = frame_of({{0, 0, 3, 1, 0, 0, 1, 0}, {0.5, 0, -3, 2, 0, 0, 1, 0}});
  viz::RenderOptions o;
  o.width = o.height = 200;
  o.r_eq_of_type = {4e-6};
  o.three_d = true;
  o.legend = false;
  viz::Scene scene;
  scene.bounds = {{-5e-6, -5e-6, -5e-6}, {5e-6, 5e-6, 5e-6}};
  const std::string path = temp_png("sphere");
  for (const char* name : {"top", "bottom"}) {
    o.camera = *viz::named_view(name);
    viz::render(f, o, scene, path);
    const Image img = load(path);
    const viz::Projection p = viz::make_projection(o.camera, scene.bounds, 200, 200);
    const bool top = name[0] == 't';
    const viz::Projected c = p(top ? Vec3{0, 0, 3e-6} : Vec3{0.5e-6, 0, -3e-6});  // the near sphere's centre
    const viz::Rgb at = img.at(c.x, c.y), want_base = viz::category_color(top ? 1 : 2);
    const viz::Rgb want = viz::shade(want_base, 0, 0, 1);  // the centre faces the camera (0.5 um away at most)
    EXPECT_NEAR(at.r, want.r, 0.04) << name;
    EXPECT_NEAR(at.g, want.g, 0.04) << name;
    EXPECT_NEAR(at.b, want.b, 0.04) << name;
    const double r_px = 2e-6 * p.scale;
    const viz::Rgb rim = img.at(c.x + 0.9 * r_px, c.y + 0.2 * r_px);  // 3 pixels inside the edge
    EXPECT_GT(brightness(img.at(c.x, c.y)), brightness(rim) + 0.3) << name;
  }
}

TEST(Render3D, NoElementDrawnOutsideTheSection) {
  // A row of elements along x, 2 um apart; the section x = 0 +- 2.5 um keeps the three middle ones.
  std::vector<std::array<double, 8>> rows;
  for (int k = -4; k <= 4; ++k) rows.push_back({2.0 * k, 0, 0, static_cast<double>(k + 4), 0, 0, 1, 0});
  const io::Frame f = frame_of(rows);
  viz::RenderOptions o;
  o.width = 400, o.height = 200;
  o.r_eq_of_type = {1.6e-6};
  o.three_d = true;
  o.legend = false;
  o.camera = *viz::named_view("front");
  o.section = viz::parse_section("x=0:5e-6", 1e-6);
  viz::Scene scene;
  scene.bounds = viz::fit_bounds({f}, 1e-6);
  const std::string path = temp_png("section");
  viz::render(f, o, scene, path);
  const Image img = load(path);
  const viz::Projection p = viz::make_projection(o.camera, scene.bounds, o.width, o.height);
  for (int k = -4; k <= 4; ++k) {
    const viz::Projected c = p({2e-6 * k, 0, 0});
    const viz::Rgb at = img.at(c.x, c.y);
    if (std::abs(k) <= 1) EXPECT_LT(brightness(at), 2.9) << "element " << k << " drawn";
    else expect_color(at, {1, 1, 1}, "element " + std::to_string(k) + " cut away");
  }
}

TEST(Render3D, SectionOnA2DFrameIsRefused) {
  const io::Frame f = frame_of({{0, 0, 0, 0, 0, 0, 1, 0}});
  viz::RenderOptions o;
  o.r_eq_of_type = {1e-6};
  o.section = viz::Section{2, -1e-6, 1e-6};
  try {
    viz::render_png(f, o, viz::View{-1e-5, 1e-5, -1e-5, 1e-5}, temp_png("section-2d"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2D"), std::string::npos) << e.what();
  }
}

TEST(Render3D, LegendSwatchColoursAppearInThePicture) {
  // Three cells of a few elements; every swatch's colour is found among the shaded spheres.
  std::vector<std::array<double, 8>> rows;
  for (int cell = 0; cell < 3; ++cell)
    for (int k = 0; k < 4; ++k) rows.push_back({6.0 * cell + 2 * (k % 2), 2.0 * (k / 2), 0, 1.0 * cell, 0, 0, 1, 0});
  const io::Frame f = frame_of(rows);
  viz::RenderOptions o;
  o.width = 500, o.height = 300;
  o.r_eq_of_type = {2e-6};
  o.three_d = true;
  viz::Scene scene;
  scene.bounds = viz::fit_bounds({f}, 2e-6);
  const std::string path = temp_png("legend");
  viz::render(f, o, scene, path);
  const Image img = load(path);
  const auto legend = viz::legend_entries(f, o);
  ASSERT_EQ(legend.size(), 3u);
  for (const auto& e : legend) {
    int found = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width - 120; ++x) {  // the plot, not the legend itself
        const viz::Rgb c = img.at(x, y);
        found += std::abs(c.r - e.color.r) < 0.03 && std::abs(c.g - e.color.g) < 0.03 && std::abs(c.b - e.color.b) < 0.03;
      }
    EXPECT_GT(found, 3) << e.label;
  }
}

TEST(Render3D, PdfAndSvg) {
  const io::Frame f = frame_of({{0, 0, 0, 0, 0, 0, 1, 0}, {2, 0, 1, 1, 0, 0, 1, 0}});
  viz::RenderOptions o;
  o.width = o.height = 200;
  o.r_eq_of_type = {2e-6};
  o.three_d = true;
  viz::Scene scene;
  scene.bounds = viz::fit_bounds({f}, 2e-6);
  scene.walls = {viz::WallShape{false, 2, -1e-6, {}, 0}, viz::WallShape{true, 2, 0, {0, 0, 0}, 3e-6}};
  for (auto [format, head] : {std::pair{viz::RenderOptions::Format::Pdf, std::string("%PDF")},
                              std::pair{viz::RenderOptions::Format::Svg, std::string("<?xml")}}) {
    o.format = format;
    const std::string path = temp_png("vector") + (head[0] == '%' ? ".pdf" : ".svg");
    viz::render(f, o, scene, path);
    std::ifstream in(path, std::ios::binary);
    std::string start(5, '\0');
    in.read(start.data(), 5);
    EXPECT_EQ(start.substr(0, head.size()), head);
  }
}
