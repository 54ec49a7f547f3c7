#pragma once
// Reads the frames sempp writes (io/vtk.hpp): VTK XML PolyData with raw appended data and UInt64
// block headers. Not a general VTK reader: it reads exactly what vtp_frame() produces.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sempp/core/vec.hpp"

namespace sempp::io {

struct Frame {
  double time = 0.0;  // s
  std::vector<Vec3> points;
  std::map<std::string, std::vector<double>> fields;  // point data, components interleaved
  std::map<std::string, int> components;

  bool has(const std::string& name) const { return fields.count(name) > 0; }
  const std::vector<double>& field(const std::string& name) const;  // throws RuntimeError if absent
};

Frame read_frame(const std::string& path);  // throws RuntimeError naming the file

// The (time, file) entries of a run's frames/trajectory.pvd, files as absolute paths.
std::vector<std::pair<double, std::string>> read_collection(const std::string& pvd_path);

}  // namespace sempp::io
