#include "sempp/io/frame_reader.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <regex>

#include "sempp/core/error.hpp"
#include "sempp/io/files.hpp"

namespace sempp::io {

const std::vector<double>& Frame::field(const std::string& name) const {
  const auto it = fields.find(name);
  if (it == fields.end()) throw RuntimeError("this frame has no field \"" + name + "\"");
  return it->second;
}

namespace {

template <class T>
void decode(const char* data, std::uint64_t bytes, std::vector<double>& out) {
  const std::size_t n = bytes / sizeof(T);
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    T v;
    std::memcpy(&v, data + k * sizeof(T), sizeof(T));
    out[k] = static_cast<double>(v);
  }
}

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = name + "=\"";
  const auto at = tag.find(key);
  if (at == std::string::npos) return "";
  const auto end = tag.find('"', at + key.size());
  return tag.substr(at + key.size(), end - at - key.size());
}

}  // namespace

Frame read_frame(const std::string& path) {
  const std::string bytes = read_file(path);
  auto bad = [&](const std::string& why) { return RuntimeError(path + ": not a sempp frame: " + why); };
  const auto marker = bytes.find("<AppendedData encoding=\"raw\">");
  if (marker == std::string::npos) throw bad("no raw appended data");
  const auto start = bytes.find('_', marker);
  if (start == std::string::npos) throw bad("no appended data marker");
  const std::string xml = bytes.substr(0, marker);
  const char* base = bytes.data() + start + 1;
  const std::size_t available = bytes.size() - start - 1;
  Frame f;
  if (const auto t = xml.find("Name=\"TimeValue\""); t != std::string::npos) {
    const auto gt = xml.find('>', t);
    f.time = std::stod(xml.substr(gt + 1));
  }
  const std::regex array_tag("<DataArray [^>]*format=\"appended\"[^>]*/>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), array_tag); it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    const std::string type = attribute(tag, "type"), name = attribute(tag, "Name");
    const std::uint64_t offset = std::stoull(attribute(tag, "offset"));
    const std::string comps = attribute(tag, "NumberOfComponents");
    if (offset + 8 > available) throw bad("array " + name + " beyond the end of the file");
    std::uint64_t size = 0;
    std::memcpy(&size, base + offset, 8);
    if (offset + 8 + size > available) throw bad("array " + name + " truncated");
    std::vector<double> values;
    const char* data = base + offset + 8;
    if (type == "Float64") decode<double>(data, size, values);
    else if (type == "UInt64") decode<std::uint64_t>(data, size, values);
    else if (type == "Int64") decode<std::int64_t>(data, size, values);
    else if (type == "UInt32") decode<std::uint32_t>(data, size, values);
    else if (type == "UInt16") decode<std::uint16_t>(data, size, values);
    else if (type == "UInt8") decode<std::uint8_t>(data, size, values);
    else if (type == "Int8") decode<std::int8_t>(data, size, values);
    else throw bad("unsupported type " + type);
    if (name == "Points") {
      f.points.resize(values.size() / 3);
      for (std::size_t k = 0; k < f.points.size(); ++k) f.points[k] = {values[3 * k], values[3 * k + 1], values[3 * k + 2]};
    } else if (name != "connectivity" && name != "offsets") {
      f.components[name] = comps.empty() ? 1 : std::stoi(comps);
      f.fields[name] = std::move(values);
    }
  }
  return f;
}

std::vector<std::pair<double, std::string>> read_collection(const std::string& pvd_path) {
  const std::string text = read_file(pvd_path);
  const std::filesystem::path dir = std::filesystem::path(pvd_path).parent_path();
  std::vector<std::pair<double, std::string>> out;
  const std::regex entry("<DataSet timestep=\"([^\"]+)\"[^>]*file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    out.emplace_back(std::stod((*it)[1].str()), (dir / (*it)[2].str()).string());
  return out;
}

}  // namespace sempp::io
