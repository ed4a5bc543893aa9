#include "kneesim/geometry/distance_bound_grid.h"

#include <algorithm>
#include <cmath>

#include "kneesim/common/error.h"
#include "kneesim/geometry/triangle_closest_point.h"

namespace kneesim {
namespace {
constexpr double kFinestCell = 1.25e-3;  // m: about the articular meshes' edge length
constexpr double kMaxCells = 2e6;
constexpr int kReachCells = 2;

// The float nearest below `d` (a bound must not round up).
float RoundDown(double d) {
  float f = float(d);
  if (double(f) > d) f = std::nextafter(f, 0.0f);
  return f;
}
}  // namespace

DistanceBoundGrid::DistanceBoundGrid(const TriangleMesh& mesh) {
  KNEESIM_DEMAND(mesh.triangle_count() > 0);
  const auto bounds = mesh.CalcBounds();
  box_lo_ = bounds[0];
  box_hi_ = bounds[1];
  // Cell size: the finest that keeps the grown box within kMaxCells.
  const Vector3 extent = box_hi_ - box_lo_;
  KNEESIM_DEMAND(extent.allFinite());  // mesh readers refuse non-finite vertices
  auto cell_count = [&](double h) {
    const Vector3 n = (extent / h).array() + 2 * kReachCells + 1;
    return n.x() * n.y() * n.z();
  };
  cell_ = kFinestCell;
  while (cell_count(cell_) > kMaxCells) cell_ *= 1.25;
  reach_ = kReachCells * cell_;
  origin_ = box_lo_ - Vector3::Constant(reach_);
  nx_ = int(std::ceil((extent.x() + 2 * reach_) / cell_)) + 1;
  ny_ = int(std::ceil((extent.y() + 2 * reach_) / cell_)) + 1;
  nz_ = int(std::ceil((extent.z() + 2 * reach_) / cell_)) + 1;
  bound_.assign(std::size_t(nx_) * ny_ * nz_, RoundDown(reach_));
  near_triangle_.assign(bound_.size(), -1);

  // First each cell takes the distance to its nearest vertex within the reach: not
  // yet a bound (d <= it), but a close one that lets the triangle pass below skip
  // nearly every triangle. Then each triangle lowers the cells whose centres lie
  // within the reach of its bounding sphere, skipping those the sphere shows it
  // cannot lower. A cell ends at the smaller of the two, which is at most d: the
  // nearest triangle was either evaluated or skipped for being no nearer than the
  // cell's value at the time. A cell that no triangle's ball reaches keeps the
  // reach, which d exceeds.
  auto centre_index = [&](double x_m, double origin_m) { return (x_m - origin_m) / cell_ - 0.5; };
  auto for_cells_in_ball = [&](const Vector3& centre_m, double radius_m, auto&& visit) {
    const int k0 = std::max(0, int(std::ceil(centre_index(centre_m.z() - radius_m, origin_.z()))));
    const int k1 = std::min(nz_ - 1, int(std::floor(centre_index(centre_m.z() + radius_m, origin_.z()))));
    for (int k = k0; k <= k1; ++k) {
      const double dz = origin_.z() + cell_ * (k + 0.5) - centre_m.z();
      const double ry = std::sqrt(std::max(0.0, radius_m * radius_m - dz * dz));
      const int j0 = std::max(0, int(std::ceil(centre_index(centre_m.y() - ry, origin_.y()))));
      const int j1 = std::min(ny_ - 1, int(std::floor(centre_index(centre_m.y() + ry, origin_.y()))));
      for (int j = j0; j <= j1; ++j) {
        const double dy = origin_.y() + cell_ * (j + 0.5) - centre_m.y();
        const double rx = std::sqrt(std::max(0.0, radius_m * radius_m - dz * dz - dy * dy));
        const int i0 = std::max(0, int(std::ceil(centre_index(centre_m.x() - rx, origin_.x()))));
        const int i1 = std::min(nx_ - 1, int(std::floor(centre_index(centre_m.x() + rx, origin_.x()))));
        const std::size_t row = (std::size_t(k) * ny_ + j) * nx_;
        for (int i = i0; i <= i1; ++i)
          visit(origin_ + cell_ * Vector3(i + 0.5, j + 0.5, k + 0.5), bound_[row + i], near_triangle_[row + i]);
      }
    }
  };
  std::vector<std::int32_t> vertex_triangle(mesh.vertex_count(), -1);  // any triangle at each vertex
  for (std::int32_t t = 0; t < std::int32_t(mesh.triangle_count()); ++t)
    for (std::int32_t v : mesh.triangles[t])
      if (vertex_triangle[v] < 0) vertex_triangle[v] = t;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (vertex_triangle[v] < 0) continue;  // on no triangle: not part of the surface
    const Vector3& p_v = mesh.vertices[v];
    for_cells_in_ball(p_v, reach_, [&](const Vector3& centre, float& g, std::int32_t& near) {
      const float d = float((centre - p_v).norm());
      if (d < g) g = d, near = vertex_triangle[v];
    });
  }
  for (std::int32_t t = 0; t < std::int32_t(mesh.triangle_count()); ++t) {
    const Vector3 &a = mesh.vertex(t, 0), &b = mesh.vertex(t, 1), &c = mesh.vertex(t, 2);
    const Vector3 sphere_centre = (a + b + c) / 3;
    const double sphere_radius =
        std::max({(a - sphere_centre).norm(), (b - sphere_centre).norm(), (c - sphere_centre).norm()});
    for_cells_in_ball(sphere_centre, sphere_radius + reach_, [&](const Vector3& centre, float& g, std::int32_t& near) {
      const double lowest = double(g) + sphere_radius;
      if ((centre - sphere_centre).squaredNorm() >= lowest * lowest) return;
      const float d = RoundDown((CalcClosestPointOnTriangle(centre, a, b, c).first - centre).norm());
      if (d < g || (d == g && near < 0)) g = d, near = t;
    });
  }
}

double DistanceBoundGrid::CalcLowerBound(const Vector3& p) const {
  if (!p.allFinite()) return 0.0;
  // Every cell centre bounds d(p); the best of the eight around p is within about
  // half a cell of d wherever d is below the reach.
  const Vector3 cell_index = (p - origin_) / cell_ - Vector3::Constant(0.5);
  if (!(cell_index.minCoeff() >= 0 && cell_index.x() < nx_ - 1 && cell_index.y() < ny_ - 1 &&
        cell_index.z() < nz_ - 1)) {
    // Outside the grid's centres: the distance to the mesh's box.
    return ((p - 0.5 * (box_lo_ + box_hi_)).cwiseAbs() - 0.5 * (box_hi_ - box_lo_)).cwiseMax(0.0).norm();
  }
  const int i = int(cell_index.x()), j = int(cell_index.y()), k = int(cell_index.z());
  double best = 0.0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const Vector3 centre = origin_ + cell_ * Vector3(i + di + 0.5, j + dj + 0.5, k + dk + 0.5);
        const double g = bound_[(std::size_t(k + dk) * ny_ + j + dj) * nx_ + i + di];
        best = std::max(best, g - (p - centre).norm());
      }
  return best;
}

std::int32_t DistanceBoundGrid::FindNearTriangle(const Vector3& p) const {
  if (!p.allFinite()) return -1;
  const Vector3 cell_index = (p - origin_) / cell_;
  if (!(cell_index.minCoeff() >= 0 && cell_index.x() < nx_ && cell_index.y() < ny_ && cell_index.z() < nz_))
    return -1;
  return near_triangle_[(std::size_t(cell_index.z()) * ny_ + std::size_t(cell_index.y())) * nx_ +
                        std::size_t(cell_index.x())];
}

}  // namespace kneesim
