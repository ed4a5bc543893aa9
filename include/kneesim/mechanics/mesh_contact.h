#pragma once
// Frictional contact between two rigid triangle meshes, node-to-surface.
//
// Body A carries the master surface (a MeshProximity in A's frame); body B carries
// the contact nodes: the vertices of its articular mesh, each with the lumped area
// a_i (a third of the area of each adjacent triangle). For node i at y_i (its
// position in A's frame) the closest point on A's facets locates it on the smooth
// surface through them (MeshProximity::CalcSmoothSurface), which gives the signed
// gap g_i and the outward normal n_i: measured to the facets, gaps of congruent
// curved surfaces would ripple by the chord sag as they slide, and forces along the
// facet normals would kink at every edge;
// the penetration is delta_i = -g_i. The node carries
//
//   f_i = p(delta_i, lambda_i) a_i n_i  +  f_t,i      (force on B, in A's frame)
//
// with p from the NormalContactLaw and f_t from the FrictionLaw acting on the slip
// of the node over A since the last committed configuration; the reaction -f_i acts
// on A at the same point (Newton's third law, no spurious couple). Nodes whose closest
// point lies on the boundary of an open master patch see the surface continued by its
// tangent plane there, and their force fades out over 1 mm beyond it (so a node
// crossing the boundary meets no jump).
//
// The model (MeshContactPair) is immutable; everything that changes is in
// MeshContactState, in three parts: the history (multipliers, friction anchors,
// permanent sets), the caches (warm starts, culling bounds) and the last evaluation's
// results; so a step can be repeated from a snapshot of the history, or resumed
// from a saved state.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "kneesim/common/field_list.h"
#include "kneesim/geometry/mesh_proximity.h"
#include "kneesim/geometry/triangle_mesh.h"
#include "kneesim/mechanics/contact_law.h"
#include "kneesim/mechanics/friction_law.h"
#include "kneesim/mechanics/pair_wrench.h"
#include "kneesim/mechanics/point_force_sum.h"

namespace kneesim {

/// Summary of the contact forces over one region of nodes (e.g. a compartment).
struct ContactRegionSummary {
  Vector3 f_on_B_W = Vector3::Zero();  ///< total contact force on B (the node body), N, W
  double normal_force = 0.0;        ///< sum of p a, N
  double area = 0.0;                ///< area of nodes with p > 0, m^2
  double peak_pressure = 0.0;       ///< Pa
  Vector3 p_WCoP = Vector3::Zero();  ///< centre of pressure (p a weighted node positions), m, W
  double max_penetration = 0.0;     ///< m
  int active_nodes = 0;
  /// Area of the nodes that carry a permanent set (elastoplastic law), committed or
  /// from this evaluation, m^2: what has yielded so far in the cycle.
  double yielded_area = 0.0;
  double max_permanent_set = 0.0;   ///< largest permanent set s_i of the region, m
};

/// The contact's history: what the next sample inherits from the last, and so what a
/// failed solve must get back (KneeStateSnapshot copies it whole) and a checkpoint
/// saves. Sparse, as the contact is, so that a copy costs little: no multipliers
/// while all are zero (the usual case: the penetration tolerance holds without an
/// update), and anchors and permanent sets only for the nodes that have them.
struct MeshContactHistory {
  /// Augmented-Lagrangian multiplier lambda_i per node, Pa; empty: every one is zero.
  std::vector<double> multiplier;
  /// k_pen / initial k_pen, >= 1: raised by the updates, kept from sample to sample.
  double penalty_scale = 1.0;
  double max_multiplier = 0.0;  ///< max_i lambda_i, Pa (bounds every node's reach)
  /// Friction slip is measured from each node's anchor: kept_anchors_A[k] (A, m) for
  /// the node kept_anchor_nodes[k] (ascending), the nodes that kept slip at the last
  /// commit; for every other node its place then, committed_X_AB * p_B.
  std::vector<std::int32_t> kept_anchor_nodes;
  std::vector<Vector3> kept_anchors_A;
  RigidTransform committed_X_AB = RigidTransform::Identity();
  bool has_committed = false;  ///< false: no slip history yet (no friction)
  /// Elastoplastic foundation: the permanent set s (m, >= 0) of the nodes
  /// set_nodes[k] (ascending) that have yielded; every other node has none. (The
  /// nodes are on the polyethylene, so the dent stays where the material is.)
  std::vector<std::int32_t> set_nodes;
  std::vector<double> permanent_set;

  /// The one list of the fields (v(&field) for each: the checkpoint's); checked to
  /// name every field (ListsEveryField, kneesim/common/field_list.h).
  template <class Visitor>
  static constexpr void VisitFields(Visitor&& v) {
    v(&MeshContactHistory::multiplier), v(&MeshContactHistory::penalty_scale),
    v(&MeshContactHistory::max_multiplier), v(&MeshContactHistory::kept_anchor_nodes),
    v(&MeshContactHistory::kept_anchors_A), v(&MeshContactHistory::committed_X_AB),
    v(&MeshContactHistory::has_committed), v(&MeshContactHistory::set_nodes),
    v(&MeshContactHistory::permanent_set);
  }
};

/// The contact's caches, private to MeshContactPair: warm starts and culling bounds
/// that spare work and are true whatever the history (a restore keeps them), and
/// per-node indexes into the sparse history. Results depend on them in one way
/// only: a warm-started closest-point walk and a global query can return different
/// but equally close points, which changes results in the last digits; so a
/// checkpoint saves the caches too, and a resumed run is byte-identical to one not
/// interrupted.
struct MeshContactCaches {
  // Per node slot (the nodes in cluster order, as the evaluation visits them:
  // MeshContactPair::slot_of_node):
  std::vector<std::int32_t> hint_triangle;  ///< warm start, -1 none
  /// m: the node carries no force while it stays within clearance - scale * reach
  /// of last_query_y_A (see EvaluateNode): its signed facet distance at the last
  /// query, or the master's distance bound where that culled it, less the smooth
  /// surface's offset from the facets (SmoothGapBound) and any boundary fade.
  std::vector<double> clearance;
  std::vector<Vector3> last_query_y_A;  ///< node position in A at the last query or bound, m
  /// Per node cluster: skipped at the last evaluation.
  std::vector<char> cluster_far;
  /// Per node cluster: every node was culled at the pose cluster_culled_X_AB[c] of B
  /// in A, each with at least cluster_spare_motion[c] (m) of motion to spare before
  /// it could need a query; negative: no such pose (see Evaluate).
  std::vector<RigidTransform> cluster_culled_X_AB;
  std::vector<double> cluster_spare_motion;
  /// Per node: where its entry is in the history's kept anchors and permanent sets,
  /// -1 none (kept in step with the history by the commit and a restore).
  std::vector<std::int32_t> anchor_index;
  std::vector<std::int32_t> set_index;

  template <class Visitor>
  static constexpr void VisitFields(Visitor&& v) {
    v(&MeshContactCaches::hint_triangle), v(&MeshContactCaches::clearance),
    v(&MeshContactCaches::last_query_y_A), v(&MeshContactCaches::cluster_far),
    v(&MeshContactCaches::cluster_culled_X_AB), v(&MeshContactCaches::cluster_spare_motion),
    v(&MeshContactCaches::anchor_index), v(&MeshContactCaches::set_index);
  }
};

/// The results of the last evaluation, per node. Pressure, slip, force and the trial
/// set are zero off the pressed nodes.
struct MeshContactResults {
  RigidTransform last_X_AB = RigidTransform::Identity();  ///< pose of B in A at the last evaluation
  std::vector<Vector3> y_A;        ///< node position in A, m (set for the pressed nodes only)
  std::vector<double> gap;         ///< signed gap g_i, m (out of reach: its facet distance or bound at its last query)
  std::vector<double> pressure;    ///< p_i, Pa
  std::vector<Vector3> slip_t_A;   ///< tangential friction slip u_t, m, A (0 if no friction)
  std::vector<Vector3> force_B_W;  ///< f_i on B, N, W
  /// Elastoplastic law: the permanent set s_i that the node's yielding at this
  /// evaluation leaves, m; 0 where it does not yield.
  std::vector<double> trial_set;
  /// The nodes with pressure > 0, ascending: what the sums over the contact visit
  /// (Summarise, the commit), a few hundred of some ten thousand nodes.
  std::vector<std::int32_t> pressed_nodes;
  ProximityCounters counters;  ///< queries since the state was made (diagnostics)

  template <class Visitor>
  static constexpr void VisitFields(Visitor&& v) {
    v(&MeshContactResults::last_X_AB), v(&MeshContactResults::y_A), v(&MeshContactResults::gap),
    v(&MeshContactResults::pressure), v(&MeshContactResults::slip_t_A), v(&MeshContactResults::force_B_W),
    v(&MeshContactResults::trial_set), v(&MeshContactResults::pressed_nodes),
    v(&MeshContactResults::counters);
  }
};

/// Mutable state of one contact pair: its history, its caches and its last results.
struct MeshContactState {
  MeshContactHistory history;
  MeshContactCaches caches;
  MeshContactResults results;

  template <class Visitor>
  static constexpr void VisitFields(Visitor&& v) {
    v(&MeshContactState::history), v(&MeshContactState::caches), v(&MeshContactState::results);
  }
};
static_assert(ListsEveryField<MeshContactHistory>() && ListsEveryField<MeshContactCaches>() &&
                  ListsEveryField<MeshContactResults>() && ListsEveryField<MeshContactState>(),
              "a contact state's field list misses a field");

/// Puts `history` back into `state`: the history whole, and the caches' indexes into
/// it. The culling caches stay: a hint is only a warm start, and a clearance is a
/// statement about the geometry (how far a node was from the facets) that holds
/// whatever the history. The whole-cluster culling is forgotten, as its spare motions
/// were measured against the multipliers' reach; so the next evaluation visits every
/// cluster in reach and rewrites its nodes' results (until then they are the last
/// evaluation's, at last_X_AB).
void RestoreContactHistory(const MeshContactHistory& history, MeshContactState* state);

class MeshContactPair {
 public:
  /// `master_A`: A's surface in A's frame. `nodes_B`: B's articular mesh in B's frame
  /// (its vertices become the nodes). `node_region`: region id per vertex (e.g. 0
  /// medial, 1 lateral), or empty for one region.
  MeshContactPair(std::shared_ptr<const MeshProximity> master_A, const TriangleMesh& nodes_B,
                  NormalContactLaw normal_law, FrictionLaw friction_law,
                  std::vector<int> node_region = {});

  const MeshProximity& master() const { return *master_; }
  int node_count() const { return int(p_BN_.size()); }
  int region_count() const { return region_count_; }
  const std::vector<Vector3>& node_positions_B() const { return p_BN_; }
  const std::vector<double>& node_areas() const { return node_area_; }
  const NormalContactLaw& normal_law() const { return normal_law_; }
  /// Where node i's culling caches are in a MeshContactState (its slot).
  int slot_of_node(int i) const { return slot_of_node_[i]; }
  const FrictionLaw& friction_law() const { return friction_law_; }

  /// The permanent set of each node, m: the committed history, raised by the last
  /// evaluation's trial sets (what a commit now would keep).
  std::vector<double> CalcPermanentSets(const MeshContactState& state) const;

  /// A state sized for this pair, with no history.
  MeshContactState MakeState() const;

  /// Evaluates all node forces for poses X_WA, X_WB (origins o_A, o_B are the
  /// translations of the poses) and adds the pair's wrench, and its stiffness if
  /// `with_stiffness`, to `pair`. Per-node results go to `state`.
  void Evaluate(const RigidTransform& X_WA, const RigidTransform& X_WB, MeshContactState* state,
                PairWrench* pair, bool with_stiffness) const;

  /// Sums the last evaluation per region (size region_count()).
  std::vector<ContactRegionSummary> Summarise(const RigidTransform& X_WA,
                                              const MeshContactState& state) const;

  /// Augmented-Lagrangian (Uzawa) update after an equilibrium solve:
  /// lambda_i <- p_i = max(0, lambda_i + k_pen delta_i) (onset-smoothed), and k_pen
  /// grows by the law's penalty_growth up to its max_penalty_growth (and stays there
  /// for the next samples: it is history). Returns the largest penetration of
  /// the last evaluation (m), which the caller compares with the tolerance.
  double UpdateMultipliers(MeshContactState* state) const;

  /// Largest penetration of the last evaluation, m.
  double CalcMaxPenetration(const MeshContactState& state) const;

  /// Makes the last evaluated configuration the history's: each node's friction
  /// anchor moves to its position less the slip it retains (FrictionLaw::RetainSlip),
  /// nodes out of contact keep no slip, and each yielding node keeps its trial set
  /// as its permanent set.
  void CommitConfiguration(MeshContactState* state) const;

 private:
  // What every node's evaluation shares.
  struct NodeContext {
    RigidTransform X_WA, X_AB;
    Matrix3 R_WA;
    Vector3 o_A, o_B;
    bool friction = false, with_stiffness = false;
    NormalContactLaw normal_law;  // with this sample's penalty
    bool all_multipliers_zero = false;
    double zero_multiplier_reach = 0.0;         // m: a zero multiplier's, at this penalty
    double widest_zero_multiplier_reach = 0.0;  // m: at the sample's first penalty
  };
  /// Adds the force of the node in `slot` to `forces`. Returns how far the node may move from here
  /// and stay culled (m), or a negative number if it was queried.
  double EvaluateNode(int slot, const NodeContext& ctx, MeshContactState* state, PointForceSum* forces) const;
  /// The reach (m) against which a culled node's spare motion is measured: at the
  /// sample's first penalty, the widest.
  double CalcWidestReach(double multiplier, const NodeContext& ctx) const;
  /// The culling of EvaluateNode beyond the ball of a node's clearance: the spare
  /// motion (m) of a node at `y` (A), `moved` from its last query, that the master's
  /// distance bound keeps out of `reach`; nothing if it must be queried.
  std::optional<double> CullByDistanceBound(int slot, const Vector3& y, double moved, double multiplier, double reach,
                                            const NodeContext& ctx, MeshContactState* state) const;
  /// The contact law of EvaluateNode for a queried node at `y` with closest point
  /// `cp`: its gap on the smooth surface, the boundary fade, the normal and friction
  /// forces and their stiffness, added to `forces` and written to its results.
  void AddNodeForce(int slot, const Vector3& y, const ClosestPoint& cp, bool boundary, double offset,
                    double multiplier, const NodeContext& ctx, MeshContactState* state, PointForceSum* forces) const;
  /// The history's sparse permanent sets raised by the last evaluation's trial sets,
  /// ascending by node (what CommitConfiguration keeps and Summarise reports).
  void CalcSetsAfterCommit(const MeshContactState& state, std::vector<std::int32_t>* nodes,
                           std::vector<double>* sets) const;

  std::shared_ptr<const MeshProximity> master_;
  std::vector<Vector3> p_BN_;      // node positions in B, m
  std::vector<double> node_area_;  // m^2
  std::vector<int> node_region_;
  int region_count_ = 1;
  NormalContactLaw normal_law_;
  FrictionLaw friction_law_;
  // Broad phase: nodes in clusters (CSR) with bounding spheres in B, and the master's
  // bounding box in A; a cluster whose sphere is farther from the box than any
  // node's reach is skipped as a whole. Within a cluster a node is culled while its
  // last distance, or the master's distance bound, keeps it out of reach
  // (EvaluateNode); a cluster all of whose nodes were culled is skipped as a whole
  // while it has moved less than their smallest spare motion.
  std::vector<Vector3> cluster_centre_B_;
  std::vector<double> cluster_radius_;
  std::vector<int> cluster_offsets_, cluster_nodes_;  // cluster_nodes_[slot]: the node in that slot
  std::vector<Vector3> cluster_node_positions_B_;     // per slot: the node's p_BN_ (read in turn)
  std::vector<int> slot_of_node_;
  Vector3 master_box_centre_A_ = Vector3::Zero(), master_box_half_A_ = Vector3::Zero();
};

}  // namespace kneesim
