// Validation of whole activity cycles on kneesim's built-in implant against the
// published model (Sauer et al. 2021) and in-vivo data (reference-values.md).
//
// The table is printed for every run. Hard checks are claims the model must meet
// whatever its implant: every sample converges, the split balances F^B, and the peak
// patello-femoral force falls where the published one does (flexion within 10 deg,
// on the same movement). Magnitudes depend on the implant geometry (the published
// Columbus UC is not available) and are checked against the published and in-vivo
// bands with CHECK_NOFAIL: a disagreement is reported in the output, not hidden, and
// stated in the README's "Known problems".
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "kneesim/common/units.h"
#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/model/knee_model.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/solvers/quasi_static_cycle.h"

namespace kneesim {
namespace {

constexpr double kBodyWeight = 981.0;  // N, reference-values.md

struct Published {
  const char* activity;
  double pf_force_N;
  double pf_flexion_deg;
  const char* pf_direction;  // "" if not published
};
// reference-values.md, "The published Ansys model".
const Published kPublished[] = {{"knee_bend", 2563, 91.4, "up"}, {"sit_down", 2600, 84.2, ""},
                                {"stand_up", 2872, 86.1, ""}};

std::vector<SampleResult> RunCycle(const std::string& activity) {
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  static const ImplantDescription implant =
      ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
  const LoadSeries loads = ReadLoadSeries(root / "loads" / (activity + ".csv"), LoadReadOptions{});
  const KneeModel model(implant, KneeParameters{});
  const QuasiStaticCycleSolver solver(model);
  KneeState state = solver.MakeInitialState();
  std::vector<SampleResult> results;
  solver.SolveCycle(loads, &state, [&](const SampleResult& r) { results.push_back(r); });
  return results;
}

// Medial + lateral tibial force at the downward sample nearest `flexion_deg`.
double TibialForceGoingDown(const std::vector<SampleResult>& results, int deepest, double flexion_deg) {
  double best = std::numeric_limits<double>::infinity(), force = 0.0;
  for (int i = 0; i <= deepest; ++i) {
    const double d = std::abs(results[i].flexion / units::kDegree - flexion_deg);
    if (d < best) {
      best = d;
      force = results[i].forces.tibial_regions[0].normal_force + results[i].forces.tibial_regions[1].normal_force;
    }
  }
  return force;
}

// A band check that reports, and does not fail the test (see the file comment).
void ReportBand(const char* what, double value, double low, double high) {
  const bool inside = value >= low && value <= high;
  if (!inside) std::printf("DISAGREEMENT: %s = %.3g, outside the band [%.3g, %.3g]\n", what, value, low, high);
  CHECK_NOFAIL(inside);
}

}  // namespace

TEST_CASE("Validation: knee bend, sit down and stand up on the built-in implant against the published values",
          "[validation][workflow]") {
  std::printf("\nkneesim validation, implant kneesim-uc-size4, default parameters (BW = 981 N)\n");
  std::printf("| activity | quantity | kneesim | published model | in vivo |\n|---|---|---|---|---|\n");
  for (const Published& ref : kPublished) {
    const std::vector<SampleResult> results = RunCycle(ref.activity);
    REQUIRE(results.size() == 601);  // every sample converged
    const RunSummary s = CalcRunSummary(results);
    const double pf_bw = s.pf_force_N.value / kBodyWeight;
    const double pf_deg = s.pf_force_N.flexion / units::kDegree;
    std::printf("| %s | peak PF force | %.2f BW at %.1f deg (%s) | %.2f BW at %.1f deg%s%s | 2.6-3.7 BW (squat) |\n",
                ref.activity, pf_bw, pf_deg, s.pf_force_N.direction.c_str(), ref.pf_force_N / kBodyWeight,
                ref.pf_flexion_deg, *ref.pf_direction ? ", " : "", ref.pf_direction);
    std::printf("| %s | medial share at peak tibial force | %.1f %% (%.0f N at %.1f deg) | 40 %% | 42 +- 8 %% |\n",
                ref.activity, 100 * s.medial_share_at_peak_total, s.total_tibial_force_N.value,
                s.total_tibial_force_N.flexion / units::kDegree);
    std::printf("| %s | max femoral AP translation | %.1f mm at %.1f deg | 16 mm at 98.1 deg (knee bend) | |\n",
                ref.activity, s.femoral_ap_mm.value, s.femoral_ap_mm.flexion / units::kDegree);
    std::printf("| %s | max tibial rotation | %.1f deg at %.1f deg | 8 deg at 93.6 deg (knee bend) | |\n",
                ref.activity, s.tibial_rotation_deg.value, s.tibial_rotation_deg.flexion / units::kDegree);
    std::printf("| %s | contact-force mismatch to F^B | max %.1f N, mean %.2f N | | |\n", ref.activity,
                s.max_mismatch_N, s.mean_mismatch_N);
    if (std::string(ref.activity) == "knee_bend") {
      const double published[4][2] = {{30, 1477}, {60, 2260}, {75, 2700}, {90, 3073}};
      for (const auto& p : published) {
        const double f = TibialForceGoingDown(results, s.deepest_sample, p[0]);
        std::printf("| knee_bend | medial + lateral tibial force going down at %.0f deg | %.0f N | %.0f N | |\n",
                    p[0], f, p[1]);
        ReportBand("knee_bend tibial force / published", f / p[1], 0.85, 1.15);
      }
    }

    // Hard claims.
    double peak_load = 0.0;
    for (const SampleResult& r : results) peak_load = std::max(peak_load, r.f_B.norm());
    CHECK(s.max_mismatch_N < 0.01 * peak_load);  // the one-sample lag balances F^B to 1 %
    CHECK(std::abs(pf_deg - ref.pf_flexion_deg) < 10.0);
    if (*ref.pf_direction) CHECK(s.pf_force_N.direction == ref.pf_direction);

    // Bands (reported, see the file comment).
    ReportBand((std::string(ref.activity) + " peak PF force (BW)").c_str(), pf_bw, 2.6, 3.7);
    ReportBand((std::string(ref.activity) + " medial share").c_str(), s.medial_share_at_peak_total, 0.34, 0.50);
  }
}

}  // namespace kneesim
