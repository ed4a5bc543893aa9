#include "kneesim/implant/patellar_resurfacing.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/geometry/mesh_proximity.h"
#include "kneesim/geometry/plane_cut.h"
#include "kneesim/implant/native_patella_mesh.h"
#include "kneesim/implant/polyethylene_thickness.h"

namespace kneesim {
namespace {

TriangleMesh Moved(TriangleMesh mesh, const Vector3& shift) {
  for (Vector3& v : mesh.vertices) v += shift;
  return mesh;
}

AttachmentPair Moved(AttachmentPair pair, const Vector3& shift) {
  pair.medial_G += shift;
  pair.lateral_G += shift;
  return pair;
}

// The move along y (m) after which `surface_G` just touches the femoral component:
// the least signed distance of its vertices to the femur's surface (within 20 mm, off
// the surface's rim) becomes zero. Distances follow the surface normal, which in the
// trochlea is nearly y, so a few fixed-point steps converge.
double CalcSeatShiftY(const MeshProximity& femur, const TriangleMesh& surface_G, const std::string& source) {
  double shift = 0.0;
  for (int step = 0; step < 30; ++step) {
    double least = INFINITY;
    for (const Vector3& v : surface_G.vertices) {
      const Vector3 p = v + Vector3(0, shift, 0);
      const ClosestPoint q = femur.FindClosestPoint(p, -1);
      if (std::abs(q.signed_distance) > 0.02 || femur.IsBoundaryFeature(q.triangle, q.feature)) continue;
      least = std::min(least, q.signed_distance);
    }
    if (!std::isfinite(least))
      throw InputError(source, "patella",
                       "the patella's articular surface is nowhere within 20 mm of the femoral component at full "
                       "extension: it cannot be seated on the trochlea");
    shift -= least;
    if (std::abs(least) < 1e-8) break;
  }
  return shift;
}

struct PlacedNative {
  NativePatella native;
  Vector3 p_GN = Vector3::Zero();  // frame N's origin in G (N parallel to G)
};

PlacedNative PlaceNative(const ImplantDescription& implant, const NativePatellaParameters& p,
                         const MeshProximity& femur) {
  const ImplantLandmarks& L = implant.landmarks;
  const double spread = (L.patella_distal_pole.lateral_G - L.patella_distal_pole.medial_G).norm();
  PlacedNative placed;
  placed.native = MakeNativePatella(p, spread);  // parametric, or from patella.native.mesh
  const TriangleMesh& button = implant.patellar_button.contact_surface_G;
  if (button.vertex_count() == 0)
    throw InputError(implant.source, "patellar_button", "has no contact surface to place the native patella at");
  Vector3 apex = button.vertices.front();
  for (const Vector3& v : button.vertices)
    if (v.y() < apex.y()) apex = v;
  placed.p_GN = apex - placed.native.ridge_apex_N;
  placed.p_GN.y() += CalcSeatShiftY(femur, Moved(placed.native.articular_surface_N, placed.p_GN), implant.source);
  return placed;
}

std::unique_ptr<MeshProximity> MakeFemur(const ImplantDescription& implant) {
  if (implant.femoral_component.contact_surface_G.triangle_count() == 0)
    throw InputError(implant.source, "femoral_component", "has no articular contact surface");
  return std::make_unique<MeshProximity>(implant.femoral_component.contact_surface_G);
}

}  // namespace

ImplantDescription MakeNativePatellaImplant(const ImplantDescription& implant, const NativePatellaParameters& p) {
  const auto femur = MakeFemur(implant);
  const PlacedNative placed = PlaceNative(implant, p, *femur);
  ImplantDescription out = implant;
  out.patellar_button.name = "native_patella";
  out.patellar_button.contact_surface_G = Moved(placed.native.articular_surface_N, placed.p_GN);
  out.patellar_button.body_G = Moved(placed.native.body_N, placed.p_GN);
  out.patella_bone = ImplantPart{};
  out.landmarks.patella_distal_pole = Moved(placed.native.distal_pole_N, placed.p_GN);
  out.landmarks.patella_proximal_pole = Moved(placed.native.proximal_pole_N, placed.p_GN);
  out.landmarks.patella_centre_G = placed.p_GN;
  return out;
}

PatellarResurfacing ResurfaceNativePatella(const ImplantDescription& implant, const NativePatellaParameters& p,
                                           double ml_offset, double pd_offset) {
  const ImplantPart& button = implant.patellar_button;
  if (button.body_G.triangle_count() == 0 || button.contact_surface_G.vertex_count() == 0)
    throw InputError(implant.source, "patellar_button", "has no body mesh: the resurfacing needs the whole button");
  const auto femur = MakeFemur(implant);
  const PlacedNative placed = PlaceNative(implant, p, *femur);
  PatellarResurfacing out;
  out.native_body_G = Moved(placed.native.body_N, placed.p_GN);
  // The button: apex, base plane, thickness along y.
  Vector3 apex = button.contact_surface_G.vertices.front();
  for (const Vector3& v : button.contact_surface_G.vertices)
    if (v.y() < apex.y()) apex = v;
  // Its thickness through the apex along the axis: where the line leaves the body is
  // the base (pegs off the axis, as the gc6-dm button's, reach farther but sit in the bone).
  const std::optional<double> thickness = CalcThicknessAlong(button.body_G, apex, Vector3::UnitY());
  if (!thickness)
    throw InputError(implant.source, "patellar_button", "the line from the dome's apex along y never leaves the button's body");
  out.button_thickness = *thickness;
  const double base_y = apex.y() + *thickness;
  // The cut: the button's thickness anterior of the ridge apex, the most posterior point.
  double ridge_y = INFINITY;
  for (const Vector3& v : out.native_body_G.vertices) ridge_y = std::min(ridge_y, v.y());
  out.cut_y = ridge_y + out.button_thickness;
  const double anterior_y = placed.p_GN.y() + placed.native.anterior_y;
  if (!(out.cut_y < anterior_y - 1e-3)) {
    std::ostringstream s;
    s << "the button is " << out.button_thickness * 1e3 << " mm thick: resecting it would leave less than 1 mm of a "
      << (anterior_y - ridge_y) * 1e3 << " mm patella";
    throw InputError(implant.source, "patellar_button", s.str());
  }
  const PlaneCut cut = CutWithPlane(out.native_body_G, Vector3::UnitY(), out.cut_y);
  // The cap is a fan from the cut's area centroid: it is the cut face only if the cut
  // is star-shaped about it (every convex cut is; a mesh's need not be).
  for (std::size_t t = 0; t < cut.cap.triangle_count(); ++t) {
    if (!(cut.cap.CalcAreaNormal(std::int32_t(t)).y() > 0)) continue;
    std::ostringstream s;
    s << "the cut face at y = " << out.cut_y * 1e3
      << " mm is not star-shaped about its area centroid (two pieces, or deeply notched): the button cannot be "
         "centred on it";
    throw InputError(p.mesh_path.empty() ? implant.source : p.mesh_path, "resection", s.str());
  }
  out.bone_removed = out.cut_y - ridge_y;
  out.cut_surface_G = cut.cap;
  out.cut_centroid_G = cut.cap_centroid;
  out.button_axis_point_G = cut.cap_centroid + Vector3(ml_offset, 0, pd_offset);
  // The axis must meet the cut: inside the cap's outline (a fan about its centroid).
  bool on_cut = false;
  for (std::size_t t = 0; t < cut.cap.triangle_count() && !on_cut; ++t) {
    const Vector3 &a = cut.cap.vertex(std::int32_t(t), 0), &b = cut.cap.vertex(std::int32_t(t), 1),
                  &c = cut.cap.vertex(std::int32_t(t), 2);
    const Vector3 q = out.button_axis_point_G;
    // The cap faces -y: seen from -y its triangles turn counter-clockwise in (x, z) as
    // (z, x); test with the 2-D edge functions of the x-z projection, either sign.
    const auto edge = [](const Vector3& u, const Vector3& v, const Vector3& w) {
      return (v.x() - u.x()) * (w.z() - u.z()) - (v.z() - u.z()) * (w.x() - u.x());
    };
    const double e0 = edge(a, b, q), e1 = edge(b, c, q), e2 = edge(c, a, q);
    on_cut = (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
  }
  if (!on_cut) {
    std::ostringstream s;
    s << "moves the button's axis off the cut surface (offsets " << ml_offset * 1e3 << " mm medio-lateral, "
      << pd_offset * 1e3 << " mm proximo-distal)";
    throw InputError("parameters", "patella.button.ml_offset_mm / patella.button.pd_offset_mm", s.str());
  }
  const Vector3 button_move(out.button_axis_point_G.x() - apex.x(), out.cut_y - base_y,
                            out.button_axis_point_G.z() - apex.z());
  ImplantDescription resurfaced = implant;
  resurfaced.patellar_button.contact_surface_G = Moved(button.contact_surface_G, button_move);
  resurfaced.patellar_button.body_G = Moved(button.body_G, button_move);
  // Bone and button onto the trochlea together.
  out.seat_shift_y = CalcSeatShiftY(*femur, resurfaced.patellar_button.contact_surface_G, implant.source);
  const Vector3 seat(0, out.seat_shift_y, 0);
  resurfaced.patellar_button.contact_surface_G = Moved(resurfaced.patellar_button.contact_surface_G, seat);
  resurfaced.patellar_button.body_G = Moved(resurfaced.patellar_button.body_G, seat);
  resurfaced.patella_bone.name = "patella_bone";
  resurfaced.patella_bone.body_G = Moved(cut.kept, seat);
  resurfaced.patella_bone.contact_surface_G = resurfaced.patella_bone.body_G;  // display only, as the built-in's
  resurfaced.landmarks.patella_distal_pole = Moved(placed.native.distal_pole_N, placed.p_GN + seat);
  resurfaced.landmarks.patella_proximal_pole = Moved(placed.native.proximal_pole_N, placed.p_GN + seat);
  resurfaced.landmarks.patella_centre_G = placed.p_GN + seat;
  out.implant = std::move(resurfaced);
  return out;
}

}  // namespace kneesim
