#include "mpsdem/io/vtk_writer.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>

#include "mpsdem/io/atomic_file.hpp"

namespace mpsdem {

namespace {

struct Appended {
  std::string xml;    // DataArray elements
  std::string bytes;  // the appended block
  template <class T>
  void add(const std::string& name, const char* vtk_type, int components, const std::vector<T>& data) {
    xml += fmt::format(
        R"(        <DataArray type="{}" Name="{}" NumberOfComponents="{}" format="appended" offset="{}"/>)"
        "\n",
        vtk_type, name, components, bytes.size());
    const std::uint64_t n = data.size() * sizeof(T);
    bytes.append(reinterpret_cast<const char*>(&n), sizeof(n));
    bytes.append(reinterpret_cast<const char*>(data.data()), n);
  }
};

template <int D>
std::vector<float> as_xyz(const std::vector<Vec<D>>& v) {
  std::vector<float> out(3 * v.size(), 0.0f);
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int d = 0; d < D; ++d) out[3 * i + d] = static_cast<float>(v[i][d]);
  }
  return out;
}

}  // namespace

template <int D>
void write_vtp(const std::filesystem::path& path, const ParticleSet<D>& ps, double n0, double time) {
  const std::size_t n = ps.size();
  std::vector<float> pressure(n), density(n);
  std::vector<std::uint8_t> kind(n);
  std::vector<std::int32_t> body(ps.body.begin(), ps.body.end());
  for (std::size_t i = 0; i < n; ++i) {
    pressure[i] = static_cast<float>(ps.p[i]);
    density[i] = static_cast<float>(ps.n[i] / n0);
    kind[i] = static_cast<std::uint8_t>(ps.kind[i]);
  }
  // Appended offsets are global: build all arrays in one block, in a fixed order.
  Appended all;
  all.add("velocity", "Float32", 3, as_xyz<D>(ps.v));
  all.add("pressure", "Float32", 1, pressure);
  all.add("density_ratio", "Float32", 1, density);
  all.add("kind", "UInt8", 1, kind);
  all.add("free_surface", "UInt8", 1, ps.surface);
  all.add("body", "Int32", 1, body);
  all.add("dem", "UInt8", 1, ps.dem);
  all.add("normal", "Float32", 3, as_xyz<D>(ps.normal));
  all.add("id", "UInt32", 1, ps.id);  // particles are reordered during a run: the id follows one
  all.add("put_back", "UInt32", 1, ps.put_back);
  const std::string point_arrays = all.xml;
  all.xml.clear();
  all.add("Points", "Float32", 3, as_xyz<D>(ps.x));
  const std::string points_xml = all.xml;
  all.xml.clear();
  std::vector<std::int32_t> conn(n), offs(n);
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int32_t>(i);
    offs[i] = static_cast<std::int32_t>(i + 1);
  }
  all.add("connectivity", "Int32", 1, conn);
  all.add("offsets", "Int32", 1, offs);
  const std::string verts_xml = all.xml;

  std::string out;
  out += R"(<?xml version="1.0"?>)"
         "\n"
         R"(<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">)"
         "\n  <PolyData>\n";
  out += fmt::format("    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" "
                     "NumberOfTuples=\"1\" format=\"ascii\">{:.9g}</DataArray>\n    </FieldData>\n",
                     time);
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n",
      n, n);
  out += "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n" + point_arrays + "      </PointData>\n";
  out += "      <Points>\n" + points_xml + "      </Points>\n";
  out += "      <Verts>\n" + verts_xml + "      </Verts>\n";
  out += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n_";
  out += all.bytes;
  out += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

void PvdSeries::add(double time, const std::string& relative_file) {
  entries_.emplace_back(time, relative_file);
}

void PvdSeries::write() const {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : entries_) {
    out += fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path_, out);
}

template void write_vtp<2>(const std::filesystem::path&, const ParticleSet<2>&, double, double);
template void write_vtp<3>(const std::filesystem::path&, const ParticleSet<3>&, double, double);

}  // namespace mpsdem
