// Surgical placement and attachment offsets (include/kneesim/implant/
// component_placement.h): the motions they are, what stays, the keys that set them,
// a run refused when they put a part off, and the patella following a moved trochlea.

#include "kneesim/implant/component_placement.h"

#include <catch2/catch.hpp>

#include "kneesim/common/units.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/math/rotation.h"
#include "kneesim/output/results_csv_reader.h"
#include "kneesim/workflow/simulation_run.h"
#include "../test_support.h"

namespace kneesim {
namespace {

const ImplantDescription& BuiltIn() {
  static const ImplantDescription implant =
      ReadImplantDescription(std::filesystem::path(KNEESIM_SOURCE_DIR) / "meshes" / "kneesim-uc-size4" / "implant.toml");
  return implant;
}

TEST_CASE("PlaceComponents: the femoral component turns about C and moves; the femur's landmarks stay") {
  ComponentPlacement p;
  p.femoral_flexion = 4 * units::kDegree;
  p.femoral_varus_valgus = -2 * units::kDegree;
  p.femoral_internal_rotation = 3 * units::kDegree;
  p.femoral_translation = Vector3(1e-3, -0.5e-3, 0.2e-3);
  const ImplantDescription& given = BuiltIn();
  const ImplantDescription placed = PlaceComponents(given, p);
  const Vector3 C = given.landmarks.p_GC;
  const RotationMatrix R = RotZ(p.femoral_internal_rotation) * RotY(p.femoral_varus_valgus) * RotX(p.femoral_flexion);
  const auto& before = given.femoral_component.contact_surface_G.vertices;
  const auto& after = placed.femoral_component.contact_surface_G.vertices;
  REQUIRE(before.size() == after.size());
  for (std::size_t i = 0; i < before.size(); i += 97)
    CHECK((after[i] - (C + R * (before[i] - C) + p.femoral_translation)).norm() < 1e-12);
  CHECK(placed.landmarks.p_GC == C);
  CHECK(placed.landmarks.femoral_epicondyle_medial_G == given.landmarks.femoral_epicondyle_medial_G);
  CHECK(placed.landmarks.quadriceps_origin.lateral_G == given.landmarks.quadriceps_origin.lateral_G);
  // The other parts are untouched.
  CHECK(placed.tibial_insert.contact_surface_G.vertices == given.tibial_insert.contact_surface_G.vertices);
  CHECK(placed.patellar_button.contact_surface_G.vertices == given.patellar_button.contact_surface_G.vertices);
}

TEST_CASE("PlaceComponents: a posterior slope lowers the insert's posterior surface; offsets move it and its dwell points") {
  ComponentPlacement p;
  p.insert_posterior_slope = 5 * units::kDegree;
  const ImplantDescription& given = BuiltIn();
  const ImplantDescription sloped = PlaceComponents(given, p);
  const auto& before = given.tibial_insert.contact_surface_G.vertices;
  const auto& after = sloped.tibial_insert.contact_surface_G.vertices;
  for (std::size_t i = 0; i < before.size(); i += 53) {
    // RotX(+slope) about O: z rises anteriorly (y > 0) and falls posteriorly.
    const double dz = after[i].z() - before[i].z();
    if (std::abs(before[i].y()) > 5e-3) CHECK((dz > 0) == (before[i].y() > 0));
    CHECK(after[i].x() == Approx(before[i].x()).margin(1e-15));
  }
  p = ComponentPlacement{};
  p.insert_ml_offset = -2e-3;
  p.insert_ap_offset = 1e-3;
  const ImplantDescription moved = PlaceComponents(given, p);
  CHECK((moved.landmarks.dwell_point_medial_G - given.landmarks.dwell_point_medial_G - Vector3(-2e-3, 1e-3, 0)).norm() < 1e-15);
  CHECK(moved.landmarks.tibial_mcl_attachment_G == given.landmarks.tibial_mcl_attachment_G);  // on the tibia
}

TEST_CASE("PlaceComponents: attachment offsets move exactly their points; the identity is the implant as given") {
  ComponentPlacement p;
  CHECK(p.IsIdentity());
  CHECK(PlaceComponents(BuiltIn(), p).femoral_component.contact_surface_G.vertices ==
        BuiltIn().femoral_component.contact_surface_G.vertices);
  p.patellar_tendon_tibial_offset = Vector3(0, 2e-3, -1e-3);
  p.lcl_femoral_offset = Vector3(1e-3, 0, 0);
  CHECK_FALSE(p.IsIdentity());
  const ImplantDescription placed = PlaceComponents(BuiltIn(), p);
  const ImplantLandmarks &a = placed.landmarks, &b = BuiltIn().landmarks;
  CHECK((a.tibial_tuberosity.medial_G - b.tibial_tuberosity.medial_G - p.patellar_tendon_tibial_offset).norm() < 1e-15);
  CHECK((a.tibial_tuberosity.lateral_G - b.tibial_tuberosity.lateral_G - p.patellar_tendon_tibial_offset).norm() < 1e-15);
  CHECK((a.femoral_epicondyle_lateral_G - b.femoral_epicondyle_lateral_G - p.lcl_femoral_offset).norm() < 1e-15);
  CHECK(a.femoral_epicondyle_medial_G == b.femoral_epicondyle_medial_G);
  CHECK(a.patella_distal_pole.medial_G == b.patella_distal_pole.medial_G);
}

TEST_CASE("Placement keys set the placement in SI units") {
  KneeParameters k;
  SetParameter(&k, "placement.femoral_component.translation_z_mm", "-1.5", "test");
  SetParameter(&k, "placement.insert.posterior_slope_deg", "7", "test");
  SetParameter(&k, "attachments.quadriceps_lateral_origin_offset_x_mm", "4", "test");
  CHECK(k.placement.femoral_translation.z() == Approx(-1.5e-3));
  CHECK(k.placement.insert_posterior_slope == Approx(7 * units::kDegree));
  CHECK(k.placement.quadriceps_lateral_origin_offset.x() == Approx(4e-3));
  CHECK_THAT(test::InputErrorOf([&] { SetParameter(&k, "placement.femoral_component.flexion_deg", "40", "--set"); }),
             Catch::Contains("out of range"));
}

RunRequest ShortKneeBend(const std::filesystem::path& out, int samples, const KneeParameters& parameters) {
  RunRequest r;
  r.implant = BuiltIn();
  r.loads = ReadLoadSeries(std::filesystem::path(KNEESIM_SOURCE_DIR) / "loads" / "knee_bend.csv", LoadReadOptions{});
  r.loads.samples.resize(samples);
  r.activity = "knee-bend";
  r.parameters = parameters;
  r.output_dir = out;
  return r;
}

TEST_CASE("A placement that pushes the femoral component into the insert is refused before the run, naming the key") {
  KneeParameters k;
  SetParameter(&k, "placement.femoral_component.translation_z_mm", "-2", "test");
  const auto out = test::ProcessTempDir("kneesim-placement-") / "into";
  const std::string error = test::InputErrorOf([&] { RunSimulation(ShortKneeBend(out, 5, k)); });
  CHECK_THAT(error, Catch::Contains("placement.femoral_component.translation_z_mm = -2") &&
                        Catch::Contains("fails a placement check"));
  CHECK_FALSE(std::filesystem::exists(out / "results.csv"));
}

TEST_CASE("The patella follows lateralized components in flexion") {
  // Femoral component and insert 0.8 mm lateral on their bones (the femoral component
  // alone would press its condyles into the conforming dishes; at 2 mm the trochlea
  // would press 1.05 mm into the dome at the reference pose: both refused, as the
  // free parts' start is not re-seated). The trochlea moves with the component, and
  // the patella, held in it by the quadriceps and the tendon, moves laterally with it,
  // by less than the whole 0.8 mm because the tendons' attachments stay on the bones,
  // and by more than a quarter of it because the groove holds it.
  const auto dir = test::ProcessTempDir("kneesim-placement-");
  KneeParameters moved;
  SetParameter(&moved, "placement.femoral_component.translation_x_mm", "0.8", "test");
  SetParameter(&moved, "placement.insert.ml_offset_mm", "0.8", "test");
  const RunOutcome a = RunSimulation(ShortKneeBend(dir / "given", 200, KneeParameters{}));
  const RunOutcome b = RunSimulation(ShortKneeBend(dir / "moved", 200, moved));
  REQUIRE(a.complete);
  REQUIRE(b.complete);
  const ResultsTable ta = ReadResultsCsv(dir / "given" / "results.csv"), tb = ReadResultsCsv(dir / "moved" / "results.csv");
  const std::size_t x = ta.FindColumn("p_FP_x_mm"), flexion = ta.FindColumn("flexion_deg");
  const std::size_t last = ta.rows.size() - 1;
  REQUIRE(ta.rows[last][flexion] > 60.0);
  const double shift_mm = tb.rows[last][x] - ta.rows[last][x];
  CHECK(shift_mm > 0.25 * 0.8);
  CHECK(shift_mm < 0.8);
}

}  // namespace
}  // namespace kneesim
