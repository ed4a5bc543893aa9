#include "kneesim/geometry/mesh_proximity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "kneesim/common/error.h"

namespace kneesim {
namespace {
// A walk longer than this means the hint was far off; the global query is cheaper.
constexpr int kMaxWalkSteps = 24;
// Query points closer to the surface than this (m) take the pseudonormal as normal:
// the direction Q->P is undefined at zero distance.
constexpr double kNormalFromDirectionMinDistance = 1e-12;
// m: far above the rounding of millimetre-sized distances, far below any mesh feature.
constexpr double kRingPruneSlack = 1e-12;

// The edge k (from vertex k to k + 1) a feature lies on, or -1 for a face or a vertex.
int EdgeIndexOf(TriangleFeature feature) {
  switch (feature) {
    case TriangleFeature::kEdge0: return 0;
    case TriangleFeature::kEdge1: return 1;
    case TriangleFeature::kEdge2: return 2;
    default: return -1;
  }
}
}  // namespace

// CGAL's AABB tree of the triangles, for the global queries. (FCL's OBBRSS tree did
// this until this version: building it took half of a contact pair's set-up, and its
// point queries, through a sphere of negligible radius, twice CGAL's time.)
struct MeshProximity::Bvh {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  using TriangleIterator = std::vector<Kernel::Triangle_3>::const_iterator;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>>>;
  std::vector<Kernel::Triangle_3> triangles;  // the tree's primitives refer into this
  Tree tree;

  static Point ToPoint(const Vector3& p) { return Point(p.x(), p.y(), p.z()); }
  std::int32_t IndexOf(TriangleIterator it) const { return std::int32_t(it - triangles.cbegin()); }
};

MeshProximity::MeshProximity(TriangleMesh mesh_M) : mesh_(std::move(mesh_M)), distance_bound_(mesh_) {
  const auto nv = std::int32_t(mesh_.vertex_count());
  const auto nt = std::int32_t(mesh_.triangle_count());

  // Face normals and angle-weighted vertex pseudonormals.
  face_normals_.resize(nt);
  vertex_pseudonormals_.assign(nv, Vector3::Zero());
  for (std::int32_t t = 0; t < nt; ++t) {
    const Vector3 n = mesh_.CalcAreaNormal(t);
    face_normals_[t] = n.norm() > 0 ? Vector3(n.normalized()) : Vector3::UnitZ();
    for (int k = 0; k < 3; ++k) {
      const Vector3 e1 = (mesh_.vertex(t, (k + 1) % 3) - mesh_.vertex(t, k));
      const Vector3 e2 = (mesh_.vertex(t, (k + 2) % 3) - mesh_.vertex(t, k));
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      vertex_pseudonormals_[mesh_.triangles[t][k]] += angle * face_normals_[t];
    }
  }
  for (Vector3& n : vertex_pseudonormals_) {
    if (n.norm() > 0) n.normalize();
  }
  smooth_gap_bound_ = std::make_unique<const SmoothGapBound>(mesh_, face_normals_, vertex_pseudonormals_, kPhongShape);

  // Per edge: the sum of the (one or two) adjacent face normals (its pseudonormal),
  // how many triangles use it, and the first two (triangle, edge index) that do.
  struct EdgeUse {
    Vector3 normal_sum = Vector3::Zero();
    int uses = 0;
    std::array<std::pair<std::int32_t, int>, 2> sides{};
  };
  std::map<std::pair<std::int32_t, std::int32_t>, EdgeUse> edges;
  auto edge_of = [&](std::int32_t t, int k) -> EdgeUse& {
    const std::int32_t a = mesh_.triangles[t][k], b = mesh_.triangles[t][(k + 1) % 3];
    return edges[a < b ? std::make_pair(a, b) : std::make_pair(b, a)];
  };
  for (std::int32_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      EdgeUse& edge = edge_of(t, k);
      edge.normal_sum += face_normals_[t];
      if (edge.uses < 2) edge.sides[edge.uses] = {t, k};
      ++edge.uses;
    }
  }
  edge_is_boundary_.resize(nt);
  vertex_is_boundary_.assign(nv, false);
  edge_neighbour_.assign(nt, {-1, -1, -1});
  edge_pseudonormals_.resize(nt);
  for (std::int32_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const EdgeUse& edge = edge_of(t, k);
      edge_is_boundary_[t][k] = edge.uses == 1;
      if (edge_is_boundary_[t][k])
        vertex_is_boundary_[mesh_.triangles[t][k]] = vertex_is_boundary_[mesh_.triangles[t][(k + 1) % 3]] = true;
      // One neighbour only on a manifold edge (not a boundary, not three triangles).
      if (edge.uses == 2) edge_neighbour_[t][k] = edge.sides[0].first == t ? edge.sides[1].first : edge.sides[0].first;
      const Vector3& n = edge.normal_sum;
      edge_pseudonormals_[t][k] = n.norm() > 0 ? Vector3(n.normalized()) : face_normals_[t];
    }
  }

  // Each triangle's ring: the other triangles sharing a vertex with it, each once,
  // in the order of its vertices' adjacency lists (compressed rows).
  std::vector<std::int32_t> vertex_triangle_offsets(nv + 1, 0);
  for (const auto& tri : mesh_.triangles)
    for (int k = 0; k < 3; ++k) ++vertex_triangle_offsets[tri[k] + 1];
  for (std::int32_t v = 0; v < nv; ++v) vertex_triangle_offsets[v + 1] += vertex_triangle_offsets[v];
  std::vector<std::int32_t> vertex_triangles(vertex_triangle_offsets[nv]);
  std::vector<std::int32_t> fill(vertex_triangle_offsets.begin(), vertex_triangle_offsets.end() - 1);
  for (std::int32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) vertex_triangles[fill[mesh_.triangles[t][k]]++] = t;
  ring_offsets_.reserve(nt + 1);
  ring_offsets_.push_back(0);
  for (std::int32_t t = 0; t < nt; ++t) {
    const auto ring_begin = ring_triangles_.end() - ring_triangles_.begin();
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = mesh_.triangles[t][k];
      for (std::int32_t i = vertex_triangle_offsets[v]; i < vertex_triangle_offsets[v + 1]; ++i) {
        const std::int32_t other = vertex_triangles[i];
        if (other != t && std::find(ring_triangles_.begin() + ring_begin, ring_triangles_.end(), other) ==
                              ring_triangles_.end())
          ring_triangles_.push_back(other);
      }
    }
    ring_offsets_.push_back(std::int32_t(ring_triangles_.size()));
  }

  // Local answers are trusted within two of the longest edges of the surface.
  double longest_edge = 0.0;
  for (std::int32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      longest_edge = std::max(longest_edge, (mesh_.vertex(t, (k + 1) % 3) - mesh_.vertex(t, k)).norm());
  local_trust_distance_ = 2.0 * longest_edge;

  triangle_geometry_.resize(nt);
  for (std::int32_t t = 0; t < nt; ++t) {
    TriangleGeometry& g = triangle_geometry_[t];
    g.a = mesh_.vertex(t, 0);
    g.b = mesh_.vertex(t, 1);
    g.c = mesh_.vertex(t, 2);
    g.face_normal = face_normals_[t];
    g.centre = (g.a + g.b + g.c) / 3.0;
    double radius = 0.0;
    for (int k = 0; k < 3; ++k) radius = std::max(radius, (mesh_.vertex(t, k) - g.centre).norm());
    g.radius = radius * (1 + 1e-12);  // rounded up: it must bound
  }

  bvh_ = std::make_unique<Bvh>();
  bvh_->triangles.reserve(nt);
  for (std::int32_t t = 0; t < nt; ++t)
    bvh_->triangles.emplace_back(Bvh::ToPoint(mesh_.vertex(t, 0)), Bvh::ToPoint(mesh_.vertex(t, 1)),
                                 Bvh::ToPoint(mesh_.vertex(t, 2)));
  bvh_->tree.insert(bvh_->triangles.cbegin(), bvh_->triangles.cend());
  bvh_->tree.build();
  bvh_->tree.accelerate_distance_queries();  // a search tree of the vertices gives each query its start
}

MeshProximity::~MeshProximity() = default;

Vector3 MeshProximity::CalcFeaturePseudonormal(std::int32_t t, TriangleFeature feature) const {
  switch (feature) {
    case TriangleFeature::kFace: return face_normals_[t];
    case TriangleFeature::kEdge0: return edge_pseudonormals_[t][0];
    case TriangleFeature::kEdge1: return edge_pseudonormals_[t][1];
    case TriangleFeature::kEdge2: return edge_pseudonormals_[t][2];
    case TriangleFeature::kVertex0: return vertex_pseudonormals_[mesh_.triangles[t][0]];
    case TriangleFeature::kVertex1: return vertex_pseudonormals_[mesh_.triangles[t][1]];
    case TriangleFeature::kVertex2: return vertex_pseudonormals_[mesh_.triangles[t][2]];
  }
  return face_normals_[t];
}

MeshProximity::SmoothSurfacePoint MeshProximity::CalcSmoothSurface(const ClosestPoint& c, const Vector3& p,
                                                                   bool with_derivatives) const {
  const auto& tri = mesh_.triangles[c.triangle];
  const Vector3* v[3] = {&mesh_.vertices[tri[0]], &mesh_.vertices[tri[1]], &mesh_.vertices[tri[2]]};
  const Vector3* N[3] = {&vertex_pseudonormals_[tri[0]], &vertex_pseudonormals_[tri[1]],
                         &vertex_pseudonormals_[tri[2]]};
  const Vector3 e1 = *v[1] - *v[0], e2 = *v[2] - *v[0];
  SmoothSurfacePoint r;
  // Barycentric (u, w) of Q = v0 + u e1 + w e2, from the Gram system.
  Eigen::Matrix<double, 3, 2> E;
  E << e1, e2;
  const Eigen::Matrix2d G = E.transpose() * E;
  r.duv_dQ = G.inverse() * E.transpose();
  const Eigen::Vector2d uv = r.duv_dQ * (c.p_MQ - *v[0]);
  r.b[0] = 1 - uv(0) - uv(1);
  r.b[1] = uv(0);
  r.b[2] = uv(1);
  const Vector3& Q = c.p_MQ;

  // Normal: unit interpolation of the vertex normals.
  const Vector3 m = r.b[0] * *N[0] + r.b[1] * *N[1] + r.b[2] * *N[2];
  r.m_norm = m.norm();
  r.n = m / r.m_norm;
  // Surface point: S = Q + kPhongShape sum_i b_i (pi_i - Q), pi_i - Q = -h_i N_i.
  Vector3 S = Q;
  for (int i = 0; i < 3; ++i) {
    r.h[i] = (Q - *v[i]).dot(*N[i]);
    S -= kPhongShape * r.b[i] * r.h[i] * *N[i];
  }
  r.p_MS = S;
  r.gap = r.n.dot(p - S);
  r.dgap_dp = r.n;
  if (with_derivatives) AddSmoothSurfaceDerivatives(c, p, &r);
  return r;
}

void MeshProximity::AddSmoothSurfaceDerivatives(const ClosestPoint& c, const Vector3& p,
                                                SmoothSurfacePoint* point) const {
  SmoothSurfacePoint& r = *point;
  const auto& tri = mesh_.triangles[c.triangle];
  const Vector3* N[3] = {&vertex_pseudonormals_[tri[0]], &vertex_pseudonormals_[tri[1]],
                         &vertex_pseudonormals_[tri[2]]};
  const Vector3 d = p - r.p_MS;
  // How Q moves with the query point for the closest-point feature.
  Matrix3 dQ_dp = Matrix3::Zero();
  if (c.feature == TriangleFeature::kFace) {
    dQ_dp = Matrix3::Identity() - face_normals_[c.triangle] * face_normals_[c.triangle].transpose();
  } else if (const int k = EdgeIndexOf(c.feature); k >= 0) {
    const Vector3 t = (mesh_.vertex(c.triangle, (k + 1) % 3) - mesh_.vertex(c.triangle, k)).normalized();
    dQ_dp = t * t.transpose();
  }  // a vertex: Q stays
  // db_i/dQ (rows), with db_0 = -(du + dw).
  Eigen::Matrix<double, 3, 3> db_dQ;
  db_dQ.row(1) = r.duv_dQ.row(0);
  db_dQ.row(2) = r.duv_dQ.row(1);
  db_dQ.row(0) = -(r.duv_dQ.row(0) + r.duv_dQ.row(1));
  Matrix3 dm_dQ = Matrix3::Zero(), dS_dQ = Matrix3::Identity();
  for (int i = 0; i < 3; ++i) {
    dm_dQ += *N[i] * db_dQ.row(i);
    // d(b_i h_i N_i)/dQ = N_i (h_i db_i/dQ + b_i N_i^T)
    dS_dQ -= kPhongShape * *N[i] * (r.h[i] * db_dQ.row(i) + r.b[i] * N[i]->transpose());
  }
  r.dn_dp = (Matrix3::Identity() - r.n * r.n.transpose()) / r.m_norm * dm_dQ * dQ_dp;
  r.dS_dp = dS_dQ * dQ_dp;
  // g = n . (P - S(Q(P))):  dg/dP = n^T (I - dS/dQ dQ/dP) + (P - S)^T dn/dP.
  r.dgap_dp = (r.n.transpose() * (Matrix3::Identity() - dS_dQ * dQ_dp) + d.transpose() * r.dn_dp).transpose();
}

double MeshProximity::CalcDistanceUpperBound(const Vector3& p_MP, std::int32_t* triangle) const {
  const std::int32_t t = distance_bound_.FindNearTriangle(p_MP);
  *triangle = t;
  if (t < 0) return std::numeric_limits<double>::infinity();
  const TriangleGeometry& g = triangle_geometry_[t];
  return (CalcClosestPointOnTriangle(p_MP, g.a, g.b, g.c).first - p_MP).norm();
}

bool MeshProximity::IsBoundaryFeature(std::int32_t t, TriangleFeature feature) const {
  switch (feature) {
    case TriangleFeature::kFace: return false;
    case TriangleFeature::kEdge0: return edge_is_boundary_[t][0];
    case TriangleFeature::kEdge1: return edge_is_boundary_[t][1];
    case TriangleFeature::kEdge2: return edge_is_boundary_[t][2];
    case TriangleFeature::kVertex0: return vertex_is_boundary_[mesh_.triangles[t][0]];
    case TriangleFeature::kVertex1: return vertex_is_boundary_[mesh_.triangles[t][1]];
    case TriangleFeature::kVertex2: return vertex_is_boundary_[mesh_.triangles[t][2]];
  }
  return false;
}

ClosestPoint MeshProximity::EvaluateTriangle(const Vector3& p, std::int32_t t) const {
  ClosestPoint result = MeasureTriangle(p, t);
  SignAnswer(p, &result);
  return result;
}

ClosestPoint MeshProximity::MeasureTriangle(const Vector3& p, std::int32_t t) const {
  const TriangleGeometry& g = triangle_geometry_[t];
  const auto [q, feature] = CalcClosestPointOnTriangle(p, g.a, g.b, g.c);
  ClosestPoint result;
  result.triangle = t;
  result.feature = feature;
  result.p_MQ = q;
  const Vector3 d = p - q;
  result.signed_distance = d.norm();
  if (feature == TriangleFeature::kFace) {  // the face normal is at hand: signed now
    if (!(d.dot(g.face_normal) >= 0)) result.signed_distance = -result.signed_distance;
    result.n_M = g.face_normal;
  }
  return result;
}

void MeshProximity::SignAnswer(const Vector3& p, ClosestPoint* answer) const {
  if (answer->feature == TriangleFeature::kFace) return;
  const Vector3 d = p - answer->p_MQ;
  const double distance = answer->signed_distance;  // unsigned so far
  const Vector3 pseudonormal = CalcFeaturePseudonormal(answer->triangle, answer->feature);
  const double sign = d.dot(pseudonormal) >= 0 ? 1.0 : -1.0;
  answer->signed_distance = sign * distance;
  answer->n_M = distance < kNormalFromDirectionMinDistance ? pseudonormal : Vector3(sign * d / distance);
}

std::int32_t MeshProximity::FindBestInRing(const Vector3& p, const ClosestPoint& around_answer) const {
  // Compared by distance alone; the caller works out the sign and normal of the
  // winner only.
  std::int32_t ring_best = around_answer.triangle;
  TriangleFeature ring_best_feature = around_answer.feature;
  double ring_best_distance = std::abs(around_answer.signed_distance);
  for (std::int32_t i = ring_offsets_[around_answer.triangle]; i < ring_offsets_[around_answer.triangle + 1]; ++i) {
    const std::int32_t t = ring_triangles_[i];
    // The triangle is no closer than its sphere: beyond the best so far plus the
    // tie tolerance it can neither win nor tie (the slack covers rounding).
    const TriangleGeometry& g = triangle_geometry_[t];
    const double reach = ring_best_distance + g.radius + kRingPruneSlack;
    if ((p - g.centre).squaredNorm() > reach * reach) continue;
    const auto [q, feature] = CalcClosestPointOnTriangle(p, g.a, g.b, g.c);
    const double distance = (p - q).norm();
    if (distance < ring_best_distance - 1e-15 ||
        (distance <= ring_best_distance + 1e-15 && feature == TriangleFeature::kFace &&
         ring_best_feature != TriangleFeature::kFace)) {
      ring_best = t;
      ring_best_feature = feature;
      ring_best_distance = distance;
    }
  }
  return ring_best;
}

bool MeshProximity::IsFaceAnswerFinal(const ClosestPoint& c) const {
  // In front of the surface a face projection is the local answer. Behind it (a
  // penetrating node) a neighbouring face can be closer where the surface is
  // concave, but only if the projection lies within about the depth of one of the
  // triangle's edges (for dihedral angles below 45 degrees): then walk the ring.
  if (c.signed_distance >= 0) return true;
  const double depth = -c.signed_distance;
  const TriangleGeometry& g = triangle_geometry_[c.triangle];
  const Vector3* vertices[3] = {&g.a, &g.b, &g.c};
  for (int k = 0; k < 3; ++k) {
    const Vector3& a = *vertices[k];
    const Vector3& b = *vertices[(k + 1) % 3];
    const Vector3 edge = b - a;
    const double edge_distance = (c.p_MQ - a).cross(edge).norm() / edge.norm();
    if (edge_distance <= depth) return false;
  }
  return true;
}

ClosestPoint MeshProximity::FindClosestPoint(const Vector3& p, std::int32_t hint,
                                             ProximityCounters* counters) const {
  // No hint: the distance grid's triangle nearest to p's cell is one.
  if (hint < 0 || hint >= std::int32_t(mesh_.triangle_count())) hint = distance_bound_.FindNearTriangle(p);
  if (hint < 0) return FindClosestPointGlobal(p, counters);
  if (counters) ++counters->local_queries;
  ClosestPoint best = MeasureTriangle(p, hint);
  // Near the surface (within local_trust_distance_) a face-interior projection onto
  // the hint is the answer: the surface cannot fold back within a triangle's size.
  // Otherwise walk to the closest neighbour until none is closer. A walk that ends
  // farther away than that may have found a remote part of the surface (the far
  // side of a condyle): only the global query is trustworthy there, and callers
  // rely on far distances being true (they cull nodes by them). The walk comes
  // first even from a far hint: a node that slid some triangles along the surface
  // since its last query is found again by walking.
  // Answers on an edge or a vertex stay unsigned (MeasureTriangle) until returned: a
  // walk passes most of them on, and their pseudonormals are scattered in memory.
  auto trusted = [&](ClosestPoint answer) {
    if (std::abs(answer.signed_distance) > local_trust_distance_) return FindClosestPointGlobal(p, &answer, counters);
    SignAnswer(p, &answer);
    return answer;
  };
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    if (best.feature == TriangleFeature::kFace && IsFaceAnswerFinal(best)) return trusted(best);
    // On an edge (the node slid off its triangle): the neighbour across it is first
    // tried alone. A face answer there that passes the test above is accepted as that
    // triangle's would be as a hint, without scanning the ring; it is no farther, as
    // the edge is part of it.
    const int edge = EdgeIndexOf(best.feature);
    if (edge >= 0 && edge_neighbour_[best.triangle][edge] >= 0) {
      const ClosestPoint across = MeasureTriangle(p, edge_neighbour_[best.triangle][edge]);
      if (across.feature == TriangleFeature::kFace && IsFaceAnswerFinal(across)) {
        if (counters) ++counters->walk_steps;
        return trusted(across);
      }
    }
    const double best_distance = std::abs(best.signed_distance);
    const std::int32_t ring_best = FindBestInRing(p, best);
    const ClosestPoint candidate_best = ring_best == best.triangle ? best : MeasureTriangle(p, ring_best);
    if (counters) ++counters->walk_steps;
    if (candidate_best.triangle == best.triangle) return trusted(best);  // a local minimum over the ring
    if (best.feature == TriangleFeature::kFace &&
        !(std::abs(candidate_best.signed_distance) < best_distance - 1e-15)) {
      return trusted(best);  // a face answer no neighbour improves on
    }
    if (!(std::abs(candidate_best.signed_distance) < best_distance - 1e-15 ||
          candidate_best.feature == TriangleFeature::kFace)) {
      return trusted(candidate_best);
    }
    best = candidate_best;
  }
  return FindClosestPointGlobal(p, &best, counters);
}

ClosestPoint MeshProximity::FindClosestPointGlobal(const Vector3& p,
                                                   ProximityCounters* counters) const {
  return FindClosestPointGlobal(p, nullptr, counters);
}

ClosestPoint MeshProximity::FindClosestPointGlobal(const Vector3& p, const ClosestPoint* candidate,
                                                   ProximityCounters* counters) const {
  if (counters) ++counters->global_queries;
  // A candidate bounds the answer: the traversal prunes every box farther than it,
  // and finding nothing nearer returns it.
  const Bvh::Point query = Bvh::ToPoint(p);
  const Bvh::Tree::Point_and_primitive_id answer =
      candidate ? bvh_->tree.closest_point_and_primitive(
                      query, Bvh::Tree::Point_and_primitive_id(Bvh::ToPoint(candidate->p_MQ),
                                                               bvh_->triangles.cbegin() + candidate->triangle))
                : bvh_->tree.closest_point_and_primitive(query);
  const std::int32_t t = bvh_->IndexOf(answer.second);
  ClosestPoint best = EvaluateTriangle(p, t);
  // The tree picks one of possibly several equidistant triangles at an edge or vertex;
  // prefer a neighbour whose face interior is as close (exact normal).
  if (best.feature != TriangleFeature::kFace) {
    const std::int32_t ring_best = FindBestInRing(p, best);
    if (ring_best != t) best = EvaluateTriangle(p, ring_best);
  }
  return best;
}

}  // namespace kneesim
