// PNG rendering: a known configuration gives an image of the requested size with the expected
// colours in the expected places (pixels read back with Cairo).
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <numeric>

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

TEST(Render, DepthShadingDrawsNearElementsOnTop) {
  // Two overlapping elements at the same (x, y): the near one (larger z) covers the far one; a slab
  // cut removes it again.
  io::Frame f = frame_of({{0, 0, 3, 1, 0, 0, 1, 0}, {0.5, 0, -3, 2, 0, 0, 1, 0}});
  viz::RenderOptions o;
  o.width = o.height = 200;
  o.r_eq_of_type = {4e-6};
  o.three_d = true;
  const viz::View view{-5e-6, 5e-6, -5e-6, 5e-6};
  const std::string path = temp_png("depth");
  viz::render_png(f, o, view, path);
  const auto [u, v] = viz::to_pixel(view, 200, 200, 0.2e-6, 0);
  expect_color(load(path).at(u, v), viz::cell_color(1), "the near element, full brightness");
  o.slab = {{-4e-6, 0.0}};
  viz::render_png(f, o, view, path);
  const viz::Rgb far = viz::cell_color(2);  // alone in the slab: its own depth is the nearest
  expect_color(load(path).at(u, v), far, "after the slab cut");
}

TEST(Render, OcclusionCullingKeepsTheImage) {
  // A close-packed ball of 3000 elements in 3D: drawing only the visible elements gives the image
  // of drawing all of them, up to the anti-aliased edges where deeper discs showed through.
  io::Frame f;
  const auto pts = close_packed_ball(3, 3000, 1e-6);
  for (std::size_t k = 0; k < pts.size(); ++k)
    f.points.push_back(pts[k]), f.fields["cell"].push_back(static_cast<double>(k % 7)), f.fields["type"].push_back(0),
        f.fields["kind"].push_back(0), f.fields["radius"].push_back(0), f.fields["phi"].push_back(1),
        f.fields["membrane"].push_back(0);
  viz::RenderOptions o;
  o.width = o.height = 400;
  o.r_eq_of_type = {1e-6};
  o.three_d = true;
  const viz::View view = viz::fit_view({f}, 1e-6);
  const std::string a = temp_png("cull-on"), b = temp_png("cull-off");
  viz::render_png(f, o, view, a);
  o.cull = false;
  viz::render_png(f, o, view, b);
  const Image ia = load(a), ib = load(b);
  std::size_t differ = 0;
  for (std::size_t p = 0; p < ia.pixels.size(); ++p) {
    const auto ca = ia.pixels[p], cb = ib.pixels[p];
    int d = 0;
    for (int sh : {0, 8, 16}) d = std::max(d, std::abs(static_cast<int>((ca >> sh) & 255) - static_cast<int>((cb >> sh) & 255)));
    differ += d > 10 ? 1 : 0;
  }
  o.cull = true;
  std::vector<std::size_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0);
  const auto visible = viz::visible_elements(f, o, view, o.width, all);
  std::printf("%zu of %zu elements visible; %zu of %zu pixels differ by more than 10/255\n", visible.size(),
              pts.size(), differ, ia.pixels.size());
  EXPECT_LT(visible.size(), pts.size() / 3);
  EXPECT_LE(differ, ia.pixels.size() / 50);  // 2 %: the anti-aliased edges between front discs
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
