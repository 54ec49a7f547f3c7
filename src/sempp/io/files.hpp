#pragma once
// File helpers: atomic writes (temporary file, then rename, so a reader never sees a truncated
// file and the previous version survives a failed write) and errors that name the file.
#include <cstdint>
#include <string>
#include <string_view>

namespace sempp::io {

// Writes `bytes` to `path` atomically; throws RuntimeError("cannot write PATH: reason").
void write_file_atomic(const std::string& path, std::string_view bytes);

std::string read_file(const std::string& path);  // throws RuntimeError
bool file_exists(const std::string& path);

// Appends to a file, throwing on any failure (full disk, ...).
class AppendFile {
 public:
  AppendFile() = default;
  AppendFile(const std::string& path, bool truncate);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void write(std::string_view text);
  void flush();                 // to the operating system; throws on failure
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t size_ = 0;  // bytes written so far, buffered included
};

// One writer per output directory: an exclusive advisory lock (flock) on DIR/.sempp-lock, taken
// by the constructor (which creates DIR when needed) and held while the object lives. The kernel
// releases it when the process ends, however it ends, so a killed run never leaves a stale lock.
// The file records its holder ("pid N, started T"). Another process's lock: InputError "DIR is
// being written by pid N (started T)". Children do not inherit it (close-on-exec).
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  static constexpr const char* kFile = ".sempp-lock";

 private:
  int fd_ = -1;
};

// The current time, UTC, ISO 8601 ("2024-05-01T12:00:00Z"), for manifests.
std::string now_iso();

// This process's resident set and its peak (VmRSS, VmHWM of /proc/self/status), bytes; 0 where
// the system does not tell.
struct ProcessMemory {
  std::uint64_t resident = 0, peak = 0;
};
ProcessMemory process_memory();

// Truncates a file to `size` bytes (resume).
void truncate_file(const std::string& path, std::uint64_t size);

}  // namespace sempp::io
