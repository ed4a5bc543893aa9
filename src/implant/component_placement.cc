#include "kneesim/implant/component_placement.h"

#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {

// The rigid motion that turns by R about `centre`, then moves by `translation`.
RigidTransform MotionAbout(const Vector3& centre, const RotationMatrix& R, const Vector3& translation) {
  RigidTransform X = RigidTransform::Identity();
  X.linear() = R;
  X.translation() = centre + translation - R * centre;
  return X;
}

void MovePart(ImplantPart* part, const RigidTransform& X) {
  part->contact_surface_G.Transform(X);
  part->body_G.Transform(X);
}

}  // namespace

bool ComponentPlacement::IsIdentity() const {
  const double angles[] = {femoral_flexion, femoral_varus_valgus, femoral_internal_rotation,
                           insert_posterior_slope, insert_ml_offset, insert_ap_offset};
  for (double a : angles)
    if (a != 0.0) return false;
  const Vector3* offsets[] = {&femoral_translation,        &patellar_tendon_tibial_offset,
                              &patellar_tendon_patellar_offset, &quadriceps_medial_origin_offset,
                              &quadriceps_lateral_origin_offset, &mcl_femoral_offset,
                              &mcl_tibial_offset,          &lcl_femoral_offset,
                              &lcl_tibial_offset};
  for (const Vector3* v : offsets)
    if (!v->isZero(0.0)) return false;
  return true;
}

ImplantDescription PlaceComponents(const ImplantDescription& implant, const ComponentPlacement& p) {
  if (p.IsIdentity()) return implant;
  ImplantDescription placed = implant;
  ImplantLandmarks& L = placed.landmarks;

  const RotationMatrix R_femoral =
      RotZ(p.femoral_internal_rotation) * RotY(p.femoral_varus_valgus) * RotX(p.femoral_flexion);
  MovePart(&placed.femoral_component, MotionAbout(L.p_GC, R_femoral, p.femoral_translation));

  // O, the origin of G, is the midpoint of the dwell points.
  const RigidTransform X_insert =
      MotionAbout(Vector3::Zero(), RotX(p.insert_posterior_slope), Vector3(p.insert_ml_offset, p.insert_ap_offset, 0));
  MovePart(&placed.tibial_insert, X_insert);
  L.dwell_point_medial_G = X_insert * L.dwell_point_medial_G;
  L.dwell_point_lateral_G = X_insert * L.dwell_point_lateral_G;

  auto move_pair = [](AttachmentPair* pair, const Vector3& offset) {
    pair->medial_G += offset;
    pair->lateral_G += offset;
  };
  move_pair(&L.tibial_tuberosity, p.patellar_tendon_tibial_offset);
  move_pair(&L.patella_distal_pole, p.patellar_tendon_patellar_offset);
  L.quadriceps_origin.medial_G += p.quadriceps_medial_origin_offset;
  L.quadriceps_origin.lateral_G += p.quadriceps_lateral_origin_offset;
  L.femoral_epicondyle_medial_G += p.mcl_femoral_offset;
  L.tibial_mcl_attachment_G += p.mcl_tibial_offset;
  L.femoral_epicondyle_lateral_G += p.lcl_femoral_offset;
  L.tibial_lcl_attachment_G += p.lcl_tibial_offset;
  return placed;
}

}  // namespace kneesim
