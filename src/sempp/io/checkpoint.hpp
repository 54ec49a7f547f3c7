#pragma once
// Checkpoint files: the complete simulation state plus what the output needs to resume (the
// resolved scenario, the sizes of the tables and the frame list), with a format version and a
// CRC-32 of everything before it. A corrupted or truncated file is rejected, never half-loaded.
//
//   "SEMPPCKP" | u32 version | u64 n | meta (JSON, n bytes) | u64 m | state (m bytes) | u32 crc32
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sempp::io {

struct CheckpointMeta {
  std::string scenario_json;  // the resolved scenario of the run that wrote it
  std::uint64_t observables_bytes = 0, cells_bytes = 0;
  std::vector<std::pair<double, std::string>> frames;
};

struct Checkpoint {
  CheckpointMeta meta;
  std::string state;  // Simulation::save_state()
};

inline constexpr std::uint32_t kCheckpointVersion = 2;  // 2: cells carry their cycle phase

std::string encode_checkpoint(const Checkpoint& c);
// Throws RuntimeError naming `path` when the data is not a valid checkpoint.
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& path);

}  // namespace sempp::io
