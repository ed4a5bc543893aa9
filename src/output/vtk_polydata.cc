#include "kneesim/output/vtk_polydata.h"

#include <cstring>
#include <sstream>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"

namespace kneesim {
namespace {

const char* TypeName(VtkDataArray::Type type) {
  switch (type) {
    case VtkDataArray::Type::kFloat32: return "Float32";
    case VtkDataArray::Type::kFloat64: return "Float64";
    case VtkDataArray::Type::kUInt8: return "UInt8";
    case VtkDataArray::Type::kInt32: return "Int32";
  }
  return "Float64";
}

// The appended block: every array as a UInt64 byte count followed by its bytes.
class AppendedBlock {
 public:
  // Appends one array and returns its offset (what the DataArray element declares).
  template <class T>
  std::uint64_t Add(const std::vector<T>& values) {
    const std::uint64_t offset = bytes_.size();
    const std::uint64_t length = values.size() * sizeof(T);
    bytes_.append(reinterpret_cast<const char*>(&length), sizeof(length));
    // An empty vector's data() may be null: never hand it to append (memcpy).
    if (length > 0) bytes_.append(reinterpret_cast<const char*>(values.data()), length);
    return offset;
  }
  std::uint64_t Add(const VtkDataArray& a) {
    switch (a.type) {
      case VtkDataArray::Type::kFloat32: return Add(Convert<float>(a.values));
      case VtkDataArray::Type::kFloat64: return Add(a.values);
      case VtkDataArray::Type::kUInt8: return Add(Convert<std::uint8_t>(a.values));
      case VtkDataArray::Type::kInt32: return Add(Convert<std::int32_t>(a.values));
    }
    return 0;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  template <class T>
  static std::vector<T> Convert(const std::vector<double>& values) {
    std::vector<T> out(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) out[i] = T(values[i]);
    return out;
  }
  std::string bytes_;
};

void WriteArrays(std::ostream& xml, AppendedBlock* block, const std::vector<VtkDataArray>& arrays,
                 std::size_t tuples) {
  for (const VtkDataArray& a : arrays) {
    KNEESIM_DEMAND(a.components >= 1 && a.values.size() == tuples * std::size_t(a.components));
    xml << "        <DataArray type=\"" << TypeName(a.type) << "\" Name=\"" << a.name
        << "\" NumberOfComponents=\"" << a.components << "\" format=\"appended\" offset=\"" << block->Add(a)
        << "\"/>\n";
  }
}

}  // namespace

void WriteVtkPolyData(const std::filesystem::path& path, const VtkPolyData& data) {
  const std::size_t n_points = data.points.size(), n_lines = data.lines.size(), n_polys = data.triangles.size();
  AppendedBlock block;
  std::ostringstream xml;
  const std::uint16_t probe = 1;
  const bool little = *reinterpret_cast<const std::uint8_t*>(&probe) == 1;
  xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\""
      << (little ? "LittleEndian" : "BigEndian") << "\" header_type=\"UInt64\">\n  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << n_points << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << n_lines
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << n_polys << "\">\n";
  xml << "      <PointData>\n";
  WriteArrays(xml, &block, data.point_data, n_points);
  xml << "      </PointData>\n      <CellData>\n";
  WriteArrays(xml, &block, data.cell_data, n_lines + n_polys);
  xml << "      </CellData>\n";
  std::vector<float> xyz;
  xyz.reserve(3 * n_points);
  for (const Vector3& p : data.points) xyz.insert(xyz.end(), {float(p.x()), float(p.y()), float(p.z())});
  xml << "      <Points>\n        <DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\" "
         "format=\"appended\" offset=\""
      << block.Add(xyz) << "\"/>\n      </Points>\n";
  // Cells: connectivity and one-past-the-end offsets.
  auto write_cells = [&](const char* element, auto const& cells, int corners) {
    std::vector<std::int32_t> connectivity, offsets;
    for (const auto& cell : cells) {
      for (int k = 0; k < corners; ++k) {
        KNEESIM_DEMAND(cell[k] >= 0 && std::size_t(cell[k]) < n_points);
        connectivity.push_back(cell[k]);
      }
      offsets.push_back(std::int32_t(connectivity.size()));
    }
    xml << "      <" << element << ">\n"
        << "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\""
        << block.Add(connectivity) << "\"/>\n"
        << "        <DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"" << block.Add(offsets)
        << "\"/>\n      </" << element << ">\n";
  };
  write_cells("Lines", data.lines, 2);
  write_cells("Polys", data.triangles, 3);
  xml << "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string file = xml.str();
  file += block.bytes();
  file += "\n  </AppendedData>\n</VTKFile>\n";
  WriteFileAtomically(path, file);
}

void WritePvdCollection(const std::filesystem::path& path, const std::vector<PvdEntry>& entries,
                        const std::string& comment) {
  KNEESIM_DEMAND(comment.find("--") == std::string::npos);
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\"?>\n<!-- " << comment << " -->\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const PvdEntry& e : entries)
    xml << "    <DataSet timestep=\"" << e.time << "\" group=\"\" part=\"" << e.part << "\" file=\"" << e.file
        << "\"/>\n";
  xml << "  </Collection>\n</VTKFile>\n";
  WriteFileAtomically(path, xml.str());
}

}  // namespace kneesim
