// `sempp render`: snapshots of a run's frames (PNG, PDF or SVG; an MP4 where ffmpeg is installed).
// `sempp view`: one self-contained interactive HTML page of a run (three.js).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/frame_reader.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"
#include "sempp/viz/render.hpp"
#include "sempp/viz/view.hpp"

namespace sempp::cli {

namespace fs = std::filesystem;

namespace {

struct RenderCommand {
  std::string dir, color = "cell", size = "1024x1024", slab, section, out, view, center, range, palette, format;
  int frame = -1;
  bool all = false, perspective = false, legend = false, no_legend = false, no_walls = false;
  std::optional<double> azimuth, elevation;
  double zoom = 1.0;
};

std::pair<double, double> parse_pair(const std::string& text, const std::string& option) {
  double a = 0, b = 0;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> a >> comma >> b) || comma != ',' || !(b > a))
    throw InputError(option + " expects LO,HI with LO < HI (got \"" + text + "\")");
  return {a, b};
}

Vec3 parse_point(const std::string& text, const std::string& option) {
  Vec3 p;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.z) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof())
    throw InputError(option + " expects X,Y,Z in metres (got \"" + text + "\")");
  return p;
}

bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// The walls active at time t: those of the stage running then (a stage's `walls`, default all).
std::vector<viz::WallShape> walls_at(const Scenario& s, double t) {
  const StageDef* stage = s.stages.empty() ? nullptr : &s.stages.back();
  double start = 0;
  for (const StageDef& st : s.stages) {
    if (t < start + st.duration * (1 - 1e-9)) {
      stage = &st;
      break;
    }
    start += st.duration;
  }
  std::vector<viz::WallShape> out;
  for (const WallDef& w : s.walls) {
    if (stage && stage->walls && std::find(stage->walls->begin(), stage->walls->end(), w.name) == stage->walls->end())
      continue;
    out.push_back({w.cylinder, w.axis, w.position, w.center, w.radius});
  }
  return out;
}

// The run's frame collection, checked.
fs::path collection_of(const std::string& dir) {
  const fs::path pvd = fs::path(dir) / "frames" / "trajectory.pvd";
  if (!fs::exists(pvd)) throw InputError(dir + " holds no frames (expected " + pvd.string() + ")");
  return pvd;
}

// A run to draw: its scenario and what render and view take from it (dimension, element sizes,
// the largest r_eq, phase names) with the colouring asked for.
struct RunToDraw {
  io::LoadedScenario loaded;
  viz::RenderOptions options;
  double r_max = 0;
};

RunToDraw run_to_draw(const fs::path& dir, const std::string& color) {
  RunToDraw run{io::load_scenario((dir / "scenario.toml").string()), {}, 0};
  const Scenario& scenario = run.loaded.scenario;
  viz::RenderOptions& o = run.options;
  o.three_d = scenario.system.dimension == 3;
  for (const auto& p : scaled_parameters(scenario)) o.r_eq_of_type.push_back(p.r_eq);
  for (double r : o.r_eq_of_type) run.r_max = std::max(run.r_max, r);
  if (scenario.processes.count("cell_cycle") && scenario.processes.at("cell_cycle").count("phases"))
    if (const auto* names = std::get_if<std::vector<std::string>>(&scenario.processes.at("cell_cycle").at("phases")))
      o.phase_names = *names;
  o.color = *viz::color_by_name(color);
  return run;
}

void run_render(const RenderCommand& c) {
  const fs::path dir(c.dir);
  const fs::path pvd = collection_of(c.dir);
  RunToDraw run = run_to_draw(dir, c.color);
  const Scenario& scenario = run.loaded.scenario;
  viz::RenderOptions& o = run.options;
  const double r_max = run.r_max;
  if (std::sscanf(c.size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 16 || o.height < 16 ||
      o.width > 16384 || o.height > 16384)
    throw InputError("--size expects WIDTHxHEIGHT in pixels, 16 to 16384 (got \"" + c.size + "\")");
  if (!c.slab.empty() && !c.section.empty()) throw InputError("--slab is the old name of --section: give one of them");
  if ((!c.slab.empty() || !c.section.empty()) && !o.three_d)
    throw InputError(std::string(c.slab.empty() ? "--section" : "--slab") +
                     " cuts 3D frames; this run is 2D: every element is already in the plane");
  if (!c.slab.empty()) {
    const auto [lo, hi] = parse_pair(c.slab, "--slab");
    o.section = viz::Section{2, lo, hi};
  }
  if (!c.section.empty()) o.section = viz::parse_section(c.section, 2 * r_max);
  if (!c.range.empty()) o.range = parse_pair(c.range, "--range");

  // The camera: a named view, then azimuth / elevation on top of it.
  const bool camera_asked = !c.view.empty() || c.azimuth || c.elevation || c.perspective || !c.center.empty() || c.zoom != 1.0;
  if (camera_asked && !o.three_d)
    std::cerr << "sempp render: this run is 2D; --view, --azimuth, --elevation, --perspective, --center and --zoom "
                 "apply to 3D runs only\n";
  if (!c.view.empty()) o.camera = *viz::named_view(c.view);
  if (c.azimuth) o.camera.azimuth = *c.azimuth;
  if (c.elevation) o.camera.elevation = *c.elevation;
  o.camera.perspective = c.perspective;
  if (!c.center.empty()) o.camera.center = parse_point(c.center, "--center");
  if (!(c.zoom > 0)) throw InputError("--zoom must be positive");
  o.camera.zoom = c.zoom;
  if (c.legend) o.legend = true;
  if (c.no_legend) o.legend = false;
  if (!c.palette.empty()) o.palette = c.palette == "classic" ? viz::Palette::Classic : viz::Palette::OkabeIto;

  // The format: --format, else the extension of --out, else PNG.
  std::string format = c.format;
  if (format.empty() && !c.all) {
    const std::string ext = fs::path(c.out).extension().string();
    format = ext == ".pdf" ? "pdf" : ext == ".svg" ? "svg" : "png";
  }
  if (format.empty()) format = "png";
  o.format = format == "pdf" ? viz::RenderOptions::Format::Pdf
             : format == "svg" ? viz::RenderOptions::Format::Svg
                               : viz::RenderOptions::Format::Png;

  const auto entries = io::read_collection(pvd.string());
  if (entries.empty()) throw InputError(pvd.string() + " lists no frames");
  std::vector<std::size_t> pick;
  if (c.all) {
    for (std::size_t k = 0; k < entries.size(); ++k) pick.push_back(k);
  } else {
    const long k = c.frame < 0 ? static_cast<long>(entries.size()) + c.frame : c.frame;
    if (k < 0 || k >= static_cast<long>(entries.size()))
      throw InputError("--frame must be in [0, " + std::to_string(entries.size() - 1) + "] or negative from the end (got " +
                       std::to_string(c.frame) + ")");
    pick.push_back(static_cast<std::size_t>(k));
  }
  std::vector<io::Frame> frames;
  for (std::size_t k : pick) frames.push_back(io::read_frame(entries[k].second));
  // One view for every frame: movies do not jump. 3D: the box of the elements and the walls.
  viz::Scene scene;
  scene.view = viz::fit_view(frames, r_max);
  std::vector<viz::WallShape> every_wall;
  if (o.three_d && !c.no_walls)
    for (const WallDef& w : scenario.walls) every_wall.push_back({w.cylinder, w.axis, w.position, w.center, w.radius});
  scene.bounds = viz::fit_bounds(frames, r_max, every_wall);
  if (o.three_d) scene.framed = viz::framed_points(frames, o.section, scene.bounds, every_wall), scene.margin = r_max;

  const fs::path out_dir = c.all ? (c.out.empty() ? dir / "render" : fs::path(c.out)) : fs::path();
  if (c.all) fs::create_directories(out_dir);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06zu.%s", pick[k], format.c_str());
    fs::path target = c.all ? out_dir / name : (c.out.empty() ? dir / "render" / name : fs::path(c.out));
    if (!c.all && c.out.empty()) fs::create_directories(target.parent_path());
    if (c.all) std::snprintf(name, sizeof name, "frame_%06zu.%s", k, format.c_str()), target = out_dir / name;  // consecutive for ffmpeg
    if (o.three_d && !c.no_walls) scene.walls = walls_at(scenario, frames[k].time);
    viz::render(frames[k], o, scene, target.string());
    if (!c.all) std::cout << target.string() << "\n";
  }
  if (c.all) {
    std::cout << frames.size() << " frames in " << out_dir.string() << "\n";
    if (format != "png") {
      std::cerr << "sempp render: no movie.mp4 from " << format << " frames (the movie is made of PNG frames)\n";
    } else if (on_path("ffmpeg")) {
      const std::string movie = (out_dir / "movie.mp4").string();
      const std::string cmd = "ffmpeg -loglevel error -y -framerate 10 -i '" + (out_dir / "frame_%06d.png").string() +
                              "' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p '" + movie + "'";
      if (std::system(cmd.c_str()) != 0) throw RuntimeError("ffmpeg failed to write " + movie);
      std::cout << movie << "\n";
    } else {
      std::cerr << "sempp render: no movie.mp4: ffmpeg is not on PATH. Install it (Debian: sudo apt install ffmpeg, "
                   "or scripts/install-deps --optional) and run sempp render --all again\n";
    }
  }
}

struct ViewCommand {
  std::string dir, out, frames, color = "cell", range, palette;
  int every = 1;
  bool no_walls = false;
};

void run_view(const ViewCommand& c) {
  const fs::path dir(c.dir);
  const fs::path pvd = collection_of(c.dir);
  const std::string three_dir = viz::three_js_dir();
  viz::check_three_js(three_dir);  // before the frames are read
  RunToDraw run = run_to_draw(dir, c.color);
  const Scenario& scenario = run.loaded.scenario;
  viz::RenderOptions& o = run.options;
  const double r_max = run.r_max;
  if (!c.range.empty()) o.range = parse_pair(c.range, "--range");
  if (!c.palette.empty()) o.palette = c.palette == "classic" ? viz::Palette::Classic : viz::Palette::OkabeIto;

  const auto entries = io::read_collection(pvd.string());
  if (entries.empty()) throw InputError(pvd.string() + " lists no frames");
  const std::vector<std::size_t> pick = viz::select_frames(entries.size(), c.frames, c.every);
  viz::ViewPage page;
  page.title = fs::absolute(dir).lexically_normal().filename().string();
  if (page.title.empty()) page.title = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  page.three_d = o.three_d;
  page.color = c.color;
  if (!c.no_walls && o.three_d)
    for (const WallDef& w : scenario.walls) page.walls.push_back({w.cylinder, w.axis, w.position, w.center, w.radius});
  // Two passes, one frame in memory at a time: the box and colour ranges, then the frames.
  viz::ColoringScan scan(o);
  bool first = true;
  for (std::size_t k : pick) {
    std::vector<io::Frame> one;
    one.push_back(io::read_frame(entries[k].second));
    scan.add(one[0]);
    if (one[0].points.empty()) continue;
    const viz::Bounds b = viz::fit_bounds(one, r_max, page.walls);
    for (int a = 0; a < 3; ++a)
      page.box.lo[a] = first ? b.lo[a] : std::min(page.box.lo[a], b.lo[a]),
      page.box.hi[a] = first ? b.hi[a] : std::max(page.box.hi[a], b.hi[a]);
    first = false;
  }
  page.colorings = scan.colorings();
  const bool offered = std::any_of(page.colorings.begin(), page.colorings.end(),
                                   [&](const viz::ViewColoring& v) { return v.name == c.color; });
  if (!offered) throw RuntimeError(viz::field_info(o.color).needs);
  for (std::size_t k : pick) {
    page.frames.push_back(viz::encode_frame(io::read_frame(entries[k].second), o, page.box, page.colorings));
    page.frame_numbers.push_back(k);
  }
  const fs::path out = c.out.empty() ? dir / "view.html" : fs::path(c.out);
  const std::string html = viz::view_html(page, three_dir);
  std::ofstream file(out, std::ios::binary);
  if (!file || !file.write(html.data(), static_cast<std::streamsize>(html.size())) || !file.flush())
    throw RuntimeError("cannot write " + out.string());
  char size[64];
  std::snprintf(size, sizeof size, "%.2f MB", static_cast<double>(html.size()) / 1e6);
  std::cout << out.string() << ": " << size << ", " << page.frames.size() << " of " << entries.size() << " frames\n";
  if (const std::string warning = viz::size_warning(html.size()); !warning.empty()) std::cerr << "sempp view: " << warning << "\n";
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto c = std::make_shared<ViewCommand>();
  CLI::App* cmd = app.add_subcommand(
      "view", "One self-contained HTML page of a run (three.js): orbit, time slider, colours, section, hover");
  cmd->add_option("dir", c->dir, "Output directory of a run")->required();
  cmd->add_option("-o,--out", c->out, "The HTML file (default DIR/view.html)");
  cmd->add_option("--frames", c->frames,
                  "Frames A:B, indices from A to B inclusive (either may be left out; negative from the end; "
                  "default every frame)");
  cmd->add_option("--every", c->every, "Every k-th frame of the range (from A)")->capture_default_str();
  std::vector<std::string> colors;
  for (const auto& [name, _] : viz::color_names()) colors.push_back(name);
  cmd->add_option("--color", c->color,
                  "The colouring shown first (the page offers every one the run has): as sempp render --color")
      ->check(CLI::IsMember(colors))
      ->capture_default_str();
  cmd->add_option("--range", c->range, "Colour range LO,HI of --color when continuous (default: over the frames)");
  cmd->add_option("--palette", c->palette, "okabe-ito (colour-blind safe; 3D default) or classic (2D default)")
      ->check(CLI::IsMember({"okabe-ito", "classic"}));
  cmd->add_flag("--no-walls", c->no_walls, "3D: leave the scenario's walls out");
  cmd->footer("The page opens offline in a browser. URL fragment: #frame=K&color=NAME&view=top&section=z:0:2&walls=0&panel=0&pick=X,Y "
              "(section in um: AXIS:POSITION[:THICKNESS]). three.js comes from Debian's libjs-three "
              "(/usr/share/javascript/three, or $SEMPP_THREE_DIR). Pages above 50 MB are warned about.");
  cmd->callback([c] { run_view(*c); });
}

void add_render_command(CLI::App& app) {
  auto c = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Snapshots of a run's frames: 2D as discs; 3D as shaded spheres seen by a camera (default iso)");
  cmd->add_option("dir", c->dir, "Output directory of a run")->required();
  auto* frame = cmd->add_option("--frame", c->frame, "Frame index (negative: from the end; default: the last)");
  cmd->add_flag("--all", c->all,
                "Every frame, numbered, and movie.mp4 where ffmpeg is installed (PNG; Debian: apt install ffmpeg)")
      ->excludes(frame);
  std::vector<std::string> colors;
  for (const auto& [name, _] : viz::color_names()) colors.push_back(name);
  cmd->add_option("--color", c->color,
                  "cell, phase, membrane (a legend); polarity (polar distance), phi, signal (complex b), ligand (a), "
                  "receptor (f), density_int, density_ext (a colour bar)")
      ->check(CLI::IsMember(colors))
      ->capture_default_str();
  cmd->add_option("--range", c->range, "Colour range LO,HI of a continuous field (in the field's stored unit)");
  cmd->add_option("--size", c->size, "Image size WIDTHxHEIGHT in pixels (PDF, SVG: points)")->capture_default_str();
  cmd->add_option("--view", c->view, "3D: top, bottom, front (from -y), back, left, right or iso (default)")
      ->check(CLI::IsMember({"top", "bottom", "front", "back", "left", "right", "iso"}));
  cmd->add_option("--azimuth", c->azimuth, "3D: camera azimuth in degrees about z (0: front, from -y; 90: right, from +x)");
  cmd->add_option("--elevation", c->elevation, "3D: camera elevation in degrees above the xy plane (90: top)");
  cmd->add_flag("--perspective", c->perspective, "3D: perspective projection (default orthographic)");
  cmd->add_option("--center", c->center, "3D: point X,Y,Z (m) at the image centre (default: the frames' box centre)");
  cmd->add_option("--zoom", c->zoom, "3D: magnification about the centre (default 1: the rendered frames' elements fill the image)");
  cmd->add_option("--section", c->section,
                  "3D: only the elements within a slab AXIS=VALUE[:THICKNESS] (m; default thickness 2 r_eq), e.g. "
                  "z=0:2e-6");
  cmd->add_option("--slab", c->slab, "3D: --section along z given as LO,HI (m), e.g. -2e-6,2e-6");
  cmd->add_flag("--legend", c->legend, "Legend or colour bar with units (default in 3D; 2D keeps its classic look)");
  cmd->add_flag("--no-legend", c->no_legend, "No legend or colour bar with units");
  cmd->add_option("--palette", c->palette, "okabe-ito (colour-blind safe; 3D default) or classic (2D default)")
      ->check(CLI::IsMember({"okabe-ito", "classic"}));
  cmd->add_flag("--no-walls", c->no_walls, "3D: do not draw the scenario's walls");
  cmd->add_option("--format", c->format, "png, pdf or svg (default: from --out's extension, else png)")
      ->check(CLI::IsMember({"png", "pdf", "svg"}));
  cmd->add_option("--out", c->out, "File (one frame) or folder (--all); default DIR/render/");
  cmd->callback([c] { run_render(*c); });
}

}  // namespace sempp::cli
