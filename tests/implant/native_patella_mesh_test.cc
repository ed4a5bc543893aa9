// Tests of the native patella extracted from a mesh (docs/patella.md, "A native
// patella from a mesh"): the parametric patella's own mesh, written to a file and read
// back, gives back its frame, poles, ridge, facet angles, thickness and resurfacing;
// resected, open and non-manifold meshes are refused naming the file.

#include "kneesim/implant/native_patella_mesh.h"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "kneesim/common/error.h"
#include "kneesim/config/configuration.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/geometry/mesh_io.h"
#include "kneesim/geometry/mesh_validation.h"
#include "kneesim/geometry/plane_cut.h"
#include "kneesim/implant/parametric_implant.h"
#include "kneesim/implant/patellar_resurfacing.h"
#include "kneesim/math/rotation.h"
#include "kneesim/workflow/simulation_run.h"
#include "../test_support.h"

namespace kneesim {
namespace {

constexpr double kMm = 1e-3, kDeg = 3.14159265358979323846 / 180;
// A binary STL holds float32 coordinates: at 0.1 m from the origin, in mm, a vertex
// moves by up to 0.5 ulp = 4e-9 m. Points extracted from the mesh (extents, poles,
// the ridge) move by as much, plus the frame's tilt (1e-7 rad) times 0.05 m: 1e-6 m
// is a bound with a wide margin, and 1e-3 deg one on angles read over 5 mm or more.
constexpr double kFilePointTolerance = 1e-6;  // m
constexpr double kFileAngleTolerance = 1e-3;  // deg

const ImplantDescription& Size4() {
  static const ImplantDescription implant = GenerateParametricImplant(ParametersForSize(4));
  return implant;
}

double MinY(const TriangleMesh& mesh) {
  double y = INFINITY;
  for (const Vector3& v : mesh.vertices) y = std::min(y, v.y());
  return y;
}

// `mesh` written as a binary STL in mm and read back.
TriangleMesh ThroughFile(const TriangleMesh& mesh, const std::string& name) {
  const auto path = test::ProcessTempDir("native-mesh") / name;
  WriteStlFile(mesh, path, LengthUnit::kMillimetre, "test");
  return ReadMeshFile(path, MeshReadOptions{});
}

std::filesystem::path WriteStl(const TriangleMesh& mesh, const std::string& name) {
  const auto path = test::ProcessTempDir("native-mesh") / name;
  WriteStlFile(mesh, path, LengthUnit::kMillimetre, "test");
  return path;
}

// What a resection `depth` anterior of the most posterior point leaves.
TriangleMesh Resected(const TriangleMesh& body, double depth) {
  return CutWithPlane(body, Vector3::UnitY(), MinY(body) + depth).kept;
}

void CheckSamePair(const AttachmentPair& a, const AttachmentPair& b, double tolerance) {
  CHECK((a.medial_G - b.medial_G).norm() < tolerance);
  CHECK((a.lateral_G - b.lateral_G).norm() < tolerance);
}

TEST_CASE("native patella from a mesh: the parametric patella's own mesh, through a file, gives back its frame, "
          "poles, ridge, facet angles and thickness",
          "[implant]") {
  NativePatellaParameters p;
  p.lateral_facet_angle_deg = 19;
  p.ridge_ml_offset_mm = 2.5;
  const double spread = 12 * kMm;
  const NativePatella parametric = GenerateNativePatella(p, spread);
  // The mesh in a frame M of its own: turned and moved (a segmentation's imaging
  // frame), lateral along M's z and anterior along M's x only roughly (10 deg off).
  const RotationMatrix R_MN = RotZ(25 * kDeg) * RotY(-80 * kDeg) * RotX(15 * kDeg);
  const Vector3 p_MNo(0.04, -0.03, 0.06);
  TriangleMesh mesh_M = parametric.body_N;
  for (Vector3& v : mesh_M.vertices) v = R_MN * v + p_MNo;
  mesh_M = ThroughFile(mesh_M, "turned.stl");
  PatellaMeshAxes axes;
  axes.lateral_M = R_MN.col(0);  // the knee's medio-lateral axis, exact
  axes.anterior_M = R_MN * (RotX(10 * kDeg) * Vector3::UnitY());
  const NativePatellaMeshReading r = ExtractNativePatella(mesh_M, axes, spread, "turned.stl");

  // The frame: the parametric patella's axes and origin.
  CHECK((r.frame.R_MN - R_MN).norm() < 1e-6);
  CHECK((r.frame.p_MNo - p_MNo).norm() < kFilePointTolerance);
  CHECK(std::abs(r.frame.width - p.width_mm * kMm) < kFilePointTolerance);
  CHECK(std::abs(r.frame.height - p.height_mm * kMm) < kFilePointTolerance);
  CHECK(std::abs(r.frame.thickness - p.thickness_mm * kMm) < kFilePointTolerance);
  CHECK(std::abs(r.patella.anterior_y - parametric.anterior_y) < kFilePointTolerance);
  // The ridge, its apex and the facet angles.
  CHECK((r.patella.ridge_apex_N - parametric.ridge_apex_N).norm() < kFilePointTolerance);
  CHECK(std::abs(r.ridge_ml_offset - p.ridge_ml_offset_mm * kMm) < kFilePointTolerance);
  CHECK(std::abs(r.facets.lateral_angle / kDeg - p.lateral_facet_angle_deg) < kFileAngleTolerance);
  CHECK(std::abs(r.facets.medial_angle / kDeg - p.medial_facet_angle_deg) < kFileAngleTolerance);
  // The tendon attachments: the parametric poles.
  CheckSamePair(r.patella.distal_pole_N, parametric.distal_pole_N, kFilePointTolerance);
  CheckSamePair(r.patella.proximal_pole_N, parametric.proximal_pole_N, kFilePointTolerance);
  // The contact patch: the parametric articular surface, triangle for triangle.
  CHECK(r.patella.articular_surface_N.triangle_count() == parametric.articular_surface_N.triangle_count());
  CHECK(r.patella.articular_surface_N.vertex_count() == parametric.articular_surface_N.vertex_count());
  CHECK(r.articular_area == Approx(parametric.articular_surface_N.CalcArea()).epsilon(1e-6));
  CHECK(r.patella.body_N.CalcVolume() == Approx(parametric.body_N.CalcVolume()).epsilon(1e-6));
  CHECK(r.articular_relief > kMinArticularRelief);

  // The same patella as a left one (mirrored in M's medio-lateral axis), read as left:
  // mirrored back into the right one.
  TriangleMesh left_M = mesh_M;
  const Vector3 m = R_MN.col(0);
  for (Vector3& v : left_M.vertices) v -= 2 * m.dot(v - p_MNo) * m;
  for (auto& t : left_M.triangles) std::swap(t[1], t[2]);
  REQUIRE(ValidateMesh(left_M).volume_m3.value_or(-1) > 0);
  PatellaMeshAxes left_axes = axes;
  left_axes.lateral_M = -R_MN.col(0);  // a left knee's lateral side
  left_axes.left_knee = true;
  const NativePatellaMeshReading l = ExtractNativePatella(left_M, left_axes, spread, "left.stl");
  CHECK(l.frame.R_MN.determinant() == Approx(-1.0));
  CHECK((l.patella.ridge_apex_N - parametric.ridge_apex_N).norm() < kFilePointTolerance);
  CHECK(std::abs(l.facets.lateral_angle / kDeg - p.lateral_facet_angle_deg) < kFileAngleTolerance);
  CHECK(std::abs(l.facets.medial_angle / kDeg - p.medial_facet_angle_deg) < kFileAngleTolerance);
  CheckSamePair(l.patella.proximal_pole_N, parametric.proximal_pole_N, kFilePointTolerance);
  CHECK(l.patella.body_N.CalcVolume() == Approx(parametric.body_N.CalcVolume()).epsilon(1e-6));
}

TEST_CASE("native patella from a mesh: placed and resurfaced on the implant as the parametric one", "[implant]") {
  // The parametric patella as patella-info writes it (seated, in G), read back through
  // the key: the same seat, tendon attachments, cut and button.
  const NativePatellaParameters p;
  const ImplantDescription parametric = MakeNativePatellaImplant(Size4(), p);
  KneeParameters k;
  SetParameter(&k, "patella.native.mesh", WriteStl(parametric.patellar_button.body_G, "seated.stl").string(), "test");
  const NativePatellaParameters& q = k.patella.native;
  const ImplantDescription from_mesh = MakeNativePatellaImplant(Size4(), q);
  CHECK((from_mesh.landmarks.patella_centre_G - parametric.landmarks.patella_centre_G).norm() < kFilePointTolerance);
  CheckSamePair(from_mesh.landmarks.patella_distal_pole, parametric.landmarks.patella_distal_pole, kFilePointTolerance);
  CheckSamePair(from_mesh.landmarks.patella_proximal_pole, parametric.landmarks.patella_proximal_pole,
                kFilePointTolerance);
  CHECK(std::abs(MinY(from_mesh.patellar_button.contact_surface_G) - MinY(parametric.patellar_button.contact_surface_G)) <
        kFilePointTolerance);

  const PatellarResurfacing a = ResurfaceNativePatella(Size4(), p, -2.5 * kMm, 0.0);
  const PatellarResurfacing b = ResurfaceNativePatella(Size4(), q, -2.5 * kMm, 0.0);
  // The cut at the button's thickness from the mesh's ridge apex, as the parametric's.
  CHECK(b.cut_y - MinY(b.native_body_G) == Approx(b.button_thickness).epsilon(1e-12));
  CHECK(std::abs(b.cut_y - a.cut_y) < kFilePointTolerance);
  CHECK((b.cut_centroid_G - a.cut_centroid_G).norm() < kFilePointTolerance);
  CHECK((b.button_axis_point_G - a.button_axis_point_G).norm() < kFilePointTolerance);
  CHECK(b.button_axis_point_G.x() - b.cut_centroid_G.x() == Approx(-2.5 * kMm).epsilon(1e-9));
  CHECK(std::abs(b.seat_shift_y - a.seat_shift_y) < kFilePointTolerance);
  const MeshReport bone = ValidateMesh(b.implant.patella_bone.body_G);
  CHECK(bone.closed);
  CHECK(bone.inconsistent_edge_count == 0);
  CHECK(bone.volume_m3.value_or(0) == Approx(a.implant.patella_bone.body_G.CalcVolume()).epsilon(1e-6));
  CheckSamePair(b.implant.landmarks.patella_distal_pole, a.implant.landmarks.patella_distal_pole, kFilePointTolerance);
}

TEST_CASE("native patella from a mesh: a resection that leaves two islands is refused, naming the file",
          "[implant]") {
  // A patella with a V-shaped groove 12 mm deep along its ridge (two ridges, 6 mm
  // either side): the 8.5 mm cut from the deepest points crosses the two ridges apart,
  // not the groove, so the cut face is two islands, and no fan from its centroid
  // covers it.
  const NativePatellaParameters p;
  NativePatella grooved = GenerateNativePatella(p, 0.0);
  const double r = p.ridge_ml_offset_mm * kMm;
  for (std::size_t i = 0; i < grooved.articular_surface_N.vertex_count(); ++i) {  // the body's first vertices
    Vector3& v = grooved.body_N.vertices[i];
    if (std::abs(v.x() - r) < 6 * kMm) v.y() += 2 * (6 * kMm - std::abs(v.x() - r));
  }
  REQUIRE(ValidateMesh(grooved.body_N).ok());
  KneeParameters k;
  const std::string path = WriteStl(grooved.body_N, "grooved.stl").string();
  SetParameter(&k, "patella.native.mesh", path, "test");
  CHECK_NOTHROW(MakeNativePatellaImplant(Size4(), k.patella.native));
  CHECK_THAT(test::InputErrorOf([&] { ResurfaceNativePatella(Size4(), k.patella.native, 0.0, 0.0); }),
             Catch::StartsWith(path + ": resection: the cut face at y = ") && Catch::Contains("not star-shaped"));
}

TEST_CASE("native patella from a mesh: open, non-manifold and resected meshes are refused naming the file",
          "[implant]") {
  const NativePatella parametric = GenerateNativePatella(NativePatellaParameters{}, 0.0);
  const auto message = [](const TriangleMesh& mesh, const std::string& name) {
    return test::InputErrorOf([&] { ExtractNativePatella(mesh, PatellaMeshAxes{}, 0.0, name); });
  };
  // The articular surface alone: an open patch.
  CHECK_THAT(message(parametric.articular_surface_N, "open.stl"),
             Catch::StartsWith("open.stl: is not a closed surface") && Catch::Contains("boundary edges"));
  // A triangle used twice: its edges are shared by three triangles.
  TriangleMesh doubled = parametric.body_N;
  doubled.triangles.push_back(doubled.triangles.front());
  CHECK_THAT(message(doubled, "doubled.stl"),
             Catch::StartsWith("doubled.stl: is not a closed surface") && Catch::Contains("3 non-manifold edges"));
  // Inside out.
  TriangleMesh inverted = parametric.body_N;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  CHECK_THAT(message(inverted, "inverted.stl"), Catch::StartsWith("inverted.stl: cannot be a native patella"));
  // Resected: the parametric patella cut flat 14 mm anterior of its ridge (deeper than
  // its rims, at least 12.9 mm) keeps no articular surface but the cut: no ridge.
  const TriangleMesh cut = Resected(parametric.body_N, 14 * kMm);
  CHECK_THAT(message(cut, "cut.stl"),
             Catch::StartsWith("cut.stl: no articular ridge found: the posterior surface is planar within 0.000 mm") &&
                 Catch::Contains("a resected patella cannot be a native one"));
  // In metres read as millimetres: no patella's size.
  TriangleMesh tiny = parametric.body_N;
  for (Vector3& v : tiny.vertices) v *= 1e-3;
  CHECK_THAT(message(tiny, "tiny.stl"), Catch::Contains("mm wide: not a patella's size"));
}

TEST_CASE("facet angles of a segmentation: the gc6-dm resected patella is refused as a native one", "[implant][gc6]") {
  KNEESIM_REQUIRE_GC6_OR_SKIP();
  KneeParameters k;
  const std::string path = (test::Gc6Dir() / "patella_bone.stl").lexically_normal().string();
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"patella.native.mesh", path},
                                   {"patella.native.mesh_unit", "m"},
                                   {"patella.native.mesh_lateral_axis", "+z"},
                                   {"patella.native.mesh_anterior_axis", "+x"}})
    SetParameter(&k, key, value, "test");
  // Its posterior face is the flat cut: 90 % of it within 0.68 mm of a plane, where
  // the flattest parametric patella's is 1.8 mm.
  const std::string error = test::InputErrorOf([&] { LoadNativePatellaMesh(k.patella.native, 0.0); });
  CHECK_THAT(error, Catch::StartsWith(path + ": no articular ridge found: the posterior surface is planar within 0.6"));
  k.patella.kind = PatellaKind::kNative;
  CHECK_THAT(test::InputErrorOf([&] { MakeNativePatellaImplant(Size4(), k.patella.native); }),
             Catch::Contains("no articular ridge found"));
}

TEST_CASE("native patella: the flattest parametric shapes keep their ridge (relief above the resected limit)",
          "[implant]") {
  // The relief rule must not refuse a parametric patella: 5 deg facets at the sizes'
  // extremes (measured: 1.37 mm at 30 x 25 mm, the least).
  for (const double width : {30.0, 60.0})
    for (const double height : {25.0, 50.0}) {
      NativePatellaParameters p;
      p.lateral_facet_angle_deg = p.medial_facet_angle_deg = 5;
      p.ridge_ml_offset_mm = 0;
      p.width_mm = width;
      p.height_mm = height;
      p.thickness_mm = 15;
      INFO("width " << width << " height " << height);
      const NativePatellaMeshReading r =
          ExtractNativePatella(GenerateNativePatella(p, 0.0).body_N, PatellaMeshAxes{}, 0.0, "test");
      CHECK(r.articular_relief > kMinArticularRelief);
      CHECK(std::abs(r.facets.lateral_angle / kDeg - 5) < 1e-9);
    }
}

TEST_CASE("a run with a mesh patella: its run key follows the mesh file's content",
          "[implant][workflow]") {
  // A resumed run must not mix two versions of the patella: the key, which a
  // checkpoint carries, changes with the mesh file's bytes under the same path.
  RunRequest request;
  request.implant = Size4();
  request.parameters.patella.kind = PatellaKind::kNative;
  const NativePatella patella = GenerateNativePatella(NativePatellaParameters{}, 0.0);
  const std::string path = WriteStl(patella.body_N, "keyed.stl").string();
  SetParameter(&request.parameters, "patella.native.mesh", path, "test");
  const std::string before = CalcRunKey(request);
  TriangleMesh moved = patella.body_N;
  for (Vector3& v : moved.vertices) v.x() += 1e-4;
  WriteStl(moved, "keyed.stl");
  CHECK(CalcRunKey(request) != before);
  // With the implant's own patella the mesh is not read, and not an input.
  request.parameters.patella.kind = PatellaKind::kResurfaced;
  const std::string resurfaced = CalcRunKey(request);
  WriteStl(patella.body_N, "keyed.stl");
  CHECK(CalcRunKey(request) == resurfaced);
}

TEST_CASE("native patella mesh keys: the path stored absolute, units, axes and side read back, and bad ones refused",
          "[implant][config]") {
  KneeParameters k;
  SetParameter(&k, "patella.native.mesh", "some/dir/../patella.stl", "--set");
  CHECK(k.patella.native.mesh_path == (std::filesystem::current_path() / "some/patella.stl").string());
  SetParameter(&k, "patella.native.mesh_unit", "metres", "--set");
  SetParameter(&k, "patella.native.mesh_lateral_axis", "-z", "--set");
  SetParameter(&k, "patella.native.mesh_anterior_axis", "x", "--set");
  SetParameter(&k, "patella.native.mesh_side", "left", "--set");
  CHECK(k.patella.native.mesh_lateral_M == -Vector3::UnitZ());
  CHECK(k.patella.native.mesh_anterior_M == Vector3::UnitX());
  KneeParameters back;
  ApplyConfigurationText(FormatConfiguration(k), "printed", &back);
  for (const char* key : {"patella.native.mesh", "patella.native.mesh_unit", "patella.native.mesh_lateral_axis",
                          "patella.native.mesh_anterior_axis", "patella.native.mesh_side"})
    CHECK(GetParameter(back, key) == GetParameter(k, key));
  CHECK(GetParameter(back, "patella.native.mesh_unit") == "m");
  CHECK(GetParameter(back, "patella.native.mesh_anterior_axis") == "+x");
  CHECK(GetParameter(KneeParameters{}, "patella.native.mesh").empty());
  CHECK_THAT(test::InputErrorOf([&] { SetParameter(&k, "patella.native.mesh_unit", "cm", "--set"); }),
             Catch::Contains("patella.native.mesh_unit") && Catch::Contains("cm"));
  CHECK_THAT(test::InputErrorOf([&] { SetParameter(&k, "patella.native.mesh_lateral_axis", "+w", "--set"); }),
             Catch::Contains("--set: patella.native.mesh_lateral_axis: expected an axis") && Catch::Contains("'+w'"));
  CHECK_THAT(test::InputErrorOf([&] { SetParameter(&k, "patella.native.mesh_side", "both", "--set"); }),
             Catch::Contains("patella.native.mesh_side") && Catch::Contains("'both'"));
  CHECK_THAT(test::InputErrorOf([&] { SetParameter(&k, "patella.native.mesh", "a\"b.stl", "--set"); }),
             Catch::Contains("patella.native.mesh") && Catch::Contains("quote"));
}

}  // namespace
}  // namespace kneesim
