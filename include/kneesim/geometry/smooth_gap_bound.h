#pragma once
// How far the smooth surface through a mesh's facets (MeshProximity::
// CalcSmoothSurface) can lie inside the facets: what contact culling needs to skip
// a node on its facet distance alone, which is cheaper to bound than the smooth gap.
//
// At a query point P with closest facet point Q on triangle t, facet distance d and
// unit direction e = (P - Q) / d, the smooth gap is
//
//   g = n . (P - S) = d (n . e) + n . (Q - S),
//
// n the unit interpolation of t's vertex normals N_i at Q, S = Q - s sum_i b_i h_i N_i
// (Phong shape factor s, h_i = (Q - v_i) . N_i). Over t:
//   - n . e >= c_t = min over t's vertices i and the faces f around vertex i of
//     N_i . n_f: e lies in the cone of the face normals at Q's feature, the minimum of
//     a dot product over that cone is at one of its corners, and |sum b_i N_i| <= 1;
//   - |n . (Q - S)| <= o_t = s max_ij |(v_j - v_i) . N_i| (h_i is linear in Q).
// So g >= c_t d - o_t, and a point with g <= reach (reach >= 0) has
//
//   d <= (reach + o_t) / c_t <= scale reach + offset_t,   offset_t = o_t / c_t,
//
// scale the largest 1 / c_t of the mesh. A culled node is farther than that. Each
// triangle keeps the largest offset of the triangles near it, so that the bound is
// tight where the facets are fine and only rims pay for their coarse or sharply
// turning facets. A mesh with c_t <= 0 somewhere (vertex normals
// more than 90 deg off an adjacent face) gets an infinite scale: nothing is culled.

#include <array>
#include <cstdint>
#include <vector>

#include "kneesim/geometry/triangle_mesh.h"

namespace kneesim {

class SmoothGapBound {
 public:
  static constexpr int kRadii = 3;  ///< neighbourhood sizes a triangle keeps an offset for

  /// `face_normals` and `vertex_normals` (unit) of `mesh`, as the smooth surface
  /// uses them; `shape_factor` the Phong shape factor s.
  SmoothGapBound(const TriangleMesh& mesh, const std::vector<Vector3>& face_normals,
                 const std::vector<Vector3>& vertex_normals, double shape_factor);

  /// The largest 1 / c_t of the mesh (>= 1).
  double scale() const { return scale_; }
  /// The largest offset_t of the mesh, m: valid for any point.
  double global_offset() const { return global_offset_; }
  /// An upper bound on the largest offset_t of the triangles within `radius` (m) of
  /// `triangle` (the mesh's largest where `radius` exceeds 8 mm): valid for a point
  /// whose closest facet point lies within `radius` of `triangle`.
  double CalcOffset(std::int32_t triangle, double radius) const;

 private:
  double scale_ = 1.0, global_offset_ = 0.0;
  // Per triangle, per neighbourhood size: the largest offset of the triangles
  // within that distance of it, m, rounded up.
  std::vector<std::array<float, kRadii>> neighbourhood_offset_;
};

}  // namespace kneesim
