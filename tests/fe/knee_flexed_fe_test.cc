// The FE reference at three flexed poses of the knee bend (include/kneesim/fe/
// knee_pose_check.h, docs/fe-reference.md "Flexed poses"): a kneesim run of the knee
// bend on kneesim-uc-size4 up to the pose (under 3 s), then CalculiX on that
// sample at the test's element size, FE against kneesim per compartment.
// Elastic: kneesim's linear elastic foundation (contact.law = elastic-foundation)
// against linear elastic polyethylene, at about 15, 60 and 95 deg. Elastoplastic:
// kneesim's default law (yield 25 MPa, hardening ratio 0.05) against von Mises
// polyethylene with the matching hardening, at 95 deg, where the foundation yields.
// Registered with CTest as fe.knee.flexed_15deg, _60deg, _95deg and
// fe.knee.flexed_95deg_elastoplastic (label fe); skipped when ccx is absent
// (tests/fe/fe_test_main.cc).

#include <cmath>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "kneesim/common/units.h"
#include "kneesim/fe/knee_pose_check.h"
#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/output/results_csv_reader.h"
#include "kneesim/workflow/simulation_run.h"

#include "../test_support.h"
#include "knee_bend_run.h"

namespace kneesim::fe {
namespace {

constexpr double mm = units::kMillimetre;

using test_support::kSample15;
using test_support::kSample60;
using test_support::kSample95;
using test_support::RunKneeBend;

// Agreement bands of one pose: FE at the test's element size against kneesim.
// Forces, areas and peaks relative; centres of pressure absolute, m.
struct PoseBands {
  double element_size_m;
  double medial_force, lateral_force;
  double medial_cop_x_m, medial_cop_y_m, lateral_cop_x_m, lateral_cop_y_m;
  double medial_area, lateral_area;
  double medial_peak, lateral_peak;
};

void CheckPose(const std::string& name, int sample, bool elastoplastic, const PoseBands& b) {
  const std::filesystem::path dir = test::ProcessTempDir("kneesim_fe_flexed_" + name + "_");
  RunRequest request;
  const ResultsTable table = RunKneeBend(
      dir, sample, elastoplastic ? ContactLawKind::kElastoplasticFoundation : ContactLawKind::kElasticFoundation, &request);
  REQUIRE(static_cast<int>(table.rows.size()) == sample + 1);
  const KneePoseInput in = MakeKneePoseInput(request.implant, table, sample);
  KneePoseOptions o;
  o.element_size_m = b.element_size_m;
  if (elastoplastic) {
    o.yield_stress_Pa = request.parameters.contact.law.yield_pressure;
    o.hardening_modulus_Pa = CalcMatchingHardeningModulus(request.parameters.contact.youngs_modulus,
                                                          request.parameters.contact.law.hardening_ratio);
  }
  const KneePoseFeResult r = RunKneePoseCheck(in, o, dir / "fe");
  auto at = [&](const std::string& column) { return table.rows[sample][table.FindColumn(column)]; };
  INFO("flexion " << at("flexion_deg") << " deg; ccx wall time " << r.wall_time_s << " s, " << r.elements
                  << " elements");
  // Equilibrium, to the solver's residual criterion (as in fe.knee.first_pose).
  constexpr double kEquilibriumTolerance = 0.005;
  CHECK(r.force_z_N == Approx(in.force_z_N).epsilon(kEquilibriumTolerance));
  CHECK(r.base_reaction_z_N == Approx(in.force_z_N).epsilon(kEquilibriumTolerance));
  const KneeCompartmentFe& med = r.compartments[0];
  const KneeCompartmentFe& lat = r.compartments[1];
  REQUIRE(med.modelled);
  REQUIRE(lat.modelled);
  // The pose: the FE femur starts at kneesim's pose and descends only what the
  // continuum's extra compliance needs (0.03-0.06 mm measured); the deck's fine
  // zone covers every point whose initial gap is below 0.2 mm on that premise, and
  // a wrongly mapped femur would have to travel millimetres.
  constexpr double kDeckContactGap_m = 0.2e-3;  // src/fe/knee_pose_check.cc, kContactGap
  CHECK(r.femur_descent_m > 0);
  CHECK(r.femur_descent_m < kDeckContactGap_m);
  if (elastoplastic) {
    // The comparison's premise: kneesim's foundation has yielded at this pose.
    CHECK(at("medial_yielded_area_mm2") > 0);
    CHECK(at("lateral_yielded_area_mm2") > 0);
  }
  const KneeCompartmentTarget& km = in.compartments[0];
  const KneeCompartmentTarget& kl = in.compartments[1];
  INFO("FE - kneesim: forces " << med.force_N - km.force_N << ", " << lat.force_N - kl.force_N << " N; centres ("
                               << (med.centre_I - km.cop_I).transpose() / mm << "), ("
                               << (lat.centre_I - kl.cop_I).transpose() / mm << ") mm; areas "
                               << med.area_m2 / km.area_m2 - 1 << ", " << lat.area_m2 / kl.area_m2 - 1 << "; peaks "
                               << med.peak_pressure_Pa / units::kMegapascal << ", "
                               << lat.peak_pressure_Pa / units::kMegapascal << " MPa; loaded faces to the caps' edges "
                               << med.cap_edge_margin_m / mm << ", " << lat.cap_edge_margin_m / mm << " mm");
  CHECK(std::abs(med.force_N / km.force_N - 1) < b.medial_force);
  CHECK(std::abs(lat.force_N / kl.force_N - 1) < b.lateral_force);
  CHECK(std::abs(med.centre_I.x() - km.cop_I.x()) < b.medial_cop_x_m);
  CHECK(std::abs(med.centre_I.y() - km.cop_I.y()) < b.medial_cop_y_m);
  CHECK(std::abs(lat.centre_I.x() - kl.cop_I.x()) < b.lateral_cop_x_m);
  CHECK(std::abs(lat.centre_I.y() - kl.cop_I.y()) < b.lateral_cop_y_m);
  CHECK(std::abs(med.area_m2 / km.area_m2 - 1) < b.medial_area);
  CHECK(std::abs(lat.area_m2 / kl.area_m2 - 1) < b.lateral_area);
  const double medial_peak_Pa = at("medial_peak_pressure_MPa") * units::kMegapascal;
  const double lateral_peak_Pa = at("lateral_peak_pressure_MPa") * units::kMegapascal;
  CHECK(std::abs(med.peak_pressure_Pa / medial_peak_Pa - 1) < b.medial_peak);
  CHECK(std::abs(lat.peak_pressure_Pa / lateral_peak_Pa - 1) < b.lateral_peak);
}


// The test's mesh: 2 mm bricks over the contact (2100-2200 elements; 40-70 s of ccx
// on one core on the loaded 2-core machine, the elastoplastic one 330 s).
constexpr double kTestElementSize_m = 2e-3;

// Bands from the FE's own mesh convergence at each pose (docs/fe-reference.md,
// "Flexed poses": the same deck, penalty 1e4 N/mm^3, at 2, 1.5 and 1 mm; the
// elastoplastic pose at 2 and 1.5 mm): for each
// quantity Q, with Q_ks kneesim's value,
//   |Q(f) - Q_ks| + Fs |Q(2) - Q(f)|,   Fs = 3,
// with f the finest level (1 mm; 1.5 mm for the elastoplastic pose): the finest
// level's difference from kneesim plus the FE's own change from the test level to
// it, with Roache's safety factor for a convergence not shown to be monotone
// (Roache 1998, the GCI), rounded up to the next step strictly above (forces and areas 0.5 %,
// centres 0.1 mm, pressures 1 %; strictly, because the study's figures are printed
// to 0.01).
// 15 deg (sample 77, 1064 N), where a third level (1 mm, 10371 elements) was run:
// the band uses the finest, |Q(1) - Q_ks| + 3 |Q(2) - Q(1)|. FE minus kneesim at
// 2 / 1.5 / 1 mm, then the band:
//   medial force   -1.76 / -1.46 / -1.70 %:  1.70 + 3 * 0.06 = 1.89 -> 2.0 %
//   lateral force  +4.11 / +3.58 / +4.00 %:  4.00 + 3 * 0.11 = 4.33 -> 4.5 %
//   medial CoP x   +0.55 / +0.49 / +0.49 mm: 0.49 + 3 * 0.06 = 0.67 -> 0.7 mm
//   medial CoP y   +0.30 / +0.30 / +0.31 mm: 0.31 + 3 * 0.01 = 0.34 -> 0.4 mm
//   lateral CoP x  +0.10 / +0.08 / +0.11 mm: 0.11 + 3 * 0.01 = 0.14 -> 0.2 mm
//   lateral CoP y  +0.08 / +0.09 / +0.07 mm: 0.07 + 3 * 0.01 = 0.10 -> 0.2 mm
//   medial area    -17.1 / -13.4 / -10.7 %:  10.7 + 3 * 6.4 = 29.9 -> 30 %
//   lateral area   -41.0 / -26.9 / -25.7 %:  25.7 + 3 * 15.3 = 71.5 -> 72 %
//   medial peak    +19.4 / +1.1 / +5.3 %:    5.3 + 3 * 14.1 = 47.7 -> 48 %
//   lateral peak   +54.5 / +28.1 / +17.7 %:  17.7 + 3 * 36.8 = 128.2 -> 129 %
// (From the 2 and 1.5 mm levels alone the area and lateral-peak bands were 24.5, 69.5
// and 108 %: the FE's areas still grow from 1.5 to 1 mm, at every pose.)
constexpr PoseBands kBands15{kTestElementSize_m, 0.020, 0.045, 0.7e-3, 0.4e-3, 0.2e-3, 0.2e-3, 0.30, 0.72, 0.48, 1.29};
// 60 and 95 deg, with the 1 mm level too (10807 and 11825 elements), the same
// three-level rule. 60 deg (sample 172, 1709 N), FE minus kneesim at 2 / 1.5 / 1 mm:
//   medial force   +3.47 / +3.41 / +3.35 %:  3.35 + 3 * 0.12 = 3.71 -> 4.0 %
//   lateral force  -3.28 / -3.21 / -3.14 %:  3.14 + 3 * 0.15 = 3.57 -> 4.0 %
//   medial CoP x   +0.13 / +0.17 / +0.18 mm: 0.18 + 3 * 0.05 = 0.33 -> 0.4 mm
//   medial CoP y   +0.00 / +0.00 / +0.00 mm: 0.00 + 3 * 0.00 = 0.00 -> 0.1 mm
//   lateral CoP x  +0.02 / +0.13 / +0.12 mm: 0.12 + 3 * 0.10 = 0.42 -> 0.5 mm
//   lateral CoP y  +0.14 / +0.10 / +0.12 mm: 0.12 + 3 * 0.02 = 0.18 -> 0.2 mm
//   medial area    -19.7 / -17.5 / -14.2 %:  14.2 + 3 * 5.5 = 30.6 -> 31 %
//   lateral area   -22.9 / -18.5 / -16.6 %:  16.6 + 3 * 6.3 = 35.5 -> 35.5 % (35.45)
//   medial peak    +10.0 / -5.8 / +4.3 %:    4.3 + 3 * 5.7 = 21.3 -> 22 %
//   lateral peak   +20.0 / -7.8 / +5.5 %:    5.5 + 3 * 14.5 = 49.1 -> 50 %
constexpr PoseBands kBands60{kTestElementSize_m, 0.040, 0.040, 0.4e-3, 0.1e-3, 0.5e-3, 0.2e-3, 0.31, 0.355, 0.22, 0.50};
// 95 deg (sample 267, 2422 N):
//   medial force   +5.13 / +5.04 / +5.16 %:  5.16 + 3 * 0.03 = 5.26 -> 5.5 %
//   lateral force  -4.63 / -4.54 / -4.66 %:  4.66 + 3 * 0.04 = 4.78 -> 5.0 %
//   medial CoP x   +0.28 / +0.29 / +0.30 mm: 0.30 + 3 * 0.02 = 0.36 -> 0.4 mm
//   medial CoP y   -0.01 / -0.01 / -0.01 mm: 0.01 + 3 * 0.00 = 0.01 -> 0.1 mm
//   lateral CoP x  +0.11 / +0.14 / +0.14 mm: 0.14 + 3 * 0.03 = 0.23 -> 0.3 mm
//   lateral CoP y  +0.14 / +0.11 / +0.13 mm: 0.13 + 3 * 0.01 = 0.16 -> 0.2 mm
//   medial area    -14.7 / -14.9 / -10.4 %:  10.4 + 3 * 4.4 = 23.5 -> 23.5 % (23.47)
//   lateral area   -18.2 / -17.3 / -13.1 %:  13.1 + 3 * 5.1 = 28.4 -> 28.5 %
//   medial peak    +1.4 / -4.0 / -0.2 %:     0.2 + 3 * 1.6 = 5.1 -> 6 %
//   lateral peak   +9.6 / -8.4 / -2.9 %:     2.9 + 3 * 12.5 = 40.4 -> 41 %
constexpr PoseBands kBands95{kTestElementSize_m, 0.055, 0.050, 0.4e-3, 0.1e-3, 0.3e-3, 0.2e-3, 0.235, 0.285, 0.06, 0.41};
// What the bands say: the forces, the split and the centres agree at every pose
// (1.5-5 %, under 0.6 mm); kneesim's areas are 10-26 % larger than the FE's in
// flexion; the peaks agree within the FE's own uncertainty, which is large at 2 mm.
// The bands cover the mesh, not the contact penalty (docs/fe-reference.md).

// 95 deg elastoplastic (sample 267 of the default-law run, 2422 N; the foundation
// has yielded over 15.4 and 13.7 mm^2): FE with von Mises yield at 25 MPa and the
// matching hardening, 5 increments, at 2 / 1.5 mm, the same rule:
//   medial force   +5.85 / +5.70 %:   5.70 + 3 * 0.15 = 6.16 -> 6.5 %
//   lateral force  -5.28 / -5.12 %:   5.12 + 3 * 0.16 = 5.59 -> 6.0 %
//   medial CoP x   +0.28 / +0.28 mm:  0.28 + 3 * 0.00 = 0.28 -> 0.3 mm
//   medial CoP y   +0.01 / +0.00 mm:  0.00 + 3 * 0.01 = 0.03 -> 0.1 mm
//   lateral CoP x  +0.08 / +0.13 mm:  0.13 + 3 * 0.05 = 0.28 -> 0.3 mm
//   lateral CoP y  +0.14 / +0.10 mm:  0.10 + 3 * 0.04 = 0.22 -> 0.3 mm
//   medial area    -15.9 / -16.3 %:   16.3 + 3 * 0.4 = 17.4 -> 17.5 %
//   lateral area   -20.6 / -19.7 %:   19.7 + 3 * 0.9 = 22.4 -> 22.5 %
//   medial peak    +18.9 / +14.0 %:   14.0 + 3 * 4.9 = 28.8 -> 29 %
//   lateral peak   +28.5 / +8.7 %:    8.7 + 3 * 19.8 = 68.2 -> 69 %
// The FE's peaks stay above kneesim's, which the yield pressure caps at 25.25 MPa:
// the continuum yields by von Mises, which under a contact needs a pressure well
// above the yield stress (docs/fe-reference.md).
constexpr PoseBands kBands95Elastoplastic{kTestElementSize_m, 0.065, 0.060, 0.3e-3, 0.1e-3, 0.3e-3, 0.3e-3,
                                          0.175, 0.225, 0.29, 0.69};

}  // namespace


TEST_CASE("FE knee pose at 15 deg: CalculiX and kneesim's elastic foundation agree per compartment", "[flexed15]") {
  CheckPose("15deg", kSample15, false, kBands15);
}

TEST_CASE("FE knee pose at 60 deg: CalculiX and kneesim's elastic foundation agree per compartment", "[flexed60]") {
  CheckPose("60deg", kSample60, false, kBands60);
}

TEST_CASE("FE knee pose at 95 deg: CalculiX and kneesim's elastic foundation agree per compartment", "[flexed95]") {
  CheckPose("95deg", kSample95, false, kBands95);
}

TEST_CASE("FE knee pose at 95 deg: CalculiX and kneesim's elastoplastic foundation agree per compartment",
          "[flexed95ep]") {
  CheckPose("95deg_ep", kSample95, true, kBands95Elastoplastic);
}

}  // namespace kneesim::fe
