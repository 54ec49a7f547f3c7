#include "sempp/io/checkpoint.hpp"

#include <zlib.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "sempp/core/bytes.hpp"
#include "sempp/core/error.hpp"

namespace sempp::io {

namespace {
constexpr char kMagic[8] = {'S', 'E', 'M', 'P', 'P', 'C', 'K', 'P'};

std::uint32_t crc(std::string_view bytes) {
  uLong c = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed large buffers in pieces.
  for (std::size_t at = 0; at < bytes.size(); at += 1u << 30) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, 1u << 30);
    c = crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(c);
}
}  // namespace

std::string encode_checkpoint(const Checkpoint& c) {
  nlohmann::json meta = {{"scenario", c.meta.scenario_json},
                         {"observables_bytes", c.meta.observables_bytes},
                         {"cells_bytes", c.meta.cells_bytes},
                         {"frames", nlohmann::json::array()}};
  for (const auto& [t, file] : c.meta.frames) meta["frames"].push_back({{"time", t}, {"file", file}});
  ByteWriter w;
  for (char ch : kMagic) w.put(ch);
  w.put(kCheckpointVersion);
  w.put_string(meta.dump());
  w.put_string(c.state);
  w.put(crc(w.bytes()));
  return std::move(w.bytes());
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& path) {
  auto bad = [&](const std::string& why) { return RuntimeError(path + ": not a usable checkpoint: " + why); };
  if (bytes.size() < sizeof kMagic + 4 + 4 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw bad("missing the sempp checkpoint header");
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  if (crc(bytes.substr(0, bytes.size() - 4)) != stored) throw bad("checksum mismatch (the file is corrupted or truncated)");
  ByteReader r(bytes.substr(0, bytes.size() - 4), path);
  for (std::size_t k = 0; k < sizeof kMagic; ++k) r.get<char>();
  if (const auto v = r.get<std::uint32_t>(); v != kCheckpointVersion)
    throw bad("format version " + std::to_string(v) + ", this sempp reads version " + std::to_string(kCheckpointVersion));
  Checkpoint c;
  const nlohmann::json meta = nlohmann::json::parse(r.get_string(), nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) throw bad("unreadable metadata");
  try {  // missing keys and wrong types are json exceptions: report them as a bad checkpoint
    c.meta.scenario_json = meta.at("scenario").get<std::string>();
    c.meta.observables_bytes = meta.at("observables_bytes").get<std::uint64_t>();
    c.meta.cells_bytes = meta.at("cells_bytes").get<std::uint64_t>();
    for (const auto& f : meta.at("frames")) c.meta.frames.emplace_back(f.at("time").get<double>(), f.at("file").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("unreadable metadata (") + e.what() + ")");
  }
  c.state = r.get_string();
  if (!r.done()) throw bad("trailing data");
  return c;
}

}  // namespace sempp::io
