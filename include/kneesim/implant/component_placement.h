#pragma once
// Surgical placement and soft-tissue attachments as parameters: the implant as given,
// re-placed before a run (docs/configuration.md, "placement" and "attachments").
//
// Everything is in G at the reference pose (full extension), where the femur's, the
// tibia's and the patella's frames are aligned with G (x lateral, y anterior,
// z proximal; a right knee), so an offset in G is an offset in the frame of the body
// the point belongs to.
//
// - The femoral component turns about the centre of rotation C, by
//   R = Rz(internal) Ry(varus_valgus) Rx(flexion), the sequence of the femur's own
//   pose (R_GF = Rz(psi) Ry(phi) Rx(theta)), then moves by its translation. The
//   femur's landmarks (epicondyles, quadriceps origins) and C stay: they are the
//   bone's.
// - The insert tilts about the lateral axis through O by its posterior slope (+: the
//   articular surface falls posteriorly, RotX(+slope)), then moves medio-laterally and
//   antero-posteriorly; its dwell points go with it, the tibia's attachments stay.
// - Each attachment point moves by its offset.
// A placement that makes a placement check fail that the implant as given passes is
// refused before any solve, naming the keys that are set and the check.

#include "kneesim/implant/implant_description.h"

namespace kneesim {

struct ComponentPlacement {
  // Femoral component, about C: rad; translation: m, G.
  double femoral_flexion = 0.0;
  double femoral_varus_valgus = 0.0;
  double femoral_internal_rotation = 0.0;
  Vector3 femoral_translation = Vector3::Zero();
  // Tibial insert: rad; m.
  double insert_posterior_slope = 0.0;
  double insert_ml_offset = 0.0;
  double insert_ap_offset = 0.0;
  // Attachment offsets, m, G (= the body's frame at the reference pose).
  Vector3 patellar_tendon_tibial_offset = Vector3::Zero();    ///< both tuberosity points
  Vector3 patellar_tendon_patellar_offset = Vector3::Zero();  ///< both distal-pole points
  Vector3 quadriceps_medial_origin_offset = Vector3::Zero();
  Vector3 quadriceps_lateral_origin_offset = Vector3::Zero();
  Vector3 mcl_femoral_offset = Vector3::Zero();
  Vector3 mcl_tibial_offset = Vector3::Zero();
  Vector3 lcl_femoral_offset = Vector3::Zero();
  Vector3 lcl_tibial_offset = Vector3::Zero();

  /// True when every value is at its default (the implant as given).
  bool IsIdentity() const;
};

/// `implant` with its components placed and its attachments moved as `placement`
/// says; `implant` itself when the placement is the identity.
ImplantDescription PlaceComponents(const ImplantDescription& implant, const ComponentPlacement& placement);

}  // namespace kneesim
