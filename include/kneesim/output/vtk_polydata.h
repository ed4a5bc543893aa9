#pragma once
// VTK XML PolyData files (.vtp) and ParaView collections (.pvd).
//
// The .vtp files are the "VTK XML" format (VTK File Formats, kitware.com), with the
// arrays in one appended raw binary block (header_type UInt64, little-endian on this
// machine and declared as such), in single precision where the caller does not ask
// for more: a quarter of the size of the ASCII format. The caller chooses the units of points and arrays; kneesim writes
// millimetres and puts the unit in every array's name.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "kneesim/math/frames.h"

namespace kneesim {

/// One named array of point or cell data: `components` values per point or cell.
struct VtkDataArray {
  enum class Type { kFloat32, kFloat64, kUInt8, kInt32 };
  std::string name;
  int components = 1;
  Type type = Type::kFloat32;
  std::vector<double> values;  ///< size = components * tuples (converted on writing)
};

struct VtkPolyData {
  std::vector<Vector3> points;  ///< written as Float32 (7 digits: 0.1 um at 100 mm)
  std::vector<std::array<std::int32_t, 3>> triangles;
  std::vector<std::array<std::int32_t, 2>> lines;
  std::vector<VtkDataArray> point_data;  ///< one tuple per point
  /// One tuple per cell; VTK orders a PolyData's cells lines first, then polygons.
  std::vector<VtkDataArray> cell_data;
};

/// Writes `data` to `path` (a temporary file, then a rename: a killed process leaves
/// no half-written frame). Throws InputError naming the file if it cannot be
/// written; KNEESIM_DEMANDs that the arrays have the right lengths.
void WriteVtkPolyData(const std::filesystem::path& path, const VtkPolyData& data);

/// One dataset of a ParaView collection: a file (relative to the .pvd) at a time,
/// as part `part` of a multiblock.
struct PvdEntry {
  double time = 0.0;
  int part = 0;
  std::string file;
};

/// Writes a ParaView data collection (.pvd) that ties files into a time series,
/// atomically. `comment` goes into an XML comment at the top (no "--").
void WritePvdCollection(const std::filesystem::path& path, const std::vector<PvdEntry>& entries,
                        const std::string& comment);

}  // namespace kneesim
