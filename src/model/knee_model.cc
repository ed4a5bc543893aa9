#include "kneesim/model/knee_model.h"

#include <cmath>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/implant/patellar_resurfacing.h"
#include "kneesim/implant/polyethylene_thickness.h"
#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {

// Points spread from medial to lateral: the ends for n >= 2, the midpoint for n = 1.
std::vector<Vector3> SpreadPoints(const AttachmentPair& pair, int n) {
  std::vector<Vector3> points;
  for (int k = 0; k < n; ++k) {
    const double w = n == 1 ? 0.5 : double(k) / (n - 1);
    points.push_back((1 - w) * pair.medial_G + w * pair.lateral_G);
  }
  return points;
}

TriangleMesh Shifted(TriangleMesh mesh, const Vector3& shift) {
  for (Vector3& v : mesh.vertices) v += shift;
  return mesh;
}

void RequirePositive(double value, const std::string& key) {
  if (!(value > 0)) {
    std::ostringstream s;
    s << "must be > 0, got " << value;
    throw InputError("parameters", key, s.str());
  }
}

// A quadriceps line's wrap (F, origin C): a cylinder about the flexion axis over which
// the line bends around the femur. Its radius is the articular surface's largest
// distance from the axis within 30 deg of anterior (the trochlea, from the flange to
// where it meets the condyles: the wrapped lines' tangent points lie there up to 120
// deg of flexion) and 3 mm either side of the line's attachment (its excursion with the
// patella's shift), so the line of action rests on the highest surface under it and
// never passes behind it. Measured: kneesim-uc-size4 36.8 and 36.7 mm (medial,
// lateral line), gc6-dm 38.6 and 41.2 mm.
WrapCylinder CalcTrochlearWrap(const TriangleMesh& femur_F, double line_x, double clearance,
                               const std::string& source) {
  constexpr double kStripHalfWidth = 3e-3, kSectorDeg = 30.0, kPi = 3.14159265358979323846;
  double radius = 0.0;
  for (const Vector3& v : femur_F.vertices) {
    if (std::abs(v.x() - line_x) > kStripHalfWidth || v.y() <= 0) continue;
    const double below_anterior = std::atan2(-v.z(), v.y()) * 180 / kPi;
    if (std::abs(below_anterior) > kSectorDeg) continue;
    radius = std::max(radius, std::hypot(v.y(), v.z()));
  }
  if (!(radius > 0)) {
    throw InputError(source, "femoral_component",
                     "no contact-surface vertex within 3 mm of a quadriceps line and 30 deg of anterior of the "
                     "flexion axis, for its wrap (set quadriceps.wrap = \"none\" to run without it)");
  }
  WrapCylinder wrap;
  wrap.p_axis = Vector3::Zero();
  wrap.axis = Vector3::UnitX();
  wrap.side = Vector3::UnitY();
  wrap.radius = radius + clearance;
  return wrap;
}

// The layer thickness h (m): the parameter where it is set (> 0), else the one
// measured from the part's body mesh.
double ChooseThickness(double parameter, std::optional<double> measured, const ImplantDescription& implant,
                       const std::string& part, const std::string& key) {
  if (parameter > 0) return parameter;
  if (!measured) {
    throw InputError(implant.source, part,
                     "has no body mesh through which to measure its polyethylene thickness for the compliant "
                     "contact law: set " + key);
  }
  return *measured;
}

// The implant with the patella the parameters choose (docs/patella.md); the implant
// itself for the default, resurfaced one.
ImplantDescription ChoosePatella(const ImplantDescription& implant, const PatellaParameters& p) {
  switch (p.kind) {
    case PatellaKind::kNative: return MakeNativePatellaImplant(implant, p.native);
    case PatellaKind::kNativeResurfaced:
      return ResurfaceNativePatella(implant, p.native, p.button_ml_offset, p.button_pd_offset).implant;
    case PatellaKind::kResurfaced: break;
  }
  return implant;
}

}  // namespace

RotationMatrix KneeModel::CalcFemurRotation(double flexion, double phi, double psi) {
  return RotZ(psi) * RotY(phi) * RotX(flexion);
}

KneeModel::KneeModel(const ImplantDescription& implant_in, const KneeParameters& parameters)
    : parameters_(parameters),
      implant_(ChoosePatella(PlaceComponents(implant_in, parameters.placement), parameters.patella)) {
  const ImplantDescription& implant = implant_;
  const ImplantLandmarks& L = implant.landmarks;
  const bool native = parameters.patella.kind == PatellaKind::kNative;
  for (const auto* part : {&implant.femoral_component, &implant.tibial_insert, &implant.patellar_button}) {
    if (part->contact_surface_G.triangle_count() == 0) {
      throw InputError(implant.source, part->name.empty() ? "part" : part->name,
                       "has no articular contact surface");
    }
  }
  RequirePositive(parameters.patellar_tendon.stiffness, "patellar_tendon.stiffness_N_per_mm");
  RequirePositive(parameters.collaterals.mcl_stiffness, "collaterals.mcl_stiffness_N_per_mm");
  RequirePositive(parameters.collaterals.lcl_stiffness, "collaterals.lcl_stiffness_N_per_mm");
  if (parameters.patellar_tendon.lines < 1) throw InputError("parameters", "patellar_tendon.lines", "must be >= 1");
  if (parameters.quadriceps.lines < 1) throw InputError("parameters", "quadriceps.lines", "must be >= 1");
  if (!(parameters.collaterals.medial_share > 0 && parameters.collaterals.medial_share < 1))
    throw InputError("parameters", "collaterals.medial_share", "must be in (0, 1)");
  if (!(parameters.contact.friction.coefficient >= 0))
    throw InputError("parameters", "contact.friction_coefficient", "must be >= 0");

  // Contact laws: the compliant ones take their stiffness from each part's
  // polyethylene layer, the insert's and the button's.
  NormalContactLaw insert_law = parameters.contact.law, button_law = parameters.contact.law;
  if (parameters.contact.law.kind != ContactLawKind::kAugmentedLagrangian) {
    if (!(parameters.contact.youngs_modulus > 0 && parameters.contact.poisson_ratio >= 0 &&
          parameters.contact.poisson_ratio < 0.5)) {
      throw InputError("parameters", "contact", "polyethylene E, nu out of range");
    }
    insert_thickness_ = ChooseThickness(parameters.contact.insert_thickness, CalcInsertThickness(implant),
                                        implant, "tibial_insert", "contact.insert_thickness_mm");
    // The button's own layer, measured on the implant as given: resurfacing a native
    // patella moves the button rigidly onto the cut, and its axis is no longer the
    // line from the patella's centre (a native point) to the dome.
    if (!native)
      button_thickness_ = ChooseThickness(parameters.contact.button_thickness, CalcButtonThickness(implant_in),
                                          implant_in, "patellar_button", "contact.button_thickness_mm");
    const double E = parameters.contact.youngs_modulus, nu = parameters.contact.poisson_ratio;
    insert_law.foundation_stiffness = NormalContactLaw::CalcFoundationStiffness(E, nu, insert_thickness_);
    if (!native) button_law.foundation_stiffness = NormalContactLaw::CalcFoundationStiffness(E, nu, button_thickness_);
  }
  if (native) {
    // The native patella's cartilage on the metal femoral component: a linear elastic
    // layer whatever the polyethylene's law (cartilage neither yields nor is rigid at
    // these loads), its springs standing on the cartilage (the patella's nodes).
    const CartilageParameters& c = parameters.patella.cartilage;
    if (!(c.youngs_modulus > 0 && c.poisson_ratio >= 0 && c.poisson_ratio < 0.5 && c.thickness > 0))
      throw InputError("parameters", "patella.native.cartilage_*", "cartilage E, nu, h out of range");
    button_law.kind = ContactLawKind::kElasticFoundation;
    button_thickness_ = c.thickness;
    button_law.foundation_stiffness =
        NormalContactLaw::CalcFoundationStiffness(c.youngs_modulus, c.poisson_ratio, c.thickness);
  }
  insert_law.Validate("parameters: contact (insert)");
  button_law.Validate("parameters: contact (button)");

  p_GC_ = L.p_GC;
  const Vector3 patella_shift(0, 0, parameters.patella.height_offset);
  const Vector3 p_GPo = L.patella_centre_G + patella_shift;
  X_GP_reference_ = RigidTransform::Identity();
  X_GP_reference_.translation() = p_GPo;

  // Meshes in body frames: F origin C, I origin O, P origin the patella centre.
  auto femur_surface_F = std::make_shared<MeshProximity>(
      Shifted(implant.femoral_component.contact_surface_G, -p_GC_));
  const TriangleMesh& insert_I = implant.tibial_insert.contact_surface_G;
  std::vector<int> regions(insert_I.vertex_count());
  for (std::size_t i = 0; i < regions.size(); ++i)
    regions[i] = insert_I.vertices[i].x() < 0 ? kMedialRegion : kLateralRegion;
  tibiofemoral_ = std::make_unique<MeshContactPair>(femur_surface_F, insert_I, insert_law,
                                                    parameters.contact.friction, regions);
  femur_vertex_scan_ = std::make_unique<const LowestVertexScan>(femur_surface_F->mesh().vertices);
  // Patello-femoral. Under the compliant laws the button carries the nodes, as the
  // insert does: the foundation's springs stand on the polyethylene, whose permanent
  // set then stays where the material yielded, and the femoral component is the
  // smooth rigid master. Under the rigid augmented Lagrangian the button is the master
  // and the femoral component carries the nodes: node forces act along the master's
  // normals, and a dome's normals all pass through its centre, so contact exerts no
  // moment about it whatever the pressure distribution, and the patella's rotations
  // about the dome centre (tilt in a congruent groove) are held by the tendons, as on
  // the real implant. With the femur as master, the nodes' frozen multipliers would
  // act along the groove's normals and, moving with the dome, give a spurious couple
  // that cancelled the tendons' weak restoring stiffness in tilt (measured: singular
  // Newton matrices). A foundation's pressure follows the gap, with no such couple.
  button_P_ = Shifted(implant.patellar_button.contact_surface_G, patella_shift - p_GPo);
  const TriangleMesh& button_P = button_P_;
  patellofemoral_nodes_on_button_ = native || parameters.contact.law.kind != ContactLawKind::kAugmentedLagrangian;
  if (patellofemoral_nodes_on_button_) {
    patellofemoral_ = std::make_unique<MeshContactPair>(femur_surface_F, button_P, button_law,
                                                        parameters.contact.friction);
  } else {
    patellofemoral_ = std::make_unique<MeshContactPair>(std::make_shared<MeshProximity>(button_P),
                                                        femur_surface_F->mesh(), button_law,
                                                        parameters.contact.friction);
  }

  // Tendon and ligament lines in body frames. The patellar tendon's reference length
  // is its length at the reference pose (including the height offset): slack-free
  // but unstrained in full extension.
  const int n_pt = parameters.patellar_tendon.lines;
  const auto tuberosity = SpreadPoints(L.tibial_tuberosity, n_pt);
  const auto distal_pole = SpreadPoints(L.patella_distal_pole, n_pt);
  for (int k = 0; k < n_pt; ++k) {
    TissueLine line{tuberosity[k], distal_pole[k] + patella_shift - p_GPo};
    patellar_tendon_.push_back(line);
    TensionSpring spring;
    spring.stiffness = parameters.patellar_tendon.stiffness / n_pt;
    spring.reference_length = (distal_pole[k] + patella_shift - tuberosity[k]).norm();
    pt_springs_.push_back(spring);
  }
  const int n_q = parameters.quadriceps.lines;
  const auto origin = SpreadPoints(L.quadriceps_origin, n_q);
  const auto proximal_pole = SpreadPoints(L.patella_proximal_pole, n_q);
  for (int k = 0; k < n_q; ++k) {
    quadriceps_.push_back({origin[k] - p_GC_, proximal_pole[k] + patella_shift - p_GPo});
  }
  if (parameters.quadriceps.wrap_over_trochlea) {
    for (const Vector3& pole : proximal_pole)
      quadriceps_wraps_F_.push_back(CalcTrochlearWrap(femur_surface_F->mesh(), pole.x() - p_GC_.x(),
                                                      parameters.quadriceps.wrap_clearance, implant.source));
  }
  mcl_ = {L.femoral_epicondyle_medial_G - p_GC_, L.tibial_mcl_attachment_G};
  lcl_ = {L.femoral_epicondyle_lateral_G - p_GC_, L.tibial_lcl_attachment_G};
}

WrappedPath KneeModel::CalcQuadricepsPath(int line_index, const RigidTransform& X_GF,
                                          const RigidTransform& X_GP) const {
  const TissueLine& line = quadriceps_.at(line_index);
  const Vector3 x_A = X_GF * line.p_A, x_B = X_GP * line.p_B;
  if (const WrapCylinder* wrap = quadriceps_wrap(line_index)) return CalcWrappedPath(wrap->Transformed(X_GF), x_A, x_B);
  return MakeStraightPath(x_A, x_B);
}

}  // namespace kneesim
