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
// The model (MeshContactPair) is immutable; everything that changes (multipliers,
// friction history, warm-start hints, per-node results) is in MeshContactState, so a
// step can be repeated or resumed from a saved state.

#include <cstdint>
#include <memory>
#include <vector>

#include "kneesim/geometry/mesh_proximity.h"
#include "kneesim/geometry/triangle_mesh.h"
#include "kneesim/mechanics/contact_law.h"
#include "kneesim/mechanics/friction_law.h"
#include "kneesim/mechanics/pair_wrench.h"
#include "kneesim/mechanics/point_force_sum.h"

namespace kneesim {

/// Summary of the contact forces over one region of nodes (e.g. a compartment).
struct ContactRegionSummary {
  Vector3 f_B_W = Vector3::Zero();  ///< total contact force on B, N, W
  double normal_force = 0.0;        ///< sum of p a, N
  double area = 0.0;                ///< area of nodes with p > 0, m^2
  double peak_pressure = 0.0;       ///< Pa
  Vector3 p_WCoP = Vector3::Zero();  ///< centre of pressure (p a weighted node positions), m, W
  double max_penetration = 0.0;     ///< m
  int active_nodes = 0;
};

/// Mutable state of one contact pair.
struct MeshContactState {
  // The culling's caches, per node slot (the nodes in cluster order, as the
  // evaluation visits them: MeshContactPair::slot_of_node):
  std::vector<std::int32_t> hint_triangle;   ///< warm start, -1 none
  /// m: the node carries no force while it stays within clearance - scale * reach
  /// of last_query_y_A (see EvaluateNode): its signed facet distance at the last
  /// query, or the master's distance bound where that culled it, less the smooth
  /// surface's offset from the facets (SmoothGapBound) and any boundary fade.
  std::vector<double> clearance;
  std::vector<Vector3> last_query_y_A;       ///< node position in A at the last query or bound, m
  // Per node:
  std::vector<double> multiplier;            ///< augmented-Lagrangian lambda_i, Pa
  double penalty_scale = 1.0;                ///< k_pen / initial k_pen in this sample's updates
  double max_multiplier = 0.0;               ///< max_i lambda_i, Pa (bounds every node's reach)
  std::vector<char> cluster_far;             ///< per node cluster: skipped at the last evaluation
  /// Per node cluster: every node was culled at the pose cluster_culled_X_AB[c] of B
  /// in A, each with at least cluster_spare_motion[c] (m) of motion to spare before
  /// it could need a query; negative: no such pose (see Evaluate).
  std::vector<RigidTransform> cluster_culled_X_AB;
  std::vector<double> cluster_spare_motion;
  RigidTransform last_X_AB = RigidTransform::Identity();  ///< pose of B in A at the last evaluation
  /// Friction slip is measured from each node's anchor: slip_anchor_A (A, m) for a
  /// node that kept slip at the last commit (anchor_kept), otherwise its place then,
  /// committed_X_AB * p_B (so a commit writes only the nodes in contact; elsewhere
  /// slip_anchor_A is stale, and a restore does not bring it back).
  std::vector<Vector3> slip_anchor_A;
  std::vector<char> anchor_kept;
  std::vector<std::int32_t> kept_anchor_nodes;  ///< the nodes with anchor_kept, ascending
  RigidTransform committed_X_AB = RigidTransform::Identity();
  bool has_committed = false;                ///< false: no slip history yet (no friction)
  // Results of the last evaluation, per node (pressure, slip and force are zero off the pressed nodes):
  std::vector<Vector3> y_A;        ///< node position in A, m (set for the pressed nodes only)
  std::vector<double> gap;         ///< signed gap g_i, m (out of reach: its facet distance or bound at its last query)
  std::vector<double> pressure;    ///< p_i, Pa
  std::vector<Vector3> slip_t_A;   ///< tangential friction slip u_t, m, A (0 if no friction)
  std::vector<Vector3> force_B_W;  ///< f_i on B, N, W
  /// The nodes with pressure > 0, ascending: what the sums over the contact visit
  /// (Summarise, the commit), a few hundred of some ten thousand nodes.
  std::vector<std::int32_t> pressed_nodes;
  ProximityCounters counters;
};

/// The part of a MeshContactState that is the contact's history: what a failed solve
/// must get back (multipliers, friction anchors), about a fifth of the state. The rest
/// is caches and the last evaluation's results.
/// Sparse where the state is: no multipliers while all are zero (the usual case,
/// in which the penetration tolerance holds without an update), and only the kept
/// anchors (an anchor is only read where kept).
struct MeshContactHistory {
  std::vector<double> multiplier;  ///< empty: every multiplier is zero
  double penalty_scale = 1.0;
  double max_multiplier = 0.0;
  std::vector<std::int32_t> kept_anchor_nodes;
  std::vector<Vector3> kept_anchors_A;  ///< slip_anchor_A of kept_anchor_nodes
  RigidTransform committed_X_AB = RigidTransform::Identity();
  bool has_committed = false;
};

MeshContactHistory CopyContactHistory(const MeshContactState& state);

/// Puts `history` back into `state`. The per-node caches stay: a hint is only a warm
/// start, and a clearance is a statement about the geometry (how far a node was from
/// the facets) that holds whatever the history. The whole-cluster culling is
/// forgotten, as its spare motions were measured against the multipliers' reach; so
/// the next evaluation visits every cluster in reach and rewrites its nodes' results
/// (until then they are the last evaluation's, at last_X_AB).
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
  /// grows by the law's penalty_growth (CommitConfiguration resets it). Returns the largest penetration of
  /// the last evaluation (m), which the caller compares with the tolerance.
  double UpdateMultipliers(MeshContactState* state) const;

  /// Largest penetration of the last evaluation, m.
  double CalcMaxPenetration(const MeshContactState& state) const;

  /// Makes the last evaluated configuration the reference of the friction slip:
  /// each node's anchor moves to its position less the slip it retains
  /// (FrictionLaw::RetainSlip); nodes out of contact keep no slip.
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
