#include "kneesim/geometry/triangle_mesh.h"

#include <limits>

namespace kneesim {

Vector3 TriangleMesh::CalcAreaNormal(std::int32_t t) const {
  const Vector3& a = vertex(t, 0);
  return (vertex(t, 1) - a).cross(vertex(t, 2) - a);
}

double TriangleMesh::CalcTriangleArea(std::int32_t t) const {
  return 0.5 * CalcAreaNormal(t).norm();
}

double TriangleMesh::CalcArea() const {
  double area = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t) area += CalcTriangleArea(std::int32_t(t));
  return area;
}

std::vector<double> TriangleMesh::CalcVertexAreas() const {
  std::vector<double> area(vertices.size(), 0.0);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const double third = CalcTriangleArea(std::int32_t(t)) / 3.0;
    for (int k = 0; k < 3; ++k) area[triangles[t][k]] += third;
  }
  return area;
}

double TriangleMesh::CalcVolume() const {
  // V = (1/6) sum_t v0 . (v1 x v2), exact for a closed, consistently oriented mesh.
  double six_volume = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto i = std::int32_t(t);
    six_volume += vertex(i, 0).dot(vertex(i, 1).cross(vertex(i, 2)));
  }
  return six_volume / 6.0;
}

std::array<Vector3, 2> TriangleMesh::CalcBounds() const {
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 hi = -lo;
  for (const Vector3& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

void TriangleMesh::Transform(const RigidTransform& X) {
  for (Vector3& v : vertices) v = X * v;
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const auto offset = std::int32_t(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& tri : other.triangles) {
    triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
  }
}

}  // namespace kneesim
