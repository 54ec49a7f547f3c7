#include "sempp/io/vtk.hpp"

#include <cstdint>
#include <sstream>

#include "sempp/core/error.hpp"

namespace sempp::io {

namespace {

struct Appended {
  std::string data;     // the appended section
  std::ostringstream xml;

  template <class T>
  void array(const char* vtk_type, const char* name, const std::vector<T>& values, int components = 1) {
    xml << "        <DataArray type=\"" << vtk_type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
        << "\" format=\"appended\" offset=\"" << data.size() << "\"/>\n";
    const std::uint64_t bytes = values.size() * sizeof(T);
    data.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    data.append(reinterpret_cast<const char*>(values.data()), bytes);
  }
};

}  // namespace

std::string vtp_frame(const Simulation& sim) {
  const Engine& e = sim.engine();
  const ElementStore& s = e.elements;
  const Box& box = e.config().box;
  std::vector<double> points;
  std::vector<std::uint64_t> id;
  std::vector<std::uint32_t> cell;
  std::vector<std::uint16_t> type;
  std::vector<std::uint8_t> kind, membrane;
  std::vector<std::int8_t> phase;
  std::vector<double> phi, radius, normal, polar, ligand, receptor, complex;
  std::vector<std::uint16_t> density_int, density_ext;
  for (Slot i = 0; i < s.slots(); ++i) {
    if (!s.alive(i)) continue;
    const Vec3 x = box.wrap(s.position[i]);
    points.insert(points.end(), {x.x, x.y, x.z});
    id.push_back(s.id[i]);
    cell.push_back(s.cell[i]);
    type.push_back(s.type[i]);
    kind.push_back(static_cast<std::uint8_t>(s.kind[i]));
    membrane.push_back((s.flags[i] & flag::kMembrane) ? 1 : 0);
    phi.push_back(s.phi[i]);
    radius.push_back(s.radius[i]);
    normal.insert(normal.end(), {s.normal[i].x, s.normal[i].y, s.normal[i].z});
    polar.push_back(s.polar[i]);
    density_int.push_back(s.density_int[i]);
    density_ext.push_back(s.density_ext[i]);
    phase.push_back(e.cells[s.cell[i]].phase);
    const auto& signal = e.cells[s.cell[i]].signal;
    ligand.push_back(signal[0]), receptor.push_back(signal[1]), complex.push_back(signal[2]);
  }
  const std::size_t n = id.size();
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t k = 0; k < n; ++k) connectivity[k] = static_cast<std::int64_t>(k), offsets[k] = static_cast<std::int64_t>(k + 1);

  Appended a;
  a.xml << "      <PointData Scalars=\"cell\">\n";
  a.array("UInt64", "id", id);
  a.array("UInt32", "cell", cell);
  a.array("UInt16", "type", type);
  a.array("UInt8", "kind", kind);
  a.array("Float64", "phi", phi);
  a.array("Float64", "radius", radius);
  // Anatomy fields only where a process computes them.
  if (sim.has_process("membrane")) {
    a.array("UInt8", "membrane", membrane);
    a.array("Float64", "normal", normal, 3);
  }
  if (sim.has_process("polarity")) a.array("Float64", "polar_distance", polar);
  if (sim.has_process("density")) {
    a.array("UInt16", "density_int", density_int);
    a.array("UInt16", "density_ext", density_ext);
  }
  if (sim.has_process("cell_cycle")) a.array("Int8", "phase", phase);
  if (sim.has_process("juxtacrine")) {
    a.array("Float64", "a", ligand);
    a.array("Float64", "f", receptor);
    a.array("Float64", "b", complex);
  }
  a.xml << "      </PointData>\n      <Points>\n";
  a.array("Float64", "Points", points, 3);
  a.xml << "      </Points>\n      <Verts>\n";
  a.array("Int64", "connectivity", connectivity);
  a.array("Int64", "offsets", offsets);
  a.xml << "      </Verts>\n";

  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
      << format_double(e.time()) << "</DataArray>\n"
      << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << a.xml.str() << "    </Piece>\n  </PolyData>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";
  std::string text = out.str();
  text += a.data;
  text += "\n  </AppendedData>\n</VTKFile>\n";
  return text;
}

std::string pvd_collection(const std::vector<std::pair<double, std::string>>& frames) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, file] : frames)
    out << "    <DataSet timestep=\"" << format_double(t) << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  return out.str();
}

}  // namespace sempp::io
