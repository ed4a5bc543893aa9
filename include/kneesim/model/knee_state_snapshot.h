#pragma once
// What a solve that fails, or a shooting pass that starts again, returns to.

#include "kneesim/mechanics/mesh_contact.h"
#include "kneesim/model/knee_state.h"

namespace kneesim {

/// A KneeState without its contact pairs' per-node caches and results: the
/// configuration, velocities, calibration, the split's lags and each pair's history
/// (MeshContactHistory). Taking one copies about a fifth of what a KneeState copy
/// does; restoring one keeps the caches, which stay true (RestoreContactHistory).
class KneeStateSnapshot {
 public:
  explicit KneeStateSnapshot(const KneeState& state);

  void RestoreTo(KneeState* state) const;

  const KneeConfiguration& q() const { return shell_.q; }
  const KneeConfiguration& q_before() const { return shell_.q_before; }

 private:
  KneeState shell_;  // every field but the contact states, which are left empty
  MeshContactHistory tibiofemoral_, patellofemoral_;
};

}  // namespace kneesim
