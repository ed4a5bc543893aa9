// Closest-point queries and the distance bound that culls contact nodes, against
// brute force over every triangle.

#include "kneesim/geometry/mesh_proximity.h"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "../mechanics/test_meshes.h"
#include "kneesim/implant/parametric_implant.h"

namespace kneesim {
namespace {

double BruteForceDistance(const TriangleMesh& mesh, const Vector3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::int32_t t = 0; t < std::int32_t(mesh.triangle_count()); ++t) {
    const Vector3 q = CalcClosestPointOnTriangle(p, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2)).first;
    best = std::min(best, (p - q).norm());
  }
  return best;
}

// Random points within `margin` of the mesh's bounding box.
std::vector<Vector3> RandomPointsAround(const TriangleMesh& mesh, double margin, int count, unsigned seed) {
  const auto bounds = mesh.CalcBounds();
  std::mt19937 rng(seed);
  std::vector<Vector3> points;
  for (int k = 0; k < count; ++k) {
    Vector3 p;
    for (int a = 0; a < 3; ++a)
      p(a) = std::uniform_real_distribution<double>(bounds[0](a) - margin, bounds[1](a) + margin)(rng);
    points.push_back(p);
  }
  return points;
}

struct NamedMesh {
  const char* name;
  TriangleMesh mesh;
  double concave_radius = 0.0;  // m, 0 if the surface is convex where queried
};

double CalcLongestEdge(const TriangleMesh& mesh) {
  double longest = 0.0;
  for (std::int32_t t = 0; t < std::int32_t(mesh.triangle_count()); ++t)
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (mesh.vertex(t, (k + 1) % 3) - mesh.vertex(t, k)).norm());
  return longest;
}

std::vector<NamedMesh> TestSurfaces() {
  return {{"sphere cap", test::MakeLowerSphereCap(0.02, 0.012, 24)},
          {"plane of large triangles (vertices far from most cells)", test::MakeSquarePatch(0.04, 2)},
          {"bowl", test::MakeBowl(0.03, 0.015, 20), 0.03},
          {"built-in femoral component", GenerateParametricImplant(ParametersForSize(4)).femoral_component.contact_surface_G}};
}

TEST_CASE("Distance bound grid: never above the distance, and within a cell diagonal of it up to the reach",
          "[geometry][proximity]") {
  for (const NamedMesh& surface : TestSurfaces()) {
    INFO(surface.name);
    const DistanceBoundGrid grid(surface.mesh);
    const double diagonal = std::sqrt(3.0) * grid.cell_size();
    for (const Vector3& p : RandomPointsAround(surface.mesh, 2 * grid.reach(), 1500, 7)) {
      const double d = BruteForceDistance(surface.mesh, p);
      const double bound = grid.CalcLowerBound(p);
      REQUIRE(bound <= d + 1e-12);
      REQUIRE(bound >= 0.0);
      // The nearest of the eight surrounding centres is at most half a diagonal
      // away, and it stores its own distance capped at the reach, which is at most
      // half a diagonal below d(p); beyond the grid the box distance is within a
      // cell of the reach.
      REQUIRE(bound >= std::min(d, grid.reach()) - diagonal - 1e-9);
    }
  }
}

TEST_CASE("Closest point from any hint triangle is the global closest point, on concave facets to within their sag",
          "[geometry][proximity]") {
  // The warm start walks from the hint even when it is far (a node that slid along
  // the surface). On convex facets the walk's local minimum is the global one; in
  // front of concave facets neighbouring faces' distances differ by up to the chord
  // sag h^2 / (8 R), and the walk may stop on one of them.
  for (const NamedMesh& surface : TestSurfaces()) {
    INFO(surface.name);
    const MeshProximity proximity(surface.mesh);
    const double h = CalcLongestEdge(surface.mesh);
    const double allowed_excess = surface.concave_radius > 0 ? h * h / (8 * surface.concave_radius) : 1e-12;
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::int32_t> any_triangle(0, std::int32_t(surface.mesh.triangle_count()) - 1);
    for (const Vector3& p : RandomPointsAround(surface.mesh, 0.005, 400, 3)) {
      const double d = BruteForceDistance(surface.mesh, p);
      const ClosestPoint global = proximity.FindClosestPointGlobal(p);
      REQUIRE(std::abs(global.signed_distance) == Approx(d).margin(1e-12));
      for (int k = 0; k < 3; ++k) {
        // No hint (-1: the distance grid supplies one), or any triangle.
        const ClosestPoint local = proximity.FindClosestPoint(p, k == 0 ? -1 : any_triangle(rng));
        REQUIRE(std::abs(local.signed_distance) >= d - 1e-12);
        REQUIRE(std::abs(local.signed_distance) <= d + allowed_excess);
        REQUIRE((local.p_MQ - p).norm() == Approx(std::abs(local.signed_distance)).margin(1e-12));
      }
    }
  }
}

}  // namespace
}  // namespace kneesim
