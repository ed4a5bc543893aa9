#include "kneesim/geometry/lowest_vertex_scan.h"

#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

#include "kneesim/math/rotation.h"

namespace kneesim {

TEST_CASE("The lowest point on each side found by skipping runs is the one a full scan in order finds",
          "[geometry]") {
  // A curved sheet (as a condylar surface), points in a shuffled order so that runs
  // are spread out, with duplicates (equal heights: the first in order must win).
  std::mt19937 random(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3> points;
  for (int i = 0; i < 3000; ++i) {
    const double x = 0.04 * u(random), y = 0.03 * u(random);
    points.emplace_back(x, y, 0.02 * (x * x + y * y) / 0.001 + 0.002 * u(random));
  }
  std::shuffle(points.begin(), points.end() - 1000, random);  // the last third stays coherent
  for (int i = 0; i < 200; ++i) points.push_back(points[std::size_t(random() % points.size())]);
  const LowestVertexScan scan(points);
  for (int pose = 0; pose < 200; ++pose) {
    INFO("pose " << pose);
    const RigidTransform X =
        MakeRigidTransform(ExpSO3(Vector3(1.5 * u(random), 0.3 * u(random), 0.3 * u(random))),
                           Vector3(0.01 * u(random), 0.01 * u(random), 0.01 * u(random)));
    LowestVertexScan::Lowest expected[2];
    for (const Vector3& v : points) {
      const Vector3 p = X.linear() * v + X.translation();
      LowestVertexScan::Lowest& side = expected[p.x() < 0 ? 0 : 1];
      if (p.z() < side.z) side = {p.z(), p.y()};
    }
    const auto found = scan.Find(X);
    for (int side = 0; side < 2; ++side) {
      CHECK(found[side].z == expected[side].z);
      CHECK(found[side].y == expected[side].y);
    }
  }
}

}  // namespace kneesim
