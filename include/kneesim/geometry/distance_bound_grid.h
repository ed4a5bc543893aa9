#pragma once
// A conservative distance field of a triangle mesh: a lower bound on the distance
// from any point to the surface, in constant time.
//
// Contact culls nodes that are out of every force's reach. A node's exact distance
// costs a closest-point query, and far from the surface the warm-started walk is
// not trustworthy, so each such query goes through the bounding-volume hierarchy
// (about 20 times a local query). Culling needs no exact distance, only a bound:
// the grid stores at each cell centre c a value g(c) <= d(c), the distance from c to
// the surface (capped at the grid's reach), and since d is 1-Lipschitz,
//
//   d(p) >= g(c) - |p - c|
//
// for the cell c that holds p. Beyond the grid, the distance to the mesh's bounding
// box bounds d.

#include <cstdint>
#include <vector>

#include "kneesim/geometry/triangle_mesh.h"

namespace kneesim {

class DistanceBoundGrid {
 public:
  /// Grid over `mesh`'s bounding box grown by the reach (two cells); cells are
  /// 1.25 mm, coarser for meshes so large that the grid would exceed about 2 million
  /// cells. Requires a non-empty mesh. (Contact culls by the bound where it exceeds
  /// 1.1 mm, the cut-off and the boundary fade: the reach, less half a cell's
  /// diagonal, still does; finer or farther-reaching grids cost build time, 0.17 s
  /// for the built-in femoral component at 1 mm and three cells against 0.07 s.)
  explicit DistanceBoundGrid(const TriangleMesh& mesh);

  /// A lower bound on the unsigned distance from `p` to the mesh, m (same frame as
  /// the mesh). At most the reach inside the grid; exact to within a cell's
  /// diagonal there.
  double CalcLowerBound(const Vector3& p) const;

  /// A triangle near `p`: the one closest to the centre of p's cell, or -1 where
  /// no triangle is within the reach of it. A warm start for a point that has none.
  std::int32_t FindNearTriangle(const Vector3& p) const;

  double cell_size() const { return cell_; }  ///< m
  double reach() const { return reach_; }     ///< m: stored bounds are capped here

 private:
  Vector3 box_lo_, box_hi_;  // the mesh's bounding box, m
  Vector3 origin_;           // corner of cell (0, 0, 0), m
  double cell_ = 0.0, reach_ = 0.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> bound_;  // per cell, rounded down, m
  std::vector<std::int32_t> near_triangle_;  // per cell, -1 if none within the reach
};

}  // namespace kneesim
