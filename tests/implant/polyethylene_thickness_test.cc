// The polyethylene layer thickness (include/kneesim/implant/polyethylene_thickness.h)
// on bodies whose thickness is known: a block insert with a recess under one dwell
// point, and a button whose apex lies a known height above its back.

#include "kneesim/implant/polyethylene_thickness.h"

#include <catch2/catch.hpp>

#include "../geometry/mesh_test_support.h"

namespace kneesim {
namespace {

TEST_CASE("CalcThicknessAlong: the distance to where a line leaves a closed body") {
  const TriangleMesh block = test::MakeCube(0.01);  // 10 mm
  // From a point on the top face straight down: the start itself is not a crossing.
  const auto down = CalcThicknessAlong(block, Vector3(0.004, 0.003, 0.01), -Vector3::UnitZ());
  REQUIRE(down);
  CHECK(*down == Approx(0.01));
  // From inside, sideways.
  const auto side = CalcThicknessAlong(block, Vector3(0.002, 0.005, 0.005), Vector3::UnitX());
  REQUIRE(side);
  CHECK(*side == Approx(0.008));
  // Away from the body: no crossing.
  CHECK_FALSE(CalcThicknessAlong(block, Vector3(0.004, 0.003, 0.01), Vector3::UnitZ()));
}

// An axis-aligned box from corner `lo` to corner `hi` (m), outward normals.
TriangleMesh MakeBox(const Vector3& lo, const Vector3& hi) {
  TriangleMesh box = test::MakeCube(1.0);
  for (Vector3& v : box.vertices) v = lo + (hi - lo).cwiseProduct(v);
  return box;
}

TEST_CASE("CalcInsertThickness: the mean of the layers under the two dwell points") {
  ImplantDescription implant;
  // Medial compartment 9 mm thick, lateral 7 mm, side by side, articular faces at z = 0.
  implant.tibial_insert.body_G = MakeBox(Vector3(0, -0.02, -0.009), Vector3(0.02, 0, 0));
  implant.tibial_insert.body_G.Append(MakeBox(Vector3(0, 0.001, -0.007), Vector3(0.02, 0.02, 0)));
  implant.landmarks.dwell_point_medial_G = Vector3(0.01, -0.01, 0.0);
  implant.landmarks.dwell_point_lateral_G = Vector3(0.01, 0.01, 0.0);
  const auto h = CalcInsertThickness(implant);
  REQUIRE(h);
  CHECK(*h == Approx(0.5 * (0.009 + 0.007)));
  // No body mesh: no thickness to measure.
  implant.tibial_insert.body_G = TriangleMesh{};
  CHECK_FALSE(CalcInsertThickness(implant));
}

TEST_CASE("CalcButtonThickness: measured at the dome's apex, back along its axis") {
  ImplantDescription implant;
  // A stepped button along -y from the patella: an 8 mm boss under a 3 mm rim.
  implant.landmarks.patella_centre_G = Vector3(0, 0.02, 0);
  implant.patellar_button.body_G = MakeBox(Vector3(-0.012, -0.003, -0.012), Vector3(0.012, 0.0, 0.012));
  implant.patellar_button.body_G.Append(MakeBox(Vector3(-0.004, -0.008, -0.004), Vector3(0.004, -0.0031, 0.004)));
  // The contact surface: the boss's face (the apex) and points of the rim.
  implant.patellar_button.contact_surface_G.vertices = {Vector3(0, -0.008, 0), Vector3(0.01, -0.003, 0),
                                                       Vector3(-0.01, -0.003, 0)};
  implant.patellar_button.contact_surface_G.triangles = {{0, 1, 2}};
  const auto h = CalcButtonThickness(implant);
  REQUIRE(h);
  // From the apex at y = -8 mm back to the boss's top at -3.1 mm: where the line first
  // leaves a body (the rim block beyond is not counted).
  CHECK(*h == Approx(0.008 - 0.0031));
}

}  // namespace
}  // namespace kneesim
