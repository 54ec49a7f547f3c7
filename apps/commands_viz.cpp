// `sempp render`: PNG snapshots of a run's frames (and an MP4 where ffmpeg is installed).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/frame_reader.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"
#include "sempp/viz/render.hpp"

namespace sempp::cli {

namespace fs = std::filesystem;

namespace {

struct RenderCommand {
  std::string dir, color = "cell", size = "1024x1024", slab, out;
  int frame = -1;
  bool all = false;
};

std::pair<double, double> parse_pair(const std::string& text, const std::string& option) {
  double a = 0, b = 0;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> a >> comma >> b) || comma != ',' || !(b > a))
    throw InputError(option + " expects LO,HI with LO < HI (got \"" + text + "\")");
  return {a, b};
}

bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

void run_render(const RenderCommand& c) {
  const fs::path dir(c.dir);
  const fs::path pvd = dir / "frames" / "trajectory.pvd";
  if (!fs::exists(pvd)) throw InputError(c.dir + " holds no frames (expected " + pvd.string() + ")");
  const auto loaded = io::load_scenario((dir / "scenario.toml").string());
  viz::RenderOptions o;
  o.three_d = loaded.scenario.system.dimension == 3;
  for (const auto& p : scaled_parameters(loaded.scenario)) o.r_eq_of_type.push_back(p.r_eq);
  const std::map<std::string, viz::ColorBy> colors = {{"cell", viz::ColorBy::Cell},
                                                      {"polarity", viz::ColorBy::Polarity},
                                                      {"phase", viz::ColorBy::Phase},
                                                      {"signal", viz::ColorBy::Signal},
                                                      {"phi", viz::ColorBy::Phi}};
  o.color = colors.at(c.color);
  if (std::sscanf(c.size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 16 || o.height < 16 ||
      o.width > 16384 || o.height > 16384)
    throw InputError("--size expects WIDTHxHEIGHT in pixels, 16 to 16384 (got \"" + c.size + "\")");
  if (!c.slab.empty()) o.slab = parse_pair(c.slab, "--slab");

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
  double r_max = 0;
  for (double r : o.r_eq_of_type) r_max = std::max(r_max, r);
  const viz::View view = viz::fit_view(frames, r_max);  // one view for every frame: movies do not jump

  const fs::path out_dir = c.all ? (c.out.empty() ? dir / "render" : fs::path(c.out)) : fs::path();
  if (c.all) fs::create_directories(out_dir);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06zu.png", pick[k]);
    fs::path target = c.all ? out_dir / name : (c.out.empty() ? dir / "render" / name : fs::path(c.out));
    if (!c.all && c.out.empty()) fs::create_directories(target.parent_path());
    if (c.all) std::snprintf(name, sizeof name, "frame_%06zu.png", k), target = out_dir / name;  // consecutive for ffmpeg
    viz::render_png(frames[k], o, view, target.string());
    if (!c.all) std::cout << target.string() << "\n";
  }
  if (c.all) {
    std::cout << frames.size() << " frames in " << out_dir.string() << "\n";
    if (on_path("ffmpeg")) {
      const std::string movie = (out_dir / "movie.mp4").string();
      const std::string cmd = "ffmpeg -loglevel error -y -framerate 10 -i '" + (out_dir / "frame_%06d.png").string() +
                              "' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p '" + movie + "'";
      if (std::system(cmd.c_str()) != 0) throw RuntimeError("ffmpeg failed to write " + movie);
      std::cout << movie << "\n";
    }
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto c = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand("render", "PNG snapshots of a run's frames (3D: orthographic along z)");
  cmd->add_option("dir", c->dir, "Output directory of a run")->required();
  auto* frame = cmd->add_option("--frame", c->frame, "Frame index (negative: from the end; default: the last)");
  cmd->add_flag("--all", c->all, "Every frame, numbered, and movie.mp4 where ffmpeg is installed")->excludes(frame);
  cmd->add_option("--color", c->color, "cell, polarity, phase, signal or phi")
      ->check(CLI::IsMember({"cell", "polarity", "phase", "signal", "phi"}))
      ->capture_default_str();
  cmd->add_option("--size", c->size, "Image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--slab", c->slab, "3D: only elements with LO <= z <= HI (m), e.g. -2e-6,2e-6");
  cmd->add_option("--out", c->out, "File (one frame) or folder (--all); default DIR/render/");
  cmd->callback([c] { run_render(*c); });
}

}  // namespace sempp::cli
