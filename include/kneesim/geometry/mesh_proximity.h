#pragma once
// Closest-point queries against a rigid triangle mesh, with warm starts.
//
// The mesh is a surface in its own body frame (open patch or closed). A query
// returns the closest point, the feature it lies on (face interior, edge or vertex),
// the unsigned distance, and the sign from angle-weighted pseudonormals (Baerentzen &
// Aanaes 2005): positive outside (on the side the outward normals point to).
//
// Queries are local first: starting from a hint triangle (the answer of the last
// query for the same node) the search walks to neighbouring triangles while that
// brings the point closer; it falls back to a global query through CGAL's AABB tree
// when there is no hint, the walk does not settle, or it ends
// farther from the surface than a local answer is trusted (the global query then
// starts from the walk's distance as its bound). Between consecutive configurations
// of a quasi-static solve nodes move by a fraction of a triangle, so the walk usually
// ends on the hint (see bench/). Far from the surface, where callers only need to
// know that a point is out of reach, CalcDistanceLowerBound answers in constant time.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "kneesim/geometry/distance_bound_grid.h"
#include "kneesim/geometry/smooth_gap_bound.h"
#include "kneesim/geometry/triangle_closest_point.h"
#include "kneesim/geometry/triangle_mesh.h"

namespace kneesim {

/// Result of a closest-point query, in the mesh's frame (M).
struct ClosestPoint {
  std::int32_t triangle = -1;
  TriangleFeature feature = TriangleFeature::kFace;
  Vector3 p_MQ = Vector3::Zero();  ///< closest point Q, m
  /// Signed distance, m: positive outside the surface, negative behind it.
  double signed_distance = 0.0;
  /// Unit outward normal at Q: the face normal on a face, otherwise the unit
  /// direction from Q to the query point, oriented outward by the pseudonormal.
  Vector3 n_M = Vector3::UnitZ();
};

/// Query counters, for benchmarks.
struct ProximityCounters {
  std::int64_t local_queries = 0;
  std::int64_t walk_steps = 0;
  std::int64_t global_queries = 0;
};

/// An immutable proximity structure over one mesh (the model side). Thread-safe
/// for concurrent queries; counters are per caller.
class MeshProximity {
 public:
  /// `mesh_M` in its body frame M. Requires a non-empty mesh.
  explicit MeshProximity(TriangleMesh mesh_M);
  ~MeshProximity();
  MeshProximity(const MeshProximity&) = delete;
  MeshProximity& operator=(const MeshProximity&) = delete;

  const TriangleMesh& mesh() const { return mesh_; }

  /// Closest point to `p_MP` (m, frame M). `hint_triangle` < 0 means no hint: the
  /// distance grid's triangle nearest to the point's cell is taken instead.
  ClosestPoint FindClosestPoint(const Vector3& p_MP, std::int32_t hint_triangle,
                                ProximityCounters* counters = nullptr) const;

  /// The smooth surface near a closest point Q, for contact.
  ///
  /// A faceted mesh of a curved surface lies inside it by the chord sag, h^2 / (8 R)
  /// for edges h on radius R (8 um for 1 mm edges on 16 mm): as congruent faceted
  /// surfaces slide over each other, gaps measured to the facets ripple by that much,
  /// comparable with the penetrations that carry the load, and the contact forces
  /// ripple with them. Contact therefore measures gaps to the Phong tessellation of
  /// the mesh (Boubekeur & Alexa 2008) with shape factor 1/2,
  ///
  ///   S(Q) = Q + (1/2) sum_i b_i (pi_i(Q) - Q),  pi_i(Q) = Q - ((Q - v_i) . N_i) N_i,
  ///
  /// (b_i: Q's barycentric coordinates, v_i, N_i: the triangle's vertices and
  /// angle-weighted vertex normals), which reproduces a sphere or cylinder through
  /// the vertices to second order in h / R and is continuous over edges (an edge's
  /// points depend only on its two vertices). The normal n is the unit interpolation
  /// of the N_i, continuous over the surface, so that a node sliding over an edge
  /// meets no kink in the force's direction. The gap is g = n . (P - S).
  struct SmoothSurfacePoint {
    double gap = 0.0;                    ///< g, m
    Vector3 n = Vector3::UnitZ();        ///< unit smooth normal, M
    Matrix3 dn_dp = Matrix3::Zero();     ///< dn/dP, 1/m
    Vector3 dgap_dp = Vector3::UnitZ();  ///< dg/dP, dimensionless
    Vector3 p_MS = Vector3::Zero();      ///< S, m
    Matrix3 dS_dp = Matrix3::Zero();     ///< dS/dP, dimensionless
    /// How the point was interpolated, for AddSmoothSurfaceDerivatives: dbary/dQ
    /// (rows u, w), Q's barycentric coordinates b_i, each vertex's height h_i of Q
    /// along its normal, and |sum b_i N_i|.
    Eigen::Matrix<double, 2, 3> duv_dQ;
    double b[3] = {0, 0, 0}, h[3] = {0, 0, 0};
    double m_norm = 1.0;
  };
  /// Evaluates the smooth surface at the closest point `closest` of the query point
  /// `p_MP` (Q moves with P along the face, along the edge, or not at all at a vertex).
  SmoothSurfacePoint CalcSmoothSurface(const ClosestPoint& closest, const Vector3& p_MP,
                                       bool with_derivatives) const;
  /// Adds the derivatives to `point`, which CalcSmoothSurface(closest, p_MP, false)
  /// returned: as that with derivatives, without interpolating the point again.
  void AddSmoothSurfaceDerivatives(const ClosestPoint& closest, const Vector3& p_MP,
                                   SmoothSurfacePoint* point) const;

  /// True if `feature` of `triangle` lies on the boundary of an open patch (a
  /// boundary edge, or a vertex on one). A closest point there means the query
  /// point lies beyond the patch, not in front of or behind it.
  bool IsBoundaryFeature(std::int32_t triangle, TriangleFeature feature) const;

  /// A lower bound on the unsigned distance from `p_MP` to the surface, m, in
  /// constant time (DistanceBoundGrid): for culling, where no exact distance is needed.
  double CalcDistanceLowerBound(const Vector3& p_MP) const { return distance_bound_.CalcLowerBound(p_MP); }
  /// An upper bound on the unsigned distance from `p_MP` to the surface, m: the
  /// distance to one triangle near it (the distance grid's), which goes to
  /// `triangle`; infinity (and -1) where the grid has none.
  double CalcDistanceUpperBound(const Vector3& p_MP, std::int32_t* triangle) const;

  /// How far the smooth surface can lie inside the facets (SmoothGapBound): a point
  /// whose smooth gap is at most `reach` lies within scale reach + offset of them.
  const SmoothGapBound& smooth_gap_bound() const { return *smooth_gap_bound_; }

  /// Global query through the bounding-volume hierarchy, no hint.
  ClosestPoint FindClosestPointGlobal(const Vector3& p_MP,
                                      ProximityCounters* counters = nullptr) const;

 private:
  ClosestPoint EvaluateTriangle(const Vector3& p_MP, std::int32_t triangle) const;
  /// As EvaluateTriangle, but an answer on an edge or a vertex is left unsigned (its
  /// signed_distance the distance, no normal) until SignAnswer.
  ClosestPoint MeasureTriangle(const Vector3& p_MP, std::int32_t triangle) const;
  void SignAnswer(const Vector3& p_MP, ClosestPoint* answer) const;
  bool IsFaceAnswerFinal(const ClosestPoint& face_answer) const;
  /// The closest triangle to `p_MP` among `around_answer`'s triangle and those sharing
  /// a vertex with it, by unsigned distance; at equal distance a face-interior answer
  /// wins (its normal is exact).
  std::int32_t FindBestInRing(const Vector3& p_MP, const ClosestPoint& around_answer) const;
  /// The global query, given a `candidate` answer (nullable) that bounds the distance.
  ClosestPoint FindClosestPointGlobal(const Vector3& p_MP, const ClosestPoint* candidate,
                                      ProximityCounters* counters) const;
  Vector3 CalcFeaturePseudonormal(std::int32_t triangle, TriangleFeature feature) const;

  // Phong shape factor of the smooth surface: 1/2 reproduces the sag of a sphere
  // through the vertices.
  static constexpr double kPhongShape = 0.5;

  TriangleMesh mesh_;
  DistanceBoundGrid distance_bound_;
  std::unique_ptr<const SmoothGapBound> smooth_gap_bound_;
  double local_trust_distance_ = 0.0;  // m: farther local answers go global
  std::vector<Vector3> face_normals_;                       // unit
  std::vector<Vector3> vertex_pseudonormals_;               // unit, angle-weighted
  std::vector<std::array<Vector3, 3>> edge_pseudonormals_;  // per triangle edge, unit
  std::vector<std::array<bool, 3>> edge_is_boundary_;        // per triangle edge
  std::vector<std::array<std::int32_t, 3>> edge_neighbour_;  // the triangle across each edge, -1 none
  std::vector<bool> vertex_is_boundary_;
  // CSR: triangle -> the other triangles sharing a vertex with it, each once (a
  // triangle's ring, which a vertex's adjacency lists would give with repeats).
  std::vector<std::int32_t> ring_offsets_;
  std::vector<std::int32_t> ring_triangles_;
  // Per triangle, in one cache-line pair (a query reads it where the mesh's index
  // arrays scatter it over four places): a bounding sphere (centroid, radius, m),
  // which lets the ring scan skip the triangles that cannot be as close as its best
  // so far; the vertices; the unit face normal.
  struct alignas(64) TriangleGeometry {
    Vector3 centre;
    double radius = 0.0;
    Vector3 a, b, c;
    Vector3 face_normal;
  };
  std::vector<TriangleGeometry> triangle_geometry_;
  struct Bvh;
  std::unique_ptr<Bvh> bvh_;
};

}  // namespace kneesim
