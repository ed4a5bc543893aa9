#pragma once
// Small analytic meshes for mechanics tests.

#include <cmath>

#include "kneesim/geometry/triangle_mesh.h"

namespace kneesim::test {

/// A flat rectangular patch in the plane z = `z`, centred on the z axis: n_x x n_y
/// cells over width_x x width_y, normals +z (or -z if !up). Vertex (i, j) is
/// number j (n_x + 1) + i.
inline TriangleMesh MakeGridPatch(double width_x, double width_y, int n_x, int n_y, double z = 0.0,
                                  bool up = true) {
  TriangleMesh mesh;
  for (int j = 0; j <= n_y; ++j)
    for (int i = 0; i <= n_x; ++i)
      mesh.vertices.emplace_back(-width_x / 2 + width_x * i / n_x, -width_y / 2 + width_y * j / n_y, z);
  for (int j = 0; j < n_y; ++j) {
    for (int i = 0; i < n_x; ++i) {
      const int a = j * (n_x + 1) + i, b = a + 1, c = a + n_x + 1, d = c + 1;
      if (up) {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({a, d, c});
      } else {
        mesh.triangles.push_back({a, d, b});
        mesh.triangles.push_back({a, c, d});
      }
    }
  }
  return mesh;
}

/// A flat square patch: `n` x `n` cells of side `width / n`.
inline TriangleMesh MakeSquarePatch(double width, int n, double z = 0.0, bool up = true) {
  return MakeGridPatch(width, width, n, n, z, up);
}

/// The lower cap of a sphere of radius `radius` centred at the origin: vertices on
/// the sphere above a square grid |x|, |y| <= half_width (n x n cells), outward
/// (downward-facing) normals.
inline TriangleMesh MakeLowerSphereCap(double radius, double half_width, int n) {
  TriangleMesh mesh = MakeSquarePatch(2 * half_width, n, 0.0, /*up=*/false);
  for (Vector3& v : mesh.vertices) v.z() = -std::sqrt(radius * radius - v.x() * v.x() - v.y() * v.y());
  return mesh;
}

/// A bowl: the same cap with its normals facing the sphere's centre (concave side
/// up), lifted so that its lowest point is at the origin.
inline TriangleMesh MakeBowl(double radius, double half_width, int n) {
  TriangleMesh mesh = MakeLowerSphereCap(radius, half_width, n);
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  for (Vector3& v : mesh.vertices) v.z() += radius;
  return mesh;
}

/// The lower part of a cylinder of radius `radius` about the x axis: angles
/// |theta| <= half_angle from the lowest line (y = r sin theta, z = -r cos theta),
/// |x| <= length / 2, n_theta x n_x cells; normals away from the axis (convex, a
/// shaft) or towards it (concave, a cup).
inline TriangleMesh MakeLowerCylinderPatch(double radius, double half_angle, double length, int n_theta, int n_x,
                                           bool towards_axis) {
  // The grid's y becomes the angle; its +z normals become the direction towards the axis.
  TriangleMesh mesh = MakeGridPatch(length, 2 * half_angle, n_x, n_theta, 0.0, towards_axis);
  for (Vector3& v : mesh.vertices) {
    const double theta = v.y();
    v = Vector3(v.x(), radius * std::sin(theta), -radius * std::cos(theta));
  }
  return mesh;
}

}  // namespace kneesim::test
