#include "kneesim/geometry/smooth_gap_bound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "kneesim/common/error.h"

namespace kneesim {
namespace {
// Each triangle holds, for each of these distances (m), the largest offset of the
// triangles within it; beyond the largest, the mesh's largest offset holds.
// Culling asks for four times a node's distance, so nodes within 0.5, 1 and 2 mm
// of the surface get the offsets of their 2, 4 and 8 mm neighbourhoods.
constexpr std::array<double, SmoothGapBound::kRadii> kNeighbourhoods = {2e-3, 4e-3, 8e-3};
constexpr double kFinestCell = 1e-3;  // m: about the articular meshes' edge length (build only)
constexpr double kMaxCells = 2e6;

// The float nearest above `x` (a bound must not round down).
float RoundUp(double x) {
  float f = float(x);
  if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
}  // namespace

SmoothGapBound::SmoothGapBound(const TriangleMesh& mesh, const std::vector<Vector3>& face_normals,
                               const std::vector<Vector3>& vertex_normals, double shape_factor) {
  KNEESIM_DEMAND(mesh.triangle_count() > 0);
  KNEESIM_DEMAND(face_normals.size() == mesh.triangle_count() && vertex_normals.size() == mesh.vertex_count());
  const std::size_t nt = mesh.triangle_count();

  // Per vertex: the smallest N_i . n_f over the faces around it. Faces of zero area
  // are left out: their normal is arbitrary, and no query direction lies in it
  // (their closest points are on edges they share with real faces).
  std::vector<double> vertex_min(mesh.vertex_count(), 1.0);
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(mesh.CalcAreaNormal(int(t)).norm() > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      vertex_min[v] = std::min(vertex_min[v], vertex_normals[v].dot(face_normals[t]));
    }
  }
  std::vector<double> offset(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    double c = 1.0, o = 0.0;
    for (int i = 0; i < 3; ++i) {
      const int vi = mesh.triangles[t][i];
      c = std::min(c, vertex_min[vi]);
      for (int j = 0; j < 3; ++j)
        if (j != i) o = std::max(o, std::abs((mesh.vertex(int(t), j) - mesh.vertices[vi]).dot(vertex_normals[vi])));
    }
    o *= shape_factor;
    const double inverse_c = c > 0 ? 1.0 / c : std::numeric_limits<double>::infinity();
    offset[t] = c > 0 ? o / c : std::numeric_limits<double>::infinity();  // not o * inf, NaN where o = 0
    scale_ = std::max(scale_, inverse_c);
    global_offset_ = std::max(global_offset_, offset[t]);
  }

  // The neighbourhood maxima, through a grid over the mesh's box: each cell takes
  // the largest offset of the triangles whose bounding boxes overlap it. A triangle
  // t' within r of a point p of triangle t has its box within r of p along each
  // axis, so it overlaps a cell within ceil(r / cell) cells of p's along each axis:
  // a box maximum over that many cells (one axis at a time) covers it, and t takes
  // the largest over the cells its own box overlaps.
  const auto bounds = mesh.CalcBounds();
  const Vector3 extent = bounds[1] - bounds[0];
  double cell = kFinestCell;
  auto cell_count = [&](double h) {
    const Vector3 n = (extent / h).array() + 1;
    return n.x() * n.y() * n.z();
  };
  while (cell_count(cell) > kMaxCells) cell *= 1.25;
  const Vector3 origin = bounds[0];
  const int sizes[3] = {int(std::floor(extent.x() / cell)) + 1, int(std::floor(extent.y() / cell)) + 1,
                        int(std::floor(extent.z() / cell)) + 1};
  const std::size_t strides[3] = {1, std::size_t(sizes[0]), std::size_t(sizes[0]) * sizes[1]};
  const std::size_t cells = strides[2] * sizes[2];
  std::vector<std::array<int, 6>> triangle_cells(nt);  // per triangle: its box's cell ranges
  for (std::size_t t = 0; t < nt; ++t) {
    Vector3 lo = mesh.vertex(int(t), 0), hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(mesh.vertex(int(t), k));
      hi = hi.cwiseMax(mesh.vertex(int(t), k));
    }
    for (int axis = 0; axis < 3; ++axis) {
      triangle_cells[t][2 * axis] = std::clamp(int(std::floor((lo(axis) - origin(axis)) / cell)), 0, sizes[axis] - 1);
      triangle_cells[t][2 * axis + 1] = std::clamp(int(std::floor((hi(axis) - origin(axis)) / cell)), 0, sizes[axis] - 1);
    }
  }
  auto for_cells_of = [&](std::size_t t, auto&& visit) {
    const auto& r = triangle_cells[t];
    for (int k = r[4]; k <= r[5]; ++k)
      for (int j = r[2]; j <= r[3]; ++j)
        for (int i = r[0]; i <= r[1]; ++i) visit(k * strides[2] + j * strides[1] + i);
  };
  std::vector<float> base(cells, 0.0f);
  for (std::size_t t = 0; t < nt; ++t) {
    const float value = RoundUp(offset[t]);
    for_cells_of(t, [&](std::size_t c) { base[c] = std::max(base[c], value); });
  }
  neighbourhood_offset_.assign(nt, {});
  std::vector<float> in, out;
  for (int r = 0; r < kRadii; ++r) {
    const int reach_cells = int(std::ceil(kNeighbourhoods[r] / cell));
    in = base;
    for (int axis = 0; axis < 3; ++axis) {
      out.assign(cells, 0.0f);
      for (std::size_t c = 0; c < cells; ++c) {
        const int at = int(c / strides[axis] % std::size_t(sizes[axis]));
        const int from = std::max(0, at - reach_cells), to = std::min(sizes[axis] - 1, at + reach_cells);
        float m = 0.0f;
        for (int q = from; q <= to; ++q) m = std::max(m, in[c + (std::ptrdiff_t(q) - at) * std::ptrdiff_t(strides[axis])]);
        out[c] = m;
      }
      std::swap(in, out);
    }
    for (std::size_t t = 0; t < nt; ++t)
      for_cells_of(t, [&](std::size_t c) { neighbourhood_offset_[t][r] = std::max(neighbourhood_offset_[t][r], in[c]); });
  }
}

double SmoothGapBound::CalcOffset(std::int32_t triangle, double radius) const {
  int r = 0;
  while (r < kRadii && !(radius <= kNeighbourhoods[r])) ++r;
  if (r == kRadii || triangle < 0 || std::size_t(triangle) >= neighbourhood_offset_.size()) return global_offset_;
  return neighbourhood_offset_[triangle][r];
}

}  // namespace kneesim
