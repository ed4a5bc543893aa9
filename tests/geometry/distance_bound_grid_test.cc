// The distance-bound grid (include/kneesim/geometry/distance_bound_grid.h) against
// brute-force distances: a lower bound everywhere, tight to a cell's diagonal near
// the surface, and a near triangle that is within a diagonal of the nearest.

#include "kneesim/geometry/distance_bound_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "kneesim/geometry/triangle_closest_point.h"
#include "mesh_test_support.h"

namespace kneesim {
namespace {

double DistanceToTriangle(const TriangleMesh& mesh, std::int32_t t, const Vector3& p) {
  return (CalcClosestPointOnTriangle(p, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2)).first - p).norm();
}

double ExactDistance(const TriangleMesh& mesh, const Vector3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::int32_t t = 0; t < std::int32_t(mesh.triangle_count()); ++t) d = std::min(d, DistanceToTriangle(mesh, t, p));
  return d;
}

// Points in the mesh's box grown by `margin_m`, from a fixed seed.
std::vector<Vector3> SamplePoints(const TriangleMesh& mesh, double margin_m, int count) {
  const auto bounds = mesh.CalcBounds();
  std::mt19937 random(20261220);
  std::vector<Vector3> points;
  for (int i = 0; i < count; ++i) {
    Vector3 p;
    for (int a = 0; a < 3; ++a)
      p(a) = std::uniform_real_distribution<double>(bounds[0](a) - margin_m, bounds[1](a) + margin_m)(random);
    points.push_back(p);
  }
  return points;
}

TEST_CASE("DistanceBoundGrid: a lower bound on the distance, within a cell's diagonal near the surface") {
  for (const TriangleMesh& mesh : {test::MakeCube(0.02), test::MakeTetrahedron(0.015)}) {
    const DistanceBoundGrid grid(mesh);
    const double diagonal = std::sqrt(3.0) * grid.cell_size();
    int near_points = 0;
    for (const Vector3& p : SamplePoints(mesh, 0.003, 4000)) {
      const double d = ExactDistance(mesh, p);
      const double bound = grid.CalcLowerBound(p);
      REQUIRE(bound <= d + 1e-9);
      REQUIRE(bound >= 0.0);
      // Where the nearest cell centre's distance is below the reach, its bound is
      // exact, and p is at most half a diagonal from that centre.
      if (d < grid.reach() - diagonal / 2) {
        ++near_points;
        REQUIRE(bound >= d - diagonal - 1e-6);
      }
    }
    CHECK(near_points > 200);  // the tight branch is exercised
  }
}

TEST_CASE("DistanceBoundGrid::FindNearTriangle: near the surface, within a diagonal of the nearest") {
  const TriangleMesh mesh = test::MakeTetrahedron(0.015);
  const DistanceBoundGrid grid(mesh);
  const double diagonal = std::sqrt(3.0) * grid.cell_size();
  for (const Vector3& p : SamplePoints(mesh, 0.003, 2000)) {
    const double d = ExactDistance(mesh, p);
    if (d >= grid.reach() - diagonal) continue;
    const std::int32_t t = grid.FindNearTriangle(p);
    REQUIRE(t >= 0);
    // d(p, T) <= |p - c| + d(c, T) = |p - c| + d(c) <= d(p) + 2 |p - c|.
    REQUIRE(DistanceToTriangle(mesh, t, p) <= d + diagonal + 1e-6);
  }
  // Far outside the grid there is no near triangle, and the bound is the box's.
  const Vector3 far(0.2, 0.0, 0.0);
  CHECK(grid.FindNearTriangle(far) == -1);
  CHECK(grid.CalcLowerBound(far) == Approx(0.2 - 0.015));
}

}  // namespace
}  // namespace kneesim
