// The smooth surface's offset from the facets, which contact culling relies on:
// wherever a point's smooth gap is at most a reach, its facet distance is at most
// scale * reach + the offset of the facets near its closest point.

#include "kneesim/geometry/smooth_gap_bound.h"

#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

#include "../mechanics/test_meshes.h"
#include "kneesim/geometry/mesh_proximity.h"

namespace kneesim {
namespace {

// Checks the bound at `count` random points within 3 mm of `mesh`'s box that lie
// outside it with their closest point off the boundary: for the closest triangle
// (radius 0) and for a random triangle within 6 mm of the closest point, with the
// radius a vertex distance that bounds the distance to it. Returns the largest d - scale g seen.
double CheckBound(const TriangleMesh& mesh, int count) {
  const MeshProximity proximity(mesh);
  const SmoothGapBound& bound = proximity.smooth_gap_bound();
  const auto box = mesh.CalcBounds();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> any_triangle(0, int(mesh.triangle_count()) - 1);
  double largest_excess = 0.0;
  int checked = 0;
  for (int k = 0; k < count; ++k) {
    Vector3 p;
    for (int a = 0; a < 3; ++a) p(a) = std::uniform_real_distribution<double>(box[0](a) - 3e-3, box[1](a) + 3e-3)(rng);
    const ClosestPoint cp = proximity.FindClosestPointGlobal(p);
    if (cp.signed_distance <= 0 || proximity.IsBoundaryFeature(cp.triangle, cp.feature)) continue;
    const double d = cp.signed_distance;
    const double reach = std::max(0.0, proximity.CalcSmoothSurface(cp, p, false).gap);
    INFO("point " << p.transpose() << ", facet distance " << d << ", smooth gap " << reach);
    REQUIRE(d <= bound.scale() * reach + bound.CalcOffset(cp.triangle, 0.0));
    // A triangle within 6 mm (by a vertex), where the neighbourhoods matter.
    for (int tries = 0; tries < 200; ++tries) {
      const std::int32_t other = any_triangle(rng);
      double radius = std::numeric_limits<double>::infinity();
      for (int v = 0; v < 3; ++v) radius = std::min(radius, (mesh.vertex(other, v) - cp.p_MQ).norm());
      if (radius > 6e-3) continue;
      REQUIRE(d <= bound.scale() * reach + bound.CalcOffset(other, radius));
      break;
    }
    largest_excess = std::max(largest_excess, d - bound.scale() * reach);
    ++checked;
  }
  CHECK(checked > count / 10);
  return largest_excess;
}

TEST_CASE("Smooth gap bound: no point's facet distance exceeds scale * gap + offset, on coarse convex, concave "
          "and sharply turning meshes",
          "[geometry]") {
  SECTION("a coarse sphere cap: the smooth surface sags below the facets") {
    const TriangleMesh cap = test::MakeLowerSphereCap(0.02, 0.012, 4);
    const double excess = CheckBound(cap, 20000);
    // The sag is real: points at a positive smooth gap lie farther from the facets.
    CHECK(excess > 1e-5);
  }
  SECTION("a coarse bowl: the smooth surface bulges the other way") {
    CheckBound(test::MakeBowl(0.02, 0.012, 4), 20000);
  }
  SECTION("a cylinder turning 0.6 rad between facets: vertex normals lean off the faces") {
    const TriangleMesh shaft = test::MakeLowerCylinderPatch(0.01, 1.2, 0.02, 4, 4, /*towards_axis=*/false);
    const MeshProximity proximity(shaft);
    REQUIRE(proximity.smooth_gap_bound().scale() > 1.01);
    CheckBound(shaft, 20000);
  }
}

TEST_CASE("Smooth gap bound: the offsets are local, so a flat region far from a bend keeps a zero offset, and "
          "beyond 8 mm the mesh's largest holds",
          "[geometry]") {
  // A flat patch, 1 mm cells, bent down beyond x = 12 mm (convex, curvature radius 2.5 mm: the smooth surface lies outside the facets):
  // the offsets differ across it, and the bound must hold for neighbours' radii.
  TriangleMesh mesh = test::MakeSquarePatch(0.04, 40);
  for (Vector3& v : mesh.vertices)
    if (v.x() > 0.012) v.z() = -200.0 * (v.x() - 0.012) * (v.x() - 0.012);
  CheckBound(mesh, 20000);
  const MeshProximity proximity(mesh);
  const SmoothGapBound& bound = proximity.smooth_gap_bound();
  REQUIRE(bound.global_offset() > 1e-6);
  // Triangle 0 lies at (-20, -20) mm, more than 8 mm from the bend.
  for (double radius : {0.0, 2e-3, 4e-3, 8e-3}) CHECK(bound.CalcOffset(0, radius) == 0.0);
  CHECK(bound.CalcOffset(0, 8.1e-3) == bound.global_offset());
}

}  // namespace
}  // namespace kneesim
