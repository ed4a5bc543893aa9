// The FE reference at the patello-femoral pose of deep flexion
// (include/kneesim/fe/patellofemoral_pose_check.h, docs/fe-reference.md "The
// patello-femoral pose"): a kneesim run of the knee bend on kneesim-uc-size4 up to
// 95 deg under the linear elastic foundation (under 3 s), then CalculiX on the
// button against the femoral component at that sample, FE against kneesim per side
// of the button. Registered with CTest as fe.patellofemoral.deep_95deg (label fe);
// skipped when ccx is absent (tests/fe/fe_test_main.cc).

#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "kneesim/common/units.h"
#include "kneesim/fe/patellofemoral_pose_check.h"

#include "../test_support.h"
#include "knee_bend_run.h"

namespace kneesim::fe {
namespace {

constexpr double mm = units::kMillimetre;

// Agreement bands at the test's element size, FE against kneesim; forces, areas and
// peaks relative, centres absolute (m). Per side: 0 = x < 0 (medial), 1 = x >= 0.
struct PatellofemoralBands {
  double element_size_m;
  double force[2];
  double cop_x_m[2], cop_y_m[2];
  double area[2], peak[2];
  double total_area, total_peak;
};

// The test's mesh: 1 mm bricks over the contact (1848 elements, 33 s of ccx on one
// core on the loaded machine). 2 mm is too coarse for this contact: the
// medial patch's centre is 5 mm from the dome's rim, within the 2 h the block needs.
constexpr double kTestElementSize_m = 1e-3;

// Bands from the FE's own mesh convergence at this pose (docs/fe-reference.md, "The
// patello-femoral pose": the same deck, penalty 1e4 N/mm^3, at 1, 0.75 and 0.5 mm):
// for each quantity Q, with Q_ks kneesim's value,
//   |Q(0.5) - Q_ks| + 3 |Q(1) - Q(0.5)|
// (the finest level's difference from kneesim plus the FE's own change from the
// test level to it, Roache's safety factor 3 for a convergence not shown to be
// monotone), rounded up to the next step strictly above (forces and areas 0.5 %,
// centres 0.1 mm, pressures 1 %).
// 95 deg (sample 267, 2823 N along the button's axis; kneesim 1472 N on the x < 0
// side, 2085 N on the x >= 0 side), FE minus kneesim at 1 / 0.75 / 0.5 mm, then the band:
//   x < 0 force     +9.80 / +9.63 / +9.66 %:   9.66 + 3 * 0.13 = 10.07 -> 10.5 %
//   x >= 0 force    -7.17 / -7.06 / -7.08 %:   7.08 + 3 * 0.09 = 7.36 -> 7.5 %
//   x < 0 CoP x     +0.13 / +0.12 / +0.12 mm:  0.12 + 3 * 0.01 = 0.15 -> 0.2 mm
//   x < 0 CoP y     -0.10 / -0.10 / -0.10 mm:  0.10 + 3 * 0.00 = 0.10 -> 0.2 mm
//   x >= 0 CoP x    -0.10 / -0.10 / -0.09 mm:  0.09 + 3 * 0.01 = 0.12 -> 0.2 mm
//   x >= 0 CoP y    -0.08 / -0.08 / -0.09 mm:  0.09 + 3 * 0.01 = 0.12 -> 0.2 mm
//   x < 0 area      -22.35 / -20.27 / -18.73 %: 18.73 + 3 * 3.61 = 29.59 -> 30 %
//   x >= 0 area     -20.85 / -18.89 / -17.69 %: 17.69 + 3 * 3.15 = 27.15 -> 27.5 %
//   x < 0 peak      +4.70 / +4.03 / +7.59 %:   7.59 + 3 * 2.88 = 16.24 -> 17 %
//   x >= 0 peak     -8.84 / -8.91 / -6.77 %:   6.77 + 3 * 2.07 = 13.00 -> 13 % (12.995)
//   both areas      -21.55 / -19.53 / -18.18 %: 18.18 + 3 * 3.38 = 28.32 -> 28.5 %
//   the peak        as x >= 0's (it is there): 13 %
// What they say: the FE splits the axial load 45.5 / 54.5 % between the sides where
// kneesim puts 41.4 / 58.6 % (converged to 0.1 %), the centres agree to 0.12 mm,
// kneesim's areas are 18-19 % larger than the FE's (whose areas still grow by 1.2-2.1
// points per level), the peaks within 8 %.
constexpr PatellofemoralBands kBands95{kTestElementSize_m, {0.105, 0.075}, {0.2e-3, 0.2e-3}, {0.2e-3, 0.2e-3},
                                       {0.30, 0.275}, {0.17, 0.13}, 0.285, 0.13};

void CheckPatellofemoralPose(const std::string& name, bool elastoplastic, const PatellofemoralBands& bands) {
  const std::filesystem::path dir = test::ProcessTempDir("kneesim_fe_pf_" + name + "_");
  RunRequest request;
  const int sample = test_support::kSample95;
  const ResultsTable table = test_support::RunKneeBend(
      dir, sample, elastoplastic ? ContactLawKind::kElastoplasticFoundation : ContactLawKind::kElasticFoundation,
      &request);
  REQUIRE(static_cast<int>(table.rows.size()) == sample + 1);
  const PatellofemoralPoseInput in = MakePatellofemoralPoseInput(request.implant, request.parameters, table, sample);
  // The re-evaluation is the run's contact: the elastic law has no history, so the
  // area and the peak are the row's to rounding; the force differs by the friction
  // the re-evaluation leaves out (no slip history), at most mu of it. The
  // elastoplastic law's virgin evaluation is the run's only where the button's
  // nodes have been loading all along, which holds at this pose (measured); the
  // check would fail if the run's history mattered here.
  CHECK(in.ks_area_m2 == Approx(in.row_area_m2).epsilon(1e-6));
  CHECK(in.ks_peak_pressure_Pa == Approx(in.row_peak_pressure_Pa).epsilon(1e-6));
  CHECK(std::abs(in.ks_force_on_button_Q_N.norm() / in.row_force_N - 1) <
        request.parameters.contact.friction.coefficient);
  REQUIRE(in.ks_side_force_N[0] > 0);
  REQUIRE(in.ks_side_force_N[1] > 0);

  if (elastoplastic) {
    // The comparison's premise: kneesim's button has yielded at this pose.
    CHECK(table.rows[static_cast<std::size_t>(sample)][table.FindColumn("pf_yielded_area_mm2")] > 0);
  }
  KneePoseOptions o;
  o.element_size_m = bands.element_size_m;
  if (elastoplastic) {
    o.yield_stress_Pa = request.parameters.contact.law.yield_pressure;
    o.hardening_modulus_Pa = CalcMatchingHardeningModulus(request.parameters.contact.youngs_modulus,
                                                          request.parameters.contact.law.hardening_ratio);
  }
  const PatellofemoralPoseFeResult r = RunPatellofemoralPoseCheck(in, o, dir / "fe");
  INFO("ccx wall time " << r.wall_time_s << " s, " << r.elements << " elements");
  constexpr double kEquilibriumTolerance = 0.005;  // the solver's residual criterion
  CHECK(r.force_z_N == Approx(in.force_z_N).epsilon(kEquilibriumTolerance));
  CHECK(r.base_reaction_z_N == Approx(in.force_z_N).epsilon(kEquilibriumTolerance));
  // The pose: the FE femur starts at kneesim's pose and approaches by the
  // continuum's extra compliance only; the deck's fine zone covers every point whose
  // initial gap is below 0.2 mm on that premise.
  constexpr double kDeckContactGap_m = 0.2e-3;  // src/fe/contact_block_mesh.cc, kContactGap
  CHECK(r.femur_descent_m > 0);
  CHECK(r.femur_descent_m < kDeckContactGap_m);
  for (int s = 0; s < 2; ++s) {
    INFO("side " << s << ": FE force " << r.sides[s].force_N.norm() << " N against " << in.ks_side_force_Q_N[s].norm()
                 << "; centre (" << r.sides[s].centre.transpose() / mm << ") against ("
                 << in.ks_side_cop_Q_m[s].head<2>().transpose() / mm << ") mm; area " << r.sides[s].area_m2 / (mm * mm)
                 << " against " << in.ks_side_area_m2[s] / (mm * mm) << " mm^2; peak "
                 << r.sides[s].peak_pressure_Pa / units::kMegapascal << " against "
                 << in.ks_side_peak_pressure_Pa[s] / units::kMegapascal << " MPa");
    REQUIRE(r.modelled[s]);
    // The block is the dome's own layer: under the contact, on the dome's slope, it
    // is thinner (along the normal) than the apex thickness kneesim's law takes.
    CHECK(r.thickness_m[s] > 0);
    CHECK(r.thickness_m[s] < in.ks_layer_thickness_m);
    CHECK(std::abs(r.sides[s].force_N.norm() / in.ks_side_force_Q_N[s].norm() - 1) < bands.force[s]);
    CHECK(std::abs(r.sides[s].centre.x() - in.ks_side_cop_Q_m[s].x()) < bands.cop_x_m[s]);
    CHECK(std::abs(r.sides[s].centre.y() - in.ks_side_cop_Q_m[s].y()) < bands.cop_y_m[s]);
    CHECK(std::abs(r.sides[s].area_m2 / in.ks_side_area_m2[s] - 1) < bands.area[s]);
    CHECK(std::abs(r.sides[s].peak_pressure_Pa / in.ks_side_peak_pressure_Pa[s] - 1) < bands.peak[s]);
  }
  CHECK(std::abs(r.area_m2 / in.ks_area_m2 - 1) < bands.total_area);
  CHECK(std::abs(r.peak_pressure_Pa / in.ks_peak_pressure_Pa - 1) < bands.total_peak);
}

}  // namespace

TEST_CASE("FE patello-femoral pose at 95 deg: CalculiX and kneesim's elastic foundation agree per side of the button",
          "[pf95]") {
  CheckPatellofemoralPose("95deg", false, kBands95);
}


}  // namespace kneesim::fe
