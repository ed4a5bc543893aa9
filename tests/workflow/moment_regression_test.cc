// Regression of the tibial moments through the measured-moment path: a load file with
// Mx, My, Mz columns (tests/data/knee_bend_100_kneesim_moments.csv, made by
// make_moment_regression_fixture.py from an earlier run of this model) is run, and the
// RMSE and correlation of the simulated moments against the file's are reported in
// summary.json. A change to the model that moves the moments fails here.

#include <filesystem>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/workflow/simulation_run.h"
#include "../test_support.h"

namespace kneesim {

// Every sample's equilibrium is solved to 5e-4 N m on its moment equations
// (solver.moment_tolerance_Nm); a model that is unchanged reproduces its moments to
// about that, a changed one moves them by much more (the knee bend's moments vary by
// tens of N m).
constexpr double kMomentToleranceNm = 5e-4;

TEST_CASE("The tibial moments of 100 knee-bend samples reproduce the recorded ones (moment regression)",
          "[workflow][regression]") {
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  RunRequest request;
  request.implant = ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
  request.loads = ReadLoadSeries(std::filesystem::path(KNEESIM_TEST_DATA_DIR) / "knee_bend_100_kneesim_moments.csv",
                                 LoadReadOptions{});
  REQUIRE(request.loads.has_moments);
  request.activity = "file";
  request.output_dir = std::filesystem::temp_directory_path() / "kneesim-moment-regression";
  std::filesystem::remove_all(request.output_dir);
  const RunOutcome outcome = RunSimulation(request);
  REQUIRE(outcome.complete);
  const RunSummary& s = outcome.summary;
  REQUIRE(s.has_measured_moments);
  for (int axis = 0; axis < 3; ++axis) {
    INFO("axis " << "xyz"[axis] << ": RMSE " << s.moment_rmse_Nm(axis) << " N m, correlation "
                 << s.moment_correlation(axis));
    CHECK(s.moment_rmse_Nm(axis) < kMomentToleranceNm);
    CHECK(s.moment_correlation(axis) > 0.999);
  }
  // The path through the files: MB_* columns in results.csv, RMSE in summary.json.
  const std::string csv = test::ReadFileBytes(request.output_dir / "results.csv");
  CHECK(csv.substr(0, csv.find('\n')).find("MB_x_Nm,MB_y_Nm,MB_z_Nm") != std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(test::ReadFileBytes(request.output_dir / "summary.json"));
  CHECK(summary["results"]["measured_moments"]["M_y"]["rmse_Nm"].get<double>() == Approx(s.moment_rmse_Nm(1)));
  std::filesystem::remove_all(request.output_dir);
}

TEST_CASE("The moment RMSE of a constant offset is the offset, and the correlation ignores it",
          "[workflow][regression]") {
  // sum((m + c - r)^2) / n = RMSE^2 + 2 c mean(m - r) + c^2: with m = r, RMSE = |c|.
  std::vector<SampleResult> results(50);
  for (int i = 0; i < 50; ++i) {
    SampleResult& r = results[i];
    r.sample = i;
    r.has_measured_moments = true;
    r.forces.tibial_regions.resize(2);
    r.forces.m_contact_on_femur_O = Vector3(std::sin(0.1 * i), 2.0 * std::cos(0.2 * i), 0.01 * i);
    r.m_B = r.forces.m_contact_on_femur_O + Vector3(1.5, 0.0, -0.25);
  }
  const RunSummary s = CalcRunSummary(results);
  CHECK(s.moment_rmse_Nm(0) == Approx(1.5).epsilon(1e-12));
  CHECK(s.moment_rmse_Nm(1) == Approx(0.0).margin(1e-12));
  CHECK(s.moment_rmse_Nm(2) == Approx(0.25).epsilon(1e-12));
  CHECK(s.moment_correlation(0) == Approx(1.0).epsilon(1e-12));
  CHECK(s.moment_correlation(2) == Approx(1.0).epsilon(1e-12));
}

}  // namespace kneesim
