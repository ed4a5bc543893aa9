#include "kneesim/model/knee_state_snapshot.h"

#include <utility>

namespace kneesim {

KneeStateSnapshot::KneeStateSnapshot(const KneeState& state)
    : tibiofemoral_(CopyContactHistory(state.tibiofemoral)),
      patellofemoral_(CopyContactHistory(state.patellofemoral)) {
  // Field by field, so that the contact states' per-node data is not copied; a field
  // added to KneeState must be added here (the size check below is a reminder).
  static_assert(sizeof(KneeState) == 2080, "KneeState changed: copy its new field here");
  shell_.q = state.q;
  shell_.velocity = state.velocity;
  shell_.q_before = state.q_before;
  shell_.mcl_reference_length = state.mcl_reference_length;
  shell_.lcl_reference_length = state.lcl_reference_length;
  shell_.collaterals_calibrated = state.collaterals_calibrated;
  shell_.f_collaterals_on_insert = state.f_collaterals_on_insert;
  shell_.pt_direction = state.pt_direction;
  shell_.solved_samples = state.solved_samples;
  shell_.R_FP_reference = state.R_FP_reference;
  shell_.p_FP_reference = state.p_FP_reference;
  shell_.kinematic_reference_set = state.kinematic_reference_set;
}

void KneeStateSnapshot::RestoreTo(KneeState* state) const {
  MeshContactState tibiofemoral = std::move(state->tibiofemoral);
  MeshContactState patellofemoral = std::move(state->patellofemoral);
  *state = shell_;
  state->tibiofemoral = std::move(tibiofemoral);
  state->patellofemoral = std::move(patellofemoral);
  RestoreContactHistory(tibiofemoral_, &state->tibiofemoral);
  RestoreContactHistory(patellofemoral_, &state->patellofemoral);
}

}  // namespace kneesim
