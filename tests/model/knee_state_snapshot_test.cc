// The snapshot a failed solve returns to (include/kneesim/model/knee_state_snapshot.h):
// every field of the state and each contact's history come back exactly, the caches'
// indexes follow the restored history, and the culling caches stay.

#include "kneesim/model/knee_state_snapshot.h"

#include <catch2/catch.hpp>

namespace kneesim {
namespace {

constexpr int kNodes = 10;

// A contact state with history in every field and caches sized for kNodes nodes, its
// indexes consistent with the history.
MeshContactState MakeContactState(double scale) {
  MeshContactState s;
  s.history.multiplier.assign(kNodes, 0.0);
  s.history.multiplier[2] = 1.5e6 * scale;
  s.history.penalty_scale = 2.0 * scale;
  s.history.max_multiplier = 1.5e6 * scale;
  s.history.kept_anchor_nodes = {1, 4};
  s.history.kept_anchors_A = {Vector3(0.01, 0.0, 0.0) * scale, Vector3(0.0, 0.02, 0.0) * scale};
  s.history.committed_X_AB = RigidTransform(Eigen::Translation3d(0.0, 0.0, 0.001 * scale));
  s.history.has_committed = true;
  s.history.set_nodes = {3, 7};
  s.history.permanent_set = {2e-5 * scale, 5e-6 * scale};
  s.caches.hint_triangle.assign(kNodes, 5);
  s.caches.clearance.assign(kNodes, 1e-3);
  s.caches.cluster_spare_motion.assign(2, 4e-4);
  s.caches.anchor_index.assign(kNodes, -1);
  s.caches.anchor_index[1] = 0, s.caches.anchor_index[4] = 1;
  s.caches.set_index.assign(kNodes, -1);
  s.caches.set_index[3] = 0, s.caches.set_index[7] = 1;
  return s;
}

void CheckSameHistory(const MeshContactHistory& a, const MeshContactHistory& b) {
  CHECK(a.multiplier == b.multiplier);
  CHECK(a.penalty_scale == b.penalty_scale);
  CHECK(a.max_multiplier == b.max_multiplier);
  CHECK(a.kept_anchor_nodes == b.kept_anchor_nodes);
  CHECK(a.kept_anchors_A == b.kept_anchors_A);
  CHECK(a.committed_X_AB.matrix() == b.committed_X_AB.matrix());
  CHECK(a.has_committed == b.has_committed);
  CHECK(a.set_nodes == b.set_nodes);
  CHECK(a.permanent_set == b.permanent_set);
}

TEST_CASE("KneeStateSnapshot: a restore brings back every field and each contact's history") {
  KneeState state;
  state.q.flexion = 0.7;
  state.q_before.flexion = 0.69;
  state.tibiofemoral = MakeContactState(1.0);
  state.patellofemoral = MakeContactState(3.0);
  state.mcl_reference_length = 0.081;
  state.collaterals_calibrated = true;
  state.pt_direction = Vector3(0.1, -0.3, 0.95).normalized();
  state.solved_samples = 41;
  const KneeState original = state;
  const KneeStateSnapshot snapshot(state);
  CHECK(snapshot.q().flexion == 0.7);

  // A failed solve: everything moves on, nodes yield and anchor elsewhere, and the
  // caches learn new hints.
  state.q.flexion = 0.75;
  state.solved_samples = 42;
  state.mcl_reference_length = 0.0;
  state.pt_direction = Vector3::UnitZ();
  state.tibiofemoral.history.set_nodes = {0, 3, 9};
  state.tibiofemoral.history.permanent_set = {1e-6, 3e-5, 1e-6};
  state.tibiofemoral.caches.set_index[0] = 0, state.tibiofemoral.caches.set_index[3] = 1;
  state.tibiofemoral.caches.set_index[7] = -1, state.tibiofemoral.caches.set_index[9] = 2;
  state.tibiofemoral.history.kept_anchor_nodes = {6};
  state.tibiofemoral.history.kept_anchors_A = {Vector3::Ones()};
  state.tibiofemoral.caches.anchor_index.assign(kNodes, -1);
  state.tibiofemoral.caches.anchor_index[6] = 0;
  state.tibiofemoral.history.multiplier[2] = 9e6;
  state.tibiofemoral.caches.hint_triangle[4] = 11;

  snapshot.RestoreTo(&state);
  CHECK(state.q.flexion == 0.7);
  CHECK(state.q_before.flexion == 0.69);
  CHECK(state.solved_samples == 41);
  CHECK(state.mcl_reference_length == 0.081);
  CHECK(state.pt_direction == original.pt_direction);
  CheckSameHistory(state.tibiofemoral.history, original.tibiofemoral.history);
  CheckSameHistory(state.patellofemoral.history, original.patellofemoral.history);
  // The indexes into the history follow it back.
  CHECK(state.tibiofemoral.caches.set_index == original.tibiofemoral.caches.set_index);
  CHECK(state.tibiofemoral.caches.anchor_index == original.tibiofemoral.caches.anchor_index);
  // A hint is a warm start that holds whatever the history: it stays. Whole-cluster
  // culling was measured against the multipliers' reach: it is forgotten.
  CHECK(state.tibiofemoral.caches.hint_triangle[4] == 11);
  CHECK(state.tibiofemoral.caches.cluster_spare_motion == std::vector<double>{-1.0, -1.0});
}

}  // namespace
}  // namespace kneesim
