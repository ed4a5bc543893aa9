#pragma once
// An indexed triangle mesh: the one surface representation of kneesim.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kneesim/math/frames.h"

namespace kneesim {

/// Index of a vertex in TriangleMesh::vertices.
struct VertexIndex {
  std::int32_t value = -1;
  friend bool operator==(VertexIndex a, VertexIndex b) { return a.value == b.value; }
};

/// Index of a triangle in TriangleMesh::triangles.
struct TriangleIndex {
  std::int32_t value = -1;
  friend bool operator==(TriangleIndex a, TriangleIndex b) { return a.value == b.value; }
};

/// A triangle mesh. Vertex positions are in metres, in the frame the owner names
/// (a mesh carries no frame of its own). Triangles list vertex indices counter-
/// clockwise seen from outside, so (v1 - v0) x (v2 - v0) points outward.
struct TriangleMesh {
  std::vector<Vector3> vertices;                      ///< positions, m
  std::vector<std::array<std::int32_t, 3>> triangles;  ///< vertex indices per triangle

  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t triangle_count() const { return triangles.size(); }

  const Vector3& vertex(std::int32_t triangle, int corner) const {
    return vertices[triangles[triangle][corner]];
  }
  /// Unnormalised normal (v1 - v0) x (v2 - v0); its norm is twice the area, m^2.
  Vector3 CalcAreaNormal(std::int32_t triangle) const;
  /// Area of one triangle, m^2.
  double CalcTriangleArea(std::int32_t triangle) const;
  /// Total area, m^2.
  double CalcArea() const;
  /// Lumped area of each vertex, a third of the area of each adjacent triangle, m^2
  /// (they sum to CalcArea()).
  std::vector<double> CalcVertexAreas() const;
  /// Enclosed volume, m^3, by the divergence theorem; meaningful for closed meshes.
  double CalcVolume() const;
  /// Axis-aligned bounds: {min corner, max corner}, m.
  std::array<Vector3, 2> CalcBounds() const;
  /// Applies X to every vertex (p_A = X_AB * p_B).
  void Transform(const RigidTransform& X);
  /// Appends another mesh (its indices are shifted).
  void Append(const TriangleMesh& other);
};

}  // namespace kneesim
