#include "sempp/viz/view.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sempp/core/error.hpp"
#include "sempp/viz/view_template.inc"  // kViewTemplate: view_template.html, embedded by src/CMakeLists.txt

namespace sempp::viz {

// ---- Frame selection -------------------------------------------------------------------------

std::vector<std::size_t> select_frames(std::size_t count, const std::string& range, int every) {
  if (every < 1) throw InputError("--every must be a positive number of frames (got " + std::to_string(every) + ")");
  if (count == 0) return {};
  const long n = static_cast<long>(count);
  const auto bad = [&] {
    return InputError("--frames expects A:B, frame indices from A to B inclusive (either may be left out; negative "
                      "from the end), in [0, " + std::to_string(n - 1) + "] (got \"" + range + "\")");
  };
  const auto index = [&](const std::string& text, long empty) {
    if (text.empty()) return empty;
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(text, &used);
    } catch (const std::logic_error&) {
      throw bad();
    }
    if (used != text.size()) throw bad();
    if (v < 0) v += n;
    if (v < 0 || v >= n) throw bad();
    return v;
  };
  long first = 0, last = n - 1;
  if (!range.empty()) {
    const auto colon = range.find(':');
    if (colon == std::string::npos) {
      if (range.empty()) throw bad();
      first = last = index(range, 0);
    } else {
      first = index(range.substr(0, colon), 0);
      last = index(range.substr(colon + 1), n - 1);
    }
    if (first > last) throw bad();
  }
  std::vector<std::size_t> out;
  for (long k = first; k <= last; k += every) out.push_back(static_cast<std::size_t>(k));
  return out;
}

// ---- zlib and base64 -------------------------------------------------------------------------

std::string deflate_bytes(const std::string& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw RuntimeError("zlib could not compress a frame");
  out.resize(size);
  return out;
}

std::string inflate_bytes(const std::string& compressed) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw RuntimeError("zlib: inflateInit failed");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  z.avail_in = static_cast<uInt>(compressed.size());
  std::string out;
  char buffer[65536];
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buffer, sizeof buffer - z.avail_out);
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) throw RuntimeError("corrupt deflate data");
  return out;
}

namespace {
constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const std::uint32_t v = b[k] << 16 | b[k + 1] << 8 | b[k + 2];
    out += {kBase64[v >> 18], kBase64[(v >> 12) & 63], kBase64[(v >> 6) & 63], kBase64[v & 63]};
  }
  if (k + 1 == bytes.size()) {
    const std::uint32_t v = b[k] << 16;
    out += {kBase64[v >> 18], kBase64[(v >> 12) & 63], '=', '='};
  } else if (k + 2 == bytes.size()) {
    const std::uint32_t v = b[k] << 16 | b[k + 1] << 8;
    out += {kBase64[v >> 18], kBase64[(v >> 12) & 63], kBase64[(v >> 6) & 63], '='};
  }
  return out;
}

std::string base64_decode(const std::string& text) {
  std::string out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char ch : text) {
    if (ch == '=') break;
    const char* at = std::strchr(kBase64, ch);
    if (ch == '\0' || !at) throw RuntimeError("base64: bad character");
    v = v << 6 | static_cast<std::uint32_t>(at - kBase64);
    bits += 6;
    if (bits >= 8) bits -= 8, out += static_cast<char>((v >> bits) & 255);
  }
  return out;
}

// ---- Colourings ------------------------------------------------------------------------------

namespace {

constexpr int kLevels = 254;       // continuous fields: indices 0..254
constexpr std::uint8_t kNucleusIndex = 255;

// The field value that palette index i stands for.
double index_value(const ViewColoring& c, int i) {
  switch (c.color) {
    case ColorBy::Cell:
    case ColorBy::Membrane: return i;
    case ColorBy::Phase: return i - 1;
    case ColorBy::Polarity: return c.hi * (2.0 * i / kLevels - 1.0);
    default: return c.lo + (c.hi - c.lo) * i / kLevels;
  }
}

}  // namespace

ColoringScan::ColoringScan(const RenderOptions& options) : options_(options) {}

void ColoringScan::add(const io::Frame& frame) {
  if (first_) {
    for (const auto& [name, color] : color_names())
      if (frame.has(field_info(color).field)) {
        ViewColoring c;
        c.color = color, c.name = name;
        c.lo = 1e300, c.hi = -1e300;
        found_.push_back(c);
      }
    first_ = false;
  }
  std::vector<ViewColoring> kept;
  for (ViewColoring& c : found_) {
    if (!frame.has(field_info(c.color).field)) continue;  // only the fields of every frame
    if (!is_categorical(c.color)) {
      RenderOptions o = options_;
      o.color = c.color;
      if (c.color != options_.color) o.range.reset();  // --range is that of --color
      const auto [lo, hi] = color_range(frame, o);
      c.lo = std::min(c.lo, lo), c.hi = std::max(c.hi, hi);
    }
    kept.push_back(std::move(c));
  }
  found_ = std::move(kept);
}

std::vector<ViewColoring> ColoringScan::colorings() const {
  std::vector<ViewColoring> out = found_;
  const Palette palette = palette_of(options_);
  for (ViewColoring& c : out) {
    if (is_categorical(c.color)) c.lo = 0, c.hi = 1;
    if (c.color == ColorBy::Polarity) c.hi = std::max(std::abs(c.lo), std::abs(c.hi)), c.lo = -c.hi;
    if (c.color == ColorBy::Cell) c.cycle = palette == Palette::Classic ? 255 : 7;
    c.palette.resize(256);
    for (int i = 0; i < 255; ++i) c.palette[i] = field_color(c.color, palette, index_value(c, i), c.lo, c.hi);
    c.palette[kNucleusIndex] = nucleus_color();
    if (c.color == ColorBy::Phase) {
      c.labels.assign(256, "");
      c.labels[0] = "no cycle";
      for (int i = 1; i < 255; ++i)
        c.labels[i] = i - 1 < static_cast<int>(options_.phase_names.size()) ? options_.phase_names[i - 1]
                                                                            : "phase " + std::to_string(i - 1);
    } else if (c.color == ColorBy::Membrane) {
      c.labels = {"interior", "membrane"};
    }
  }
  return out;
}

std::uint8_t palette_index(const io::Frame& frame, const ViewColoring& c, std::size_t k) {
  if (frame.field("kind")[k] == 1) return kNucleusIndex;
  const double v = frame.field(field_info(c.color).field)[k];
  long i = 0;
  switch (c.color) {
    case ColorBy::Cell: i = std::lround(v) % std::max(1, c.cycle); break;
    case ColorBy::Membrane: i = v > 0 ? 1 : 0; break;
    case ColorBy::Phase: i = std::lround(v) + 1; break;
    case ColorBy::Polarity: i = std::lround((v / (c.hi > 0 ? c.hi : 1.0) + 1.0) * 0.5 * kLevels); break;
    default: i = std::lround((v - c.lo) / (c.hi - c.lo) * kLevels); break;
  }
  return static_cast<std::uint8_t>(std::clamp(i, 0L, static_cast<long>(kLevels)));
}

// ---- Frames ----------------------------------------------------------------------------------

namespace {

template <typename T>
void put(std::string& block, std::vector<ArrayInfo>& arrays, const std::string& name, const char* type,
         const std::vector<T>& values) {
  while (block.size() % 4) block += '\0';
  arrays.push_back({name, type, block.size(), values.size()});
  block.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

}  // namespace

EncodedFrame encode_frame(const io::Frame& frame, const RenderOptions& options, const Bounds& box,
                          const std::vector<ViewColoring>& colorings) {
  const std::size_t n = frame.points.size();
  EncodedFrame e;
  e.time = frame.time, e.n = n;
  std::vector<std::uint16_t> pos(3 * n);
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) {
      const double extent = box.hi[a] - box.lo[a];
      const double u = extent > 0 ? (frame.points[k][a] - box.lo[a]) / extent : 0.0;
      pos[3 * k + a] = static_cast<std::uint16_t>(std::lround(std::clamp(u, 0.0, 1.0) * 65535.0));
    }
  std::vector<float> radius(n);
  std::vector<std::uint32_t> id(n), cell(n);
  std::vector<std::uint8_t> kind(n);
  for (std::size_t k = 0; k < n; ++k) {
    radius[k] = static_cast<float>(element_radius(frame, options, k) * 1e6);
    id[k] = static_cast<std::uint32_t>(frame.field("id")[k]);
    cell[k] = static_cast<std::uint32_t>(frame.field("cell")[k]);
    kind[k] = static_cast<std::uint8_t>(frame.field("kind")[k]);
  }
  std::string block;
  put(block, e.arrays, "pos", "u16", pos);
  put(block, e.arrays, "radius", "f32", radius);
  put(block, e.arrays, "id", "u32", id);
  put(block, e.arrays, "cell", "u32", cell);
  put(block, e.arrays, "kind", "u8", kind);
  if (frame.has("phase")) {
    std::vector<std::int8_t> phase(n);
    for (std::size_t k = 0; k < n; ++k) phase[k] = static_cast<std::int8_t>(frame.field("phase")[k]);
    put(block, e.arrays, "phase", "i8", phase);
  }
  for (const ViewColoring& c : colorings) {
    std::vector<std::uint8_t> index(n);
    for (std::size_t k = 0; k < n; ++k) index[k] = palette_index(frame, c, k);
    put(block, e.arrays, "c:" + c.name, "u8", index);
  }
  e.raw_bytes = block.size();
  e.block = deflate_bytes(block);
  return e;
}

DecodedFrame decode_frame(const EncodedFrame& frame, const Bounds& box) {
  const std::string raw = inflate_bytes(frame.block);
  if (raw.size() != frame.raw_bytes) throw RuntimeError("decode_frame: the block has the wrong size");
  DecodedFrame d;
  for (const ArrayInfo& a : frame.arrays) {
    const char* at = raw.data() + a.offset;
    std::vector<double> v(a.count);
    for (std::size_t k = 0; k < a.count; ++k) {
      if (a.type == "u16") v[k] = reinterpret_cast<const std::uint16_t*>(at)[k];
      else if (a.type == "u32") v[k] = reinterpret_cast<const std::uint32_t*>(at)[k];
      else if (a.type == "f32") v[k] = reinterpret_cast<const float*>(at)[k];
      else if (a.type == "i8") v[k] = reinterpret_cast<const std::int8_t*>(at)[k];
      else v[k] = reinterpret_cast<const std::uint8_t*>(at)[k];
    }
    if (a.name == "pos") {
      for (std::size_t k = 0; k + 2 < v.size(); k += 3) {
        Vec3 p;
        for (int ax = 0; ax < 3; ++ax) p[ax] = box.lo[ax] + v[k + ax] / 65535.0 * (box.hi[ax] - box.lo[ax]);
        d.points.push_back(p);
      }
    } else if (a.name == "radius") {
      for (double r : v) d.radius.push_back(r * 1e-6);
    } else {
      d.arrays.emplace_back(a.name, std::move(v));
    }
  }
  return d;
}

std::string size_warning(std::size_t bytes) {
  constexpr std::size_t kLimit = 50'000'000;
  if (bytes <= kLimit) return "";
  char text[256];
  std::snprintf(text, sizeof text,
                "warning: the page is %.1f MB, above 50 MB: browsers may be slow to open it; make it smaller with "
                "--every K (every k-th frame) or --frames A:B (a range)",
                static_cast<double>(bytes) / 1e6);
  return text;
}

// ---- The page --------------------------------------------------------------------------------

std::string three_js_dir() {
  const char* dir = std::getenv("SEMPP_THREE_DIR");
  return dir && *dir ? dir : "/usr/share/javascript/three";
}

namespace {

const char* const kScripts[] = {"/three.min.js", "/examples/js/controls/OrbitControls.js"};

std::string read_script(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RuntimeError("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  // Inside <script>: "</script" would end it early (three.js holds none; kept safe all the same).
  for (std::size_t at = 0; (at = text.find("</script", at)) != std::string::npos;) text.replace(at, 2, "<\\/");
  return text;
}

nlohmann::json rgb_json(const Rgb& c) {
  return {std::lround(c.r * 255), std::lround(c.g * 255), std::lround(c.b * 255)};
}

}  // namespace

void check_three_js(const std::string& three_dir) {
  for (const char* script : kScripts)
    if (!std::filesystem::is_regular_file(three_dir + script))
      throw RuntimeError("sempp view needs three.js: " + three_dir + script +
                         " is missing. Install Debian's libjs-three (sudo apt install libjs-three, or "
                         "scripts/install-deps), or set SEMPP_THREE_DIR to a folder holding three.min.js and "
                         "examples/js/controls/OrbitControls.js");
}

std::string view_html(const ViewPage& page, const std::string& three_dir) {
  check_three_js(three_dir);
  const std::string three = read_script(three_dir + kScripts[0]);
  const std::string orbit = read_script(three_dir + kScripts[1]);
  using nlohmann::json;
  json data;
  data["title"] = page.title;
  data["dimension"] = page.three_d ? 3 : 2;
  data["box"] = {{"lo", {page.box.lo.x * 1e6, page.box.lo.y * 1e6, page.box.lo.z * 1e6}},
                 {"hi", {page.box.hi.x * 1e6, page.box.hi.y * 1e6, page.box.hi.z * 1e6}}};
  data["walls"] = json::array();
  for (const WallShape& w : page.walls)
    data["walls"].push_back({{"cylinder", w.cylinder}, {"axis", w.axis}, {"position", w.position * 1e6},
                             {"center", {w.center.x * 1e6, w.center.y * 1e6, w.center.z * 1e6}}, {"radius", w.radius * 1e6}});
  data["color"] = page.color;
  data["colorings"] = json::array();
  for (const ViewColoring& c : page.colorings) {
    const FieldInfo info = field_info(c.color);
    json palette = json::array();
    for (const Rgb& rgb : c.palette) palette.push_back(rgb_json(rgb));
    data["colorings"].push_back({{"name", c.name}, {"title", info.title}, {"unit", info.unit},
                                 {"unit_scale", info.unit_scale}, {"categorical", is_categorical(c.color)},
                                 {"lo", c.lo}, {"hi", c.hi}, {"palette", palette}, {"labels", c.labels}});
  }
  data["frames"] = json::array();
  for (std::size_t k = 0; k < page.frames.size(); ++k) {
    const EncodedFrame& f = page.frames[k];
    json arrays = json::array();
    for (const ArrayInfo& a : f.arrays) arrays.push_back({a.name, a.type, a.offset, a.count});
    data["frames"].push_back({{"time", f.time}, {"index", k < page.frame_numbers.size() ? page.frame_numbers[k] : k},
                              {"n", f.n}, {"bytes", f.raw_bytes}, {"arrays", arrays}, {"data", base64_encode(f.block)}});
  }
  // '<' only occurs in JSON strings: as \u003c it cannot close the <script> holding the data.
  std::string json_text = data.dump();
  for (std::size_t at = 0; (at = json_text.find('<', at)) != std::string::npos;) json_text.replace(at, 1, "\\u003c");

  const std::string tmpl(reinterpret_cast<const char*>(kViewTemplate), sizeof kViewTemplate);
  const std::pair<const char*, const std::string*> slots[] = {
      {"/*@THREE_JS@*/", &three}, {"/*@ORBIT_CONTROLS@*/", &orbit}, {"/*@DATA@*/", &json_text}};
  std::string out;
  out.reserve(tmpl.size() + three.size() + orbit.size() + json_text.size());
  std::size_t at = 0;
  while (true) {  // the slots in the template's order, each filled once
    std::size_t next = std::string::npos;
    const std::pair<const char*, const std::string*>* slot = nullptr;
    for (const auto& s : slots) {
      const std::size_t p = tmpl.find(s.first, at);
      if (p < next) next = p, slot = &s;
    }
    if (!slot) break;
    out.append(tmpl, at, next - at);
    out += *slot->second;
    at = next + std::strlen(slot->first);
  }
  out.append(tmpl, at, std::string::npos);
  return out;
}

}  // namespace sempp::viz
