// The VTK XML PolyData writer (include/kneesim/output/vtk_polydata.h), read back by
// a minimal reader of the appended raw block written here from the format's
// definition: each array is a UInt64 byte count followed by its values, at the
// offset its DataArray element declares.

#include "kneesim/output/vtk_polydata.h"

#include <cstring>
#include <map>
#include <regex>

#include <catch2/catch.hpp>

#include "../test_support.h"

namespace kneesim {
namespace {

struct ReadArray {
  std::string type;
  std::vector<unsigned char> bytes;
};

// Every DataArray of a .vtp file by name, its bytes taken from the appended block.
std::map<std::string, ReadArray> ReadArrays(const std::string& file) {
  const std::size_t block = file.find("<AppendedData encoding=\"raw\">");
  REQUIRE(block != std::string::npos);
  const std::size_t start = file.find('_', block) + 1;
  std::map<std::string, ReadArray> arrays;
  const std::regex element(R"re(<DataArray type="(\w+)" Name="([^"]+)"[^>]*offset="(\d+)")re");
  const std::string header = file.substr(0, block);
  for (auto it = std::sregex_iterator(header.begin(), header.end(), element); it != std::sregex_iterator(); ++it) {
    const std::size_t offset = std::stoull((*it)[3]);
    std::uint64_t count = 0;
    std::memcpy(&count, file.data() + start + offset, sizeof count);
    const unsigned char* data = reinterpret_cast<const unsigned char*>(file.data() + start + offset + sizeof count);
    arrays[(*it)[2]] = {(*it)[1], std::vector<unsigned char>(data, data + count)};
  }
  return arrays;
}

template <typename T>
std::vector<T> Values(const ReadArray& a) {
  std::vector<T> v(a.bytes.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), a.bytes.data(), a.bytes.size());
  return v;
}

TEST_CASE("WriteVtkPolyData: points, triangles and arrays read back from the appended block") {
  VtkPolyData data;
  data.points = {Vector3(0, 0, 0), Vector3(10.5, 0, 0), Vector3(0, 20.25, 0), Vector3(0, 0, 30.125)};
  data.triangles = {{0, 1, 2}, {0, 2, 3}};
  data.point_data.push_back({"pressure_MPa", 1, VtkDataArray::Type::kFloat32, {0.0, 1.5, 25.0, 3.25}});
  data.cell_data.push_back({"region", 1, VtkDataArray::Type::kInt32, {0, 1}});
  data.cell_data.push_back({"normal", 3, VtkDataArray::Type::kFloat64, {0, 0, 1, 1, 0, 0}});
  const auto path = test::ProcessTempDir("kneesim-vtp-") / "frame.vtp";
  WriteVtkPolyData(path, data);
  const std::string file = test::ReadFileBytes(path);

  CHECK_THAT(file, Catch::Contains("NumberOfPoints=\"4\"") && Catch::Contains("NumberOfPolys=\"2\""));
  const auto arrays = ReadArrays(file);
  REQUIRE(arrays.count("pressure_MPa"));
  CHECK(Values<float>(arrays.at("pressure_MPa")) == std::vector<float>{0.0f, 1.5f, 25.0f, 3.25f});
  CHECK(arrays.at("region").type == "Int32");
  CHECK(Values<std::int32_t>(arrays.at("region")) == std::vector<std::int32_t>{0, 1});
  CHECK(Values<double>(arrays.at("normal")) == std::vector<double>{0, 0, 1, 1, 0, 0});
  CHECK(Values<std::int32_t>(arrays.at("connectivity")) == std::vector<std::int32_t>{0, 1, 2, 0, 2, 3});
  CHECK(Values<std::int32_t>(arrays.at("offsets")) == std::vector<std::int32_t>{3, 6});
  // The points, as Float32 triples.
  bool found_points = false;
  for (const auto& [name, a] : arrays) {
    if (a.type != "Float32" || a.bytes.size() != 4 * 3 * sizeof(float)) continue;
    const std::vector<float> p = Values<float>(a);
    if (p[3] == 10.5f && p[7] == 20.25f && p[11] == 30.125f) found_points = true;
  }
  CHECK(found_points);
  // Written through a temporary file that is gone afterwards.
  CHECK_FALSE(std::filesystem::exists(path.string() + ".partial"));
}

TEST_CASE("WritePvdCollection: one DataSet per entry, with its time, part and file") {
  const auto path = test::ProcessTempDir("kneesim-vtp-") / "contact.pvd";
  WritePvdCollection(path, {{0.0, 0, "frames/f0.vtp"}, {0.5, 1, "frames/f1.vtp"}}, "knee bend");
  const std::string file = test::ReadFileBytes(path);
  const std::regex dataset(R"re(<DataSet timestep="([^"]+)"[^>]*part="(\d+)"[^>]*file="([^"]+)")re");
  std::vector<std::string> files;
  for (auto it = std::sregex_iterator(file.begin(), file.end(), dataset); it != std::sregex_iterator(); ++it)
    files.push_back((*it)[3]);
  CHECK(files == std::vector<std::string>{"frames/f0.vtp", "frames/f1.vtp"});
  CHECK_THAT(file, Catch::Contains("<!--") && Catch::Contains("knee bend"));
}

}  // namespace
}  // namespace kneesim
