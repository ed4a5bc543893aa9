#pragma once
// The lowest vertex of a point set on each side of a plane, for any placement of it.

#include <array>
#include <limits>
#include <vector>

#include "kneesim/math/frames.h"

namespace kneesim {

/// Answers, for points X * v of a fixed set v (a mesh's vertices, in the mesh's
/// frame), which is lowest (least z) among those with x < 0 and among the others, as
/// a scan of the points in order finds it (the first of equals). The points are taken
/// in runs of kRunLength near each other, each with a bounding sphere; the runs are
/// visited from the lowest sphere up, and those that cannot hold a lower point than
/// the lowest so far are skipped: a knee's output of the condyles' lowest points
/// scanned all the femoral component's vertices per sample.
class LowestVertexScan {
 public:
  explicit LowestVertexScan(std::vector<Vector3> points);

  struct Lowest {
    double z = std::numeric_limits<double>::infinity();  ///< m, in X's target frame
    double y = 0.0;                                     ///< that point's y, m
  };
  /// [0]: of the points with x < 0; [1]: of the others (z infinite if none).
  std::array<Lowest, 2> Find(const RigidTransform& X) const;

  static constexpr int kRunLength = 32;

 private:
  std::vector<Vector3> points_;             // grouped by place
  std::vector<std::size_t> original_index_;  // each one's index in the points given
  std::vector<Vector3> run_centres_;  // per run: centroid and the radius that bounds it
  std::vector<double> run_radii_;
};

}  // namespace kneesim
