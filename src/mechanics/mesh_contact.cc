#include "kneesim/mechanics/mesh_contact.h"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <limits>

#include "kneesim/common/error.h"
#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {

// What EvaluateNode returns for a node it queried: no spare motion, so its cluster
// is visited again at the next evaluation.
constexpr double kNodeQueried = -1.0;
// Tangential distance beyond an open patch's boundary over which a node's force
// fades out (m): the order of the articular edges' rounding (1 mm on kneesim's
// implants) and of the meshes' edge lengths.
constexpr double kBoundaryFade = 1e-3;
// Edge of the cubes that group nodes into clusters for the broad phase (m).
constexpr double kClusterCell = 4e-3;

}  // namespace

MeshContactPair::MeshContactPair(std::shared_ptr<const MeshProximity> master_A,
                                 const TriangleMesh& nodes_B, NormalContactLaw normal_law,
                                 FrictionLaw friction_law, std::vector<int> node_region)
    : master_(std::move(master_A)),
      p_BN_(nodes_B.vertices),
      node_area_(nodes_B.CalcVertexAreas()),
      node_region_(std::move(node_region)),
      normal_law_(normal_law),
      friction_law_(friction_law) {
  KNEESIM_DEMAND(master_ != nullptr);
  if (node_region_.empty()) node_region_.assign(p_BN_.size(), 0);
  KNEESIM_DEMAND(node_region_.size() == p_BN_.size());
  region_count_ = 1 + *std::max_element(node_region_.begin(), node_region_.end());

  // Clusters: the nodes of each kClusterCell cube of B.
  std::map<std::array<long, 3>, std::vector<int>> cells;
  for (std::size_t i = 0; i < p_BN_.size(); ++i) {
    const std::array<long, 3> key = {long(std::floor(p_BN_[i].x() / kClusterCell)),
                                     long(std::floor(p_BN_[i].y() / kClusterCell)),
                                     long(std::floor(p_BN_[i].z() / kClusterCell))};
    cells[key].push_back(int(i));
  }
  cluster_offsets_.push_back(0);
  for (const auto& [key, nodes] : cells) {
    Vector3 centre = Vector3::Zero();
    for (int i : nodes) centre += p_BN_[i];
    centre /= double(nodes.size());
    double radius = 0.0;
    for (int i : nodes) radius = std::max(radius, (p_BN_[i] - centre).norm());
    cluster_centre_B_.push_back(centre);
    cluster_radius_.push_back(radius);
    cluster_nodes_.insert(cluster_nodes_.end(), nodes.begin(), nodes.end());
    for (int i : nodes) cluster_node_positions_B_.push_back(p_BN_[i]);
    cluster_offsets_.push_back(int(cluster_nodes_.size()));
  }
  slot_of_node_.assign(p_BN_.size(), -1);
  for (std::size_t k = 0; k < cluster_nodes_.size(); ++k) slot_of_node_[cluster_nodes_[k]] = int(k);
  const auto& master_vertices = master_->mesh().vertices;
  Vector3 lo = master_vertices.front(), hi = master_vertices.front();
  for (const Vector3& v : master_vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  master_box_centre_A_ = 0.5 * (lo + hi);
  master_box_half_A_ = 0.5 * (hi - lo);
}

namespace {
// Points index[i] at node i's entry of `nodes` (ascending), after clearing the entries
// of `old_nodes`.
void ReindexNodes(const std::vector<std::int32_t>& old_nodes, const std::vector<std::int32_t>& nodes,
                  std::vector<std::int32_t>* index) {
  for (std::int32_t i : old_nodes) (*index)[i] = -1;
  for (std::size_t k = 0; k < nodes.size(); ++k) (*index)[nodes[k]] = std::int32_t(k);
}
}  // namespace

void RestoreContactHistory(const MeshContactHistory& history, MeshContactState* state) {
  ReindexNodes(state->history.kept_anchor_nodes, history.kept_anchor_nodes, &state->caches.anchor_index);
  ReindexNodes(state->history.set_nodes, history.set_nodes, &state->caches.set_index);
  state->history = history;
  // A cluster marked far keeps its zero results, as no evaluation has visited it since.
  std::fill(state->caches.cluster_spare_motion.begin(), state->caches.cluster_spare_motion.end(), -1.0);
}

void MeshContactPair::CalcSetsAfterCommit(const MeshContactState& state, std::vector<std::int32_t>* nodes,
                                          std::vector<double>* sets) const {
  const MeshContactHistory& history = state.history;
  const MeshContactResults& results = state.results;
  *nodes = history.set_nodes;
  *sets = history.permanent_set;
  // A yielding node with a committed set raises it; one without is new. The new
  // ones merge in ascending order (both lists are ascending).
  std::vector<std::int32_t> new_nodes;
  for (std::int32_t i : results.pressed_nodes) {
    if (!(results.trial_set[i] > 0)) continue;
    const std::int32_t k = state.caches.set_index[i];
    if (k >= 0) {
      (*sets)[k] = results.trial_set[i];
    } else {
      new_nodes.push_back(i);
    }
  }
  if (new_nodes.empty()) return;
  std::vector<std::int32_t> merged_nodes;
  std::vector<double> merged_sets;
  merged_nodes.reserve(nodes->size() + new_nodes.size());
  merged_sets.reserve(merged_nodes.capacity());
  std::size_t a = 0, b = 0;
  while (a < nodes->size() || b < new_nodes.size()) {
    if (b == new_nodes.size() || (a < nodes->size() && (*nodes)[a] < new_nodes[b])) {
      merged_nodes.push_back((*nodes)[a]);
      merged_sets.push_back((*sets)[a++]);
    } else {
      merged_nodes.push_back(new_nodes[b]);
      merged_sets.push_back(results.trial_set[new_nodes[b++]]);
    }
  }
  *nodes = std::move(merged_nodes);
  *sets = std::move(merged_sets);
}

std::vector<double> MeshContactPair::CalcPermanentSets(const MeshContactState& state) const {
  std::vector<double> dense(p_BN_.size(), 0.0);
  std::vector<std::int32_t> points;
  std::vector<double> sets;
  CalcSetsAfterCommit(state, &points, &sets);
  for (std::size_t k = 0; k < points.size(); ++k) dense[points[k]] = sets[k];
  return dense;
}

MeshContactState MeshContactPair::MakeState() const {
  const std::size_t n = p_BN_.size(), clusters = cluster_radius_.size();
  MeshContactState s;
  MeshContactCaches& c = s.caches;
  c.hint_triangle.assign(n, -1);
  c.clearance.assign(n, 0.0);
  c.last_query_y_A.assign(n, Vector3::Zero());
  c.cluster_far.assign(clusters, 0);
  c.cluster_culled_X_AB.assign(clusters, RigidTransform::Identity());
  c.cluster_spare_motion.assign(clusters, -1.0);
  c.anchor_index.assign(n, -1);
  c.set_index.assign(n, -1);
  MeshContactResults& r = s.results;
  r.y_A.assign(n, Vector3::Zero());
  r.gap.assign(n, 0.0);
  r.pressure.assign(n, 0.0);
  r.slip_t_A.assign(n, Vector3::Zero());
  r.force_B_W.assign(n, Vector3::Zero());
  r.trial_set.assign(n, 0.0);
  return s;
}

void MeshContactPair::Evaluate(const RigidTransform& X_WA, const RigidTransform& X_WB,
                               MeshContactState* state, PairWrench* pair,
                               bool with_stiffness) const {
  NodeContext ctx;
  ctx.X_WA = X_WA;
  ctx.X_AB = X_WA.inverse() * X_WB;
  ctx.R_WA = X_WA.linear();
  ctx.o_A = X_WA.translation();
  ctx.o_B = X_WB.translation();
  ctx.normal_law = normal_law_;
  const MeshContactHistory& history = state->history;
  MeshContactCaches& caches = state->caches;
  MeshContactResults& results = state->results;
  ctx.normal_law.penalty *= history.penalty_scale;
  ctx.friction = history.has_committed && friction_law_.coefficient > 0;
  ctx.with_stiffness = with_stiffness;
  const RigidTransform& X_AB = ctx.X_AB;
  results.last_X_AB = X_AB;
  const SmoothGapBound& gap_bound = master_->smooth_gap_bound();
  ctx.all_multipliers_zero = history.max_multiplier == 0;  // multipliers are pressures, >= 0
  ctx.zero_multiplier_reach = gap_bound.scale() * ctx.normal_law.CalcPressureReach(0.0);
  ctx.widest_zero_multiplier_reach = gap_bound.scale() * normal_law_.CalcPressureReach(0.0);
  // No node with force lies farther from the facets than this (m): the largest
  // multiplier's reach on the smooth surface, the surface's largest offset from the
  // facets, and the fade beyond an open boundary.
  const double reach = gap_bound.scale() * ctx.normal_law.CalcPressureReach(history.max_multiplier) +
                       gap_bound.global_offset() + kBoundaryFade;

  PointForceSum forces;  // the nodes' forces, in A's frame
  // Only the nodes pressed at the last evaluation hold nonzero results.
  for (std::int32_t i : results.pressed_nodes) {
    results.pressure[i] = 0.0;
    results.force_B_W[i].setZero();
    results.slip_t_A[i].setZero();
    results.trial_set[i] = 0.0;
  }
  results.pressed_nodes.clear();  // EvaluateNode adds the pressed ones, in cluster order
  for (std::size_t c = 0; c < cluster_radius_.size(); ++c) {
    const Vector3 centre_A = X_AB * cluster_centre_B_[c];
    const double box_distance =
        ((centre_A - master_box_centre_A_).cwiseAbs() - master_box_half_A_).cwiseMax(0.0).norm();
    if (box_distance - cluster_radius_[c] > reach) {
      caches.cluster_far[c] = 1;
      continue;
    }
    if (caches.cluster_spare_motion[c] > 0) {
      // No node has moved farther since every one was culled than the centre's
      // displacement plus the rotation's (|dR (p - centre)| <= |dR|_F radius): if that
      // is below each node's spare motion, each still is culled, with no force.
      const RigidTransform& X_then = caches.cluster_culled_X_AB[c];
      const double moved = (centre_A - X_then * cluster_centre_B_[c]).norm() +
                           (X_AB.linear() - X_then.linear()).norm() * cluster_radius_[c];
      if (moved < caches.cluster_spare_motion[c]) {
        caches.cluster_far[c] = 1;
        continue;
      }
    }
    caches.cluster_far[c] = 0;
    double spare = std::numeric_limits<double>::infinity();
    for (int k = cluster_offsets_[c]; k < cluster_offsets_[c + 1]; ++k)
      spare = std::min(spare, EvaluateNode(k, ctx, state, &forces));
    caches.cluster_spare_motion[c] = spare;
    caches.cluster_culled_X_AB[c] = X_AB;
  }
  std::sort(results.pressed_nodes.begin(), results.pressed_nodes.end());
  forces.AddTo(ctx.R_WA, ctx.o_A, ctx.o_B, with_stiffness, pair);
}

// (CalcWidestReach and AddNodeForce are inlined into EvaluateNode, the contact's
// inner loop: called out of line they cost 2.5 % more instructions there, callgrind
// on 60 knee-bend samples; inlined, 1.5 % more than the undivided function.)
[[gnu::always_inline]] inline double MeshContactPair::CalcWidestReach(double multiplier, const NodeContext& ctx) const {
  // The spare motion (returned for a culled node) is measured against the reach at
  // the sample's first penalty, the largest (the ramp only raises the penalty within
  // a sample, the commit resets it), so that it holds across samples; a culled
  // node's multiplier only falls (to its zero pressure, at the next update).
  return ctx.all_multipliers_zero ? ctx.widest_zero_multiplier_reach
                                  : master_->smooth_gap_bound().scale() * normal_law_.CalcPressureReach(multiplier);
}

std::optional<double> MeshContactPair::CullByDistanceBound(int slot, const Vector3& y, double moved, double multiplier,
                                                           double reach, const NodeContext& ctx,
                                                           MeshContactState* state) const {
  // Beyond the ball of its clearance the master's distance bound may still keep the
  // node out of reach: farther than the reach, the fade beyond a boundary and the
  // offset of the facets within its distance (at most the distance to a near
  // triangle), no force acts, and if the straight path from the last known place
  // passes no closer to the surface than zero (moved < both distance bounds' sum,
  // each 1-Lipschitz) the node has not crossed it. It is culled from here on the
  // bound, which spares the exact query far from the surface, the costly global
  // one. Its closest facet point stays within 3 times the upper bound of here, so
  // within 4 times it of the near triangle.
  double& clearance = state->caches.clearance[slot];
  const double lower = master_->CalcDistanceLowerBound(y) - kBoundaryFade;
  if (!(lower > reach && moved < clearance + lower)) return std::nullopt;
  std::int32_t near_triangle = -1;
  const double upper = master_->CalcDistanceUpperBound(y, &near_triangle);
  const double bound = lower - master_->smooth_gap_bound().CalcOffset(near_triangle, 4 * upper);
  if (!(bound > reach)) return std::nullopt;
  state->caches.last_query_y_A[slot] = y;
  clearance = bound;
  state->results.gap[cluster_nodes_[slot]] = bound;
  return bound - CalcWidestReach(multiplier, ctx);
}

[[gnu::always_inline]] inline void MeshContactPair::AddNodeForce(int slot, const Vector3& y, const ClosestPoint& cp,
                                                                bool boundary, double offset, double multiplier,
                                                                const NodeContext& ctx, MeshContactState* state,
                                                                PointForceSum* forces) const {
  const int i = cluster_nodes_[slot];
  const Vector3& p_B = cluster_node_positions_B_[slot];
  const MeshContactHistory& history = state->history;
  MeshContactCaches& caches = state->caches;
  MeshContactResults& results = state->results;
  double& clearance = caches.clearance[slot];
  // (A permanent set only shortens the reach: the culling ignores it.)
  const double permanent_set = caches.set_index[i] < 0 ? 0.0 : history.permanent_set[caches.set_index[i]];
  // Gap, normal and their derivatives on the smooth surface through the facets;
  // the derivatives only for a node that carries pressure.
  MeshProximity::SmoothSurfacePoint surface = master_->CalcSmoothSurface(cp, y, false);
  if (!boundary && ctx.normal_law.CalcPressure(-surface.gap, multiplier, permanent_set).pressure <= 0) {
    results.gap[i] = surface.gap;
    return;
  }
  if (ctx.with_stiffness) master_->AddSmoothSurfaceDerivatives(cp, y, &surface);
  // Beyond an open patch's boundary the gap is measured to the surface continued by
  // its tangent plane at the boundary, and the node's force fades out with its
  // tangential distance s beyond it, w = 1 - 3 x^2 + 2 x^3, x = s / kBoundaryFade:
  // a node crossing the boundary (a femoral flank past the button's rim, the
  // patella over the intercondylar notch) meets no jump in force.
  double weight = 1.0;
  Vector3 dweight_dy = Vector3::Zero();
  if (boundary) {
    const Vector3 r = y - surface.p_MS;
    const Vector3 r_t = r - surface.gap * surface.n;
    const double s = r_t.norm();
    if (s >= kBoundaryFade) {
      // Out of reach until it has moved s - kBoundaryFade (culling, which takes off
      // the reach as well: whatever the reach then, that is sooner).
      clearance = s - kBoundaryFade;
      results.gap[i] = std::abs(cp.signed_distance);
      return;
    }
    // In the fade zone the gap is measured to the tangent plane, which the facet
    // distance does not bound (a node 0.5 mm beyond the rim and 0.05 mm above the
    // plane is 0.5 mm from the facets). A force needs s < kBoundaryFade and a gap
    // below the reach, so a distance from the facets below their sum and the
    // offset: the clearance is the facet distance less the fade and the offset.
    clearance = cp.signed_distance - kBoundaryFade - offset;
    const double x = s / kBoundaryFade;
    weight = 1 - x * x * (3 - 2 * x);
    if (ctx.with_stiffness && s > 0) {
      // ds/dy = r_t^T (dr/dy - n dg/dy^T - g dn/dy) / s,  dr/dy = I - dS/dy.
      const Matrix3 dr_t = Matrix3::Identity() - surface.dS_dp - surface.n * surface.dgap_dp.transpose() -
                           surface.gap * surface.dn_dp;
      const Vector3 ds_dy = dr_t.transpose() * r_t / s;
      dweight_dy = (6 * x * (x - 1) / kBoundaryFade) * ds_dy;
    }
  }
  results.gap[i] = surface.gap;
  const double delta = -surface.gap;
  const PressureAndSlope law = ctx.normal_law.CalcPressure(delta, multiplier, permanent_set);
  if (!(weight * law.pressure > 0)) return;
  const double a = node_area_[i];
  const Vector3& n = surface.n;
  const Matrix3& N_y = surface.dn_dp;
  const double normal_force = weight * law.pressure * a;
  Vector3 f_A = normal_force * n;
  results.pressure[i] = weight * law.pressure;
  results.y_A[i] = y;
  if (law.permanent_set > permanent_set) results.trial_set[i] = law.permanent_set;
  results.pressed_nodes.push_back(i);

  Matrix3 K_A = Matrix3::Zero();
  // dN/dy for N = w p a: a (w dp/ddelta ddelta/dy + p dw/dy), ddelta/dy = -dg/dy.
  Vector3 dN_dy = Vector3::Zero();
  if (ctx.with_stiffness) {
    dN_dy = a * (-weight * law.slope * surface.dgap_dp + law.pressure * dweight_dy);
    // d(N n)/dy = n dN/dy^T + N dn/dy.
    K_A = n * dN_dy.transpose() + normal_force * N_y;
  }
  if (ctx.friction) {
    const std::int32_t kept = caches.anchor_index[i];
    const Vector3 anchor = kept >= 0 ? history.kept_anchors_A[kept] : Vector3(history.committed_X_AB * p_B);
    const Vector3 u = y - anchor;
    const double un = n.dot(u);
    const Vector3 u_t = u - un * n;
    results.slip_t_A[i] = u_t;
    const FrictionLaw::Result fr = friction_law_.Calc(u_t, normal_force);
    f_A += fr.force;
    if (ctx.with_stiffness) {
      // du_t/dy = I - n n^T - (un I + n u^T) dn/dy.
      const Matrix3 du_t = Matrix3::Identity() - n * n.transpose() -
                           (un * Matrix3::Identity() + n * u.transpose()) * N_y;
      K_A += fr.d_force_d_slip * du_t + fr.d_force_d_normal * dN_dy.transpose();
    }
  }

  results.force_B_W[i] = ctx.R_WA * f_A;
  if (ctx.with_stiffness) {
    forces->Add(y, f_A, K_A);
  } else {
    forces->Add(y, f_A);
  }
}

double MeshContactPair::EvaluateNode(int slot, const NodeContext& ctx, MeshContactState* state,
                                     PointForceSum* forces) const {
  const int i = cluster_nodes_[slot];
  const Vector3& p_B = cluster_node_positions_B_[slot];
  const Vector3 y = ctx.X_AB * p_B;  // (its results are zero: see Evaluate)
  const MeshContactHistory& history = state->history;
  MeshContactCaches& caches = state->caches;
  MeshContactResults& results = state->results;
  std::int32_t& hint_triangle = caches.hint_triangle[slot];
  double& clearance = caches.clearance[slot];
  Vector3& last_query_y_A = caches.last_query_y_A[slot];

  // Culling. A node's clearance is its facet distance at the last query less the
  // smooth surface's offset from the facets there (SmoothGapBound): it carries no
  // force while it stays within clearance - scale * reach of where it was, reach
  // the distance from the smooth surface at which its pressure starts.
  const SmoothGapBound& gap_bound = master_->smooth_gap_bound();
  // (While every multiplier is zero, the usual case, its reach is the context's.)
  const double multiplier = ctx.all_multipliers_zero ? 0.0 : history.multiplier[i];
  const double reach =
      ctx.all_multipliers_zero ? ctx.zero_multiplier_reach : gap_bound.scale() * ctx.normal_law.CalcPressureReach(multiplier);
  if (hint_triangle >= 0 && clearance > reach) {
    // Within the ball of its clearance about its last query, it stays culled (the
    // common case, kept here: most nodes end at this line).
    const double moved = (y - last_query_y_A).norm();
    if (moved < clearance - reach) return clearance - CalcWidestReach(multiplier, ctx) - moved;  // (its gap stays the last one)
    if (const std::optional<double> spare = CullByDistanceBound(slot, y, moved, multiplier, reach, ctx, state))
      return *spare;
  }

  const ClosestPoint cp = master_->FindClosestPoint(y, hint_triangle, &results.counters);
  hint_triangle = cp.triangle;
  last_query_y_A = y;
  // A node culled from here moves less than its distance d, so its closest facet
  // point then lies within 3 d of here, 4 d of this closest point's triangle: the
  // offset of the facets within that.
  const double offset = gap_bound.CalcOffset(cp.triangle, 4 * std::abs(cp.signed_distance));
  clearance = cp.signed_distance - offset;
  results.gap[i] = cp.signed_distance;
  // Out of reach by that clearance, the node carries no force, as it would if culled
  // here: its smooth gap exceeds the pressure's reach (SmoothGapBound), and it keeps
  // its facet distance as gap. Most queried nodes are near the surface but out of
  // contact. (Beyond an open boundary the fade below sets the clearance.)
  const bool boundary = master_->IsBoundaryFeature(cp.triangle, cp.feature);
  if (!boundary && clearance > reach) return kNodeQueried;
  AddNodeForce(slot, y, cp, boundary, offset, multiplier, ctx, state, forces);
  return kNodeQueried;
}

std::vector<ContactRegionSummary> MeshContactPair::Summarise(const RigidTransform& X_WA,
                                                             const MeshContactState& state) const {
  const MeshContactResults& results = state.results;
  std::vector<ContactRegionSummary> regions(region_count_);
  for (std::int32_t i : results.pressed_nodes) {
    ContactRegionSummary& r = regions[node_region_[i]];
    const double w = results.pressure[i] * node_area_[i];
    r.f_on_B_W += results.force_B_W[i];
    r.normal_force += w;
    r.area += node_area_[i];
    r.peak_pressure = std::max(r.peak_pressure, results.pressure[i]);
    r.p_WCoP += w * (X_WA * results.y_A[i]);
    r.max_penetration = std::max(r.max_penetration, -results.gap[i]);
    ++r.active_nodes;
  }
  // What has yielded: the committed sets raised by this evaluation's.
  if (normal_law_.HasPermanentSet()) {
    std::vector<std::int32_t> points;
    std::vector<double> sets;
    CalcSetsAfterCommit(state, &points, &sets);
    for (std::size_t k = 0; k < points.size(); ++k) {
      ContactRegionSummary& r = regions[node_region_[points[k]]];
      r.yielded_area += node_area_[points[k]];
      r.max_permanent_set = std::max(r.max_permanent_set, sets[k]);
    }
  }
  for (ContactRegionSummary& r : regions) {
    if (r.normal_force > 0) r.p_WCoP /= r.normal_force;
  }
  return regions;
}

double MeshContactPair::CalcMaxPenetration(const MeshContactState& state) const {
  double max_delta = 0.0;
  for (std::int32_t i : state.results.pressed_nodes) max_delta = std::max(max_delta, -state.results.gap[i]);
  return max_delta;
}

double MeshContactPair::UpdateMultipliers(MeshContactState* state) const {
  const double max_delta = CalcMaxPenetration(*state);
  if (normal_law_.kind != ContactLawKind::kAugmentedLagrangian) return max_delta;
  // Uzawa: the new multiplier is the pressure the node carried.
  MeshContactHistory& history = state->history;
  history.multiplier = state->results.pressure;
  history.max_multiplier = *std::max_element(history.multiplier.begin(), history.multiplier.end());
  if (history.max_multiplier == 0) history.multiplier.clear();  // (empty: all zero)
  history.penalty_scale = std::min(history.penalty_scale * normal_law_.penalty_growth, normal_law_.max_penalty_growth);
  return max_delta;
}

void MeshContactPair::CommitConfiguration(MeshContactState* state) const {
  MeshContactHistory& history = state->history;
  MeshContactCaches& caches = state->caches;
  const MeshContactResults& results = state->results;
  // A node in contact keeps its retained slip; every other node's anchor is its
  // place at this configuration, which the committed pose gives.
  history.committed_X_AB = results.last_X_AB;
  for (std::int32_t i : history.kept_anchor_nodes) caches.anchor_index[i] = -1;
  history.kept_anchor_nodes.clear();
  history.kept_anchors_A.clear();
  if (history.has_committed) {
    history.kept_anchor_nodes = results.pressed_nodes;
    for (std::size_t k = 0; k < results.pressed_nodes.size(); ++k) {
      const std::int32_t i = results.pressed_nodes[k];
      caches.anchor_index[i] = std::int32_t(k);
      history.kept_anchors_A.push_back(results.y_A[i] - friction_law_.RetainSlip(results.slip_t_A[i]));
    }
  }
  history.has_committed = true;
  // The penalty is history as the multipliers are: the next sample starts at the
  // penalty this one needed (Wriggers 2006 sec. 6.3: a penalty raised until the
  // constraint holds). Reset to the initial penalty here, each sample repeated the
  // ramp, and the few updates at a low penalty cost 28 Newton iterations a sample
  // (docs/performance.md).
  // Permanent sets: the yielding nodes raise them.
  if (!normal_law_.HasPermanentSet()) return;
  std::vector<std::int32_t> points;
  std::vector<double> sets;
  CalcSetsAfterCommit(*state, &points, &sets);
  ReindexNodes(history.set_nodes, points, &caches.set_index);
  history.set_nodes = std::move(points);
  history.permanent_set = std::move(sets);
}

}  // namespace kneesim
