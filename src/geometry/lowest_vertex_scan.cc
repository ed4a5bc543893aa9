#include "kneesim/geometry/lowest_vertex_scan.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace kneesim {

LowestVertexScan::LowestVertexScan(std::vector<Vector3> points) {
  // Runs of points near each other: the points sorted by a grid cell of kCell, each
  // keeping its index for the order among equals.
  constexpr double kCell = 4e-3;  // m
  std::vector<std::pair<std::array<long, 3>, std::size_t>> keyed;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vector3& p = points[i];
    keyed.push_back({{long(std::floor(p.x() / kCell)), long(std::floor(p.y() / kCell)), long(std::floor(p.z() / kCell))}, i});
  }
  std::sort(keyed.begin(), keyed.end());
  for (const auto& [key, i] : keyed) {
    points_.push_back(points[i]);
    original_index_.push_back(i);
  }
  for (std::size_t begin = 0; begin < points_.size(); begin += kRunLength) {
    const std::size_t end = std::min(points_.size(), begin + kRunLength);
    Vector3 centre = Vector3::Zero();
    for (std::size_t i = begin; i < end; ++i) centre += points_[i];
    centre /= double(end - begin);
    double radius = 0.0;
    for (std::size_t i = begin; i < end; ++i) radius = std::max(radius, (points_[i] - centre).norm());
    run_centres_.push_back(centre);
    run_radii_.push_back(radius * (1 + 1e-12) + 1e-15);  // rounded up: it must bound
  }
}

std::array<LowestVertexScan::Lowest, 2> LowestVertexScan::Find(const RigidTransform& X) const {
  // The runs in the order of the least height their points can have, so that the
  // lowest points are met early and bound the rest; among equal heights the first
  // point in order wins, as in a scan in order.
  const std::size_t runs = run_centres_.size();
  std::vector<Vector3> centres(runs);
  std::vector<std::size_t> order(runs);
  for (std::size_t run = 0; run < runs; ++run) {
    centres[run] = X * run_centres_[run];
    order[run] = run;
  }
  auto floor_of = [&](std::size_t run) { return centres[run].z() - run_radii_[run]; };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return floor_of(a) < floor_of(b); });

  std::array<Lowest, 2> lowest;
  std::size_t lowest_index[2] = {points_.size(), points_.size()};  // original indices
  const Matrix3& R = X.linear();
  for (std::size_t run : order) {
    // A point of the run lies within the radius of the centre's image: it can only
    // replace a side's lowest if the floor is not above it, and only on the sides the
    // run's x range reaches. Later runs' floors are no lower.
    const Vector3& c = centres[run];
    const double r = run_radii_[run], floor = floor_of(run);
    if (floor > lowest[0].z && floor > lowest[1].z) break;
    const bool may_lower = (c.x() - r < 0 && floor <= lowest[0].z) || (!(c.x() + r < 0) && floor <= lowest[1].z);
    if (!may_lower) continue;
    const std::size_t end = std::min(points_.size(), (run + 1) * std::size_t(kRunLength));
    for (std::size_t i = run * kRunLength; i < end; ++i) {
      const Vector3 p = R * points_[i] + X.translation();
      const int side = p.x() < 0 ? 0 : 1;
      if (p.z() < lowest[side].z || (p.z() == lowest[side].z && original_index_[i] < lowest_index[side])) {
        lowest[side] = {p.z(), p.y()};
        lowest_index[side] = original_index_[i];
      }
    }
  }
  return lowest;
}

}  // namespace kneesim
