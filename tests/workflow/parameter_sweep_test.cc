#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "kneesim/common/error.h"
#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/workflow/parameter_sweep.h"
#include "kneesim/workflow/output_folder.h"
#include "../test_support.h"

namespace kneesim {
namespace {

// summary.csv without its wall_time_s column (the only one that depends on the run).
std::string WithoutWallTime(const std::string& csv) {
  std::istringstream in(csv);
  std::ostringstream out;
  std::string line;
  int column = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    if (column < 0) column = int(std::find(cells.begin(), cells.end(), "wall_time_s") - cells.begin());
    cells.erase(cells.begin() + column);
    for (const std::string& c : cells) out << c << ",";
    out << "\n";
  }
  return out.str();
}

SweepRequest MakeRequest(const std::filesystem::path& out, int samples) {
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  SweepRequest request;
  request.base.implant = ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
  request.base.loads = ReadLoadSeries(root / "loads" / "knee_bend.csv", LoadReadOptions{});
  request.base.loads.samples.resize(samples);
  request.base.activity = "knee-bend";
  request.output_dir = out;
  return request;
}

}  // namespace

TEST_CASE("Sweep axes: lists, ranges and bad texts", "[workflow][sweep]") {
  const SweepAxis list = ParseSweepAxis("patellar_tendon.stiffness_N_per_mm=300,500,1000", "--grid");
  CHECK(list.key == "patellar_tendon.stiffness_N_per_mm");
  CHECK(list.values == std::vector<std::string>{"300", "500", "1000"});
  const SweepAxis range = ParseSweepAxis("patella.height_offset_mm=-6:2:6", "--grid");
  CHECK(range.values == std::vector<std::string>{"-6", "-4", "-2", "0", "2", "4", "6"});
  CHECK(ParseSweepAxis("patella.height_offset_mm=6:-3:0", "--grid").values ==
        std::vector<std::string>{"6", "3", "0"});
  CHECK(MakeGridCases({list, range}).size() == 21);
  CHECK(MakeGridCases({list, range})[1].assignments[1].second == "-4");  // last axis fastest
  CHECK_THROWS_AS(ParseSweepAxis("no_such.key_mm=1,2", "--grid"), InputError);
  CHECK_THROWS_AS(ParseSweepAxis("patella.height_offset_mm=0:0:6", "--grid"), InputError);
  CHECK_THROWS_AS(ParseSweepAxis("patella.height_offset_mm=0:1:x", "--grid"), InputError);
  CHECK_THROWS_AS(ParseSweepAxis("patella.height_offset_mm", "--grid"), InputError);
}

TEST_CASE("Random cases: reproducible from the seed, inside their bounds", "[workflow][sweep]") {
  const std::vector<SweepDistribution> d = {
      ParseSweepDistribution("collaterals.mcl_stiffness_N_per_mm=normal:60:5:50:70", "--sample"),
      ParseSweepDistribution("patella.height_offset_mm=uniform:-6:6", "--sample")};
  const auto a = MakeRandomCases(d, 200, 42), b = MakeRandomCases(d, 200, 42), c = MakeRandomCases(d, 200, 43);
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].assignments == b[i].assignments);
    const double mcl = std::stod(a[i].assignments[0].second), h = std::stod(a[i].assignments[1].second);
    CHECK((mcl >= 50 && mcl <= 70));
    CHECK((h >= -6 && h <= 6));
    sum += mcl;
  }
  CHECK(a[0].assignments != c[0].assignments);
  CHECK(sum / 200 == Approx(60).margin(1.5));  // 5 / sqrt(200) = 0.35 standard error
}

TEST_CASE("A sweep gives the same case results with 1 or 2 workers, skips done cases, and its shards merge to it",
          "[workflow][sweep]") {
  const auto base = std::filesystem::temp_directory_path() / "kneesim-sweep-test";
  std::filesystem::remove_all(base);
  const std::vector<SweepCase> cases =
      MakeGridCases({ParseSweepAxis("patellar_tendon.stiffness_N_per_mm=300,1000", "t"),
                     ParseSweepAxis("patella.height_offset_mm=-6,6", "t")});
  SweepRequest one = MakeRequest(base / "one", 8), two = MakeRequest(base / "two", 8);
  one.cases = two.cases = cases;
  one.workers = 1;
  two.workers = 2;
  const auto r1 = RunSweep(one);
  const auto r2 = RunSweep(two);
  REQUIRE(r1.size() == 4);
  for (std::size_t i = 0; i < r1.size(); ++i) {
    CHECK(r1[i].status == "complete");
    CHECK(r1[i].key == r2[i].key);
    CHECK(test::ReadFileBytes(base / "one" / "cases" / r1[i].key / "results.csv") ==
          test::ReadFileBytes(base / "two" / "cases" / r2[i].key / "results.csv"));
  }
  const std::string summary = test::ReadFileBytes(base / "one" / "summary.csv");
  CHECK(WithoutWallTime(summary) == WithoutWallTime(test::ReadFileBytes(base / "two" / "summary.csv")));
  // The case keys differ: the parameters reach the runs.
  CHECK(r1[0].key != r1[1].key);

  // Again: every case is skipped and the summary is the same, wall times included.
  RunSweep(one);
  CHECK(test::ReadFileBytes(base / "one" / "summary.csv") == summary);

  // Shards 0/2 and 1/2 in their own folders hold the cases 0, 2 and 1, 3.
  SweepRequest s0 = MakeRequest(base / "s0", 8), s1 = MakeRequest(base / "s1", 8);
  s0.cases = s1.cases = cases;
  s0.shard_count = s1.shard_count = 2;
  s1.shard_index = 1;
  const auto a = RunSweep(s0), b = RunSweep(s1);
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 2);
  CHECK(a[0].index == 0);
  CHECK(a[1].index == 2);
  CHECK(b[0].index == 1);
  REQUIRE(MergeSweepSummaries({base / "s1", base / "s0"}, base / "merged") == 4);
  CHECK(WithoutWallTime(test::ReadFileBytes(base / "merged" / "summary.csv")) == WithoutWallTime(summary));
  CHECK_THROWS_AS(MergeSweepSummaries({base / "s0", base / "s0"}, base / "twice"), InputError);
  std::filesystem::remove_all(base);
}

TEST_CASE("A failing case is recorded with its error and the others go on", "[workflow][sweep]") {
  const auto base = std::filesystem::temp_directory_path() / "kneesim-sweep-failure";
  std::filesystem::remove_all(base);
  SweepRequest request = MakeRequest(base, 4);
  SweepCase fails, runs;
  // One Newton iteration and one continuation step cannot seat the first sample.
  fails.assignments = {{"solver.max_iterations", "1"}, {"solver.continuation_iterations", "1"}};
  runs.assignments = {{"solver.max_iterations", "20"}, {"solver.continuation_iterations", "300"}};
  request.cases = {fails, runs};
  const auto results = RunSweep(request);
  REQUIRE(results.size() == 2);
  CHECK(results[0].status == "incomplete");
  CHECK(results[0].error.find("did not converge") != std::string::npos);
  CHECK(results[1].status == "complete");
  const std::string summary = test::ReadFileBytes(base / "summary.csv");
  CHECK(summary.find("incomplete") != std::string::npos);
  std::filesystem::remove_all(base);
}

}  // namespace kneesim

namespace kneesim {

TEST_CASE("A sweep writes only into a new, empty or kneesim sweep folder, never into /", "[workflow][sweep][reliability]") {
  const auto base = test::ProcessTempDir("kneesim-sweep-folder-test-");
  const auto theirs = base / "theirs";
  std::filesystem::create_directories(theirs);
  { std::ofstream(theirs / "summary.csv") << "their summary"; }
  SweepRequest request = MakeRequest(theirs, 2);
  request.cases = {SweepCase{}};
  CHECK_THROWS_WITH(RunSweep(request), Catch::StartsWith(theirs.string() + ": not empty and not a kneesim sweep "
                                                                           "folder (no .kneesim-sweep marker"));
  CHECK(test::ReadFileBytes(theirs / "summary.csv") == "their summary");
  CHECK_THROWS_WITH(MergeSweepSummaries({}, theirs), Catch::Contains("no shard summaries"));
  CHECK(test::ReadFileBytes(theirs / "summary.csv") == "their summary");
  // Forced: the user's choice; and from then on it is a sweep folder.
  request.force_output = true;
  CHECK(RunSweep(request).at(0).status == "complete");
  request.force_output = false;
  CHECK(RunSweep(request).at(0).status == "complete");
  CHECK_THROWS_WITH(ClaimSweepFolder("/", true), Catch::StartsWith("--out: /: is the filesystem root"));
}

}  // namespace kneesim

namespace kneesim {
namespace {

// One summary.csv row as column -> text.
std::vector<std::map<std::string, std::string>> ReadSummaryRows(const std::filesystem::path& path) {
  std::istringstream in(test::ReadFileBytes(path));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("summary.csv's result columns are each case's summary.json, moment RMSEs included when measured",
          "[workflow][sweep]") {
  const auto base = test::ProcessTempDir("kneesim-sweep-columns-");
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  SweepRequest request;
  request.base.implant = ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
  // The moment fixture's loads carry Mx, My, Mz.
  request.base.loads = ReadLoadSeries(root / "tests" / "data" / "knee_bend_100_kneesim_moments.csv", LoadReadOptions{});
  request.base.loads.samples.resize(12);
  request.base.activity = "knee-bend";
  request.output_dir = base / "sweep";
  request.cases = MakeGridCases({ParseSweepAxis("patellar_tendon.stiffness_N_per_mm=300,1000", "t")});
  const auto results = RunSweep(request);
  const auto rows = ReadSummaryRows(base / "sweep" / "summary.csv");
  REQUIRE(rows.size() == 2);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    REQUIRE(results[i].status == "complete");
    const nlohmann::json& r = results[i].summary["results"];
    const auto& row = rows[i];
    for (const std::string& column : ListSweepSummaryOutputs()) CHECK(row.count(column) == 1);
    CHECK(std::stod(row.at("peak_pf_pressure_MPa")) == Approx(r["peaks"]["pf_peak_pressure_MPa"]["value"].get<double>()).epsilon(1e-9));
    CHECK(std::stod(row.at("peak_tibial_pressure_MPa")) == Approx(r["peaks"]["tibial_peak_pressure_MPa"]["value"].get<double>()).epsilon(1e-9));
    CHECK(std::stod(row.at("max_mismatch_N")) == Approx(r["mismatch"]["max_N"].get<double>()).epsilon(1e-9));
    CHECK(std::stod(row.at("mean_newton_iterations")) == Approx(r["mean_newton_iterations"].get<double>()).epsilon(1e-9));
    REQUIRE(r.contains("measured_moments"));
    for (const char* axis : {"x", "y", "z"}) {
      const double rmse = r["measured_moments"][std::string("M_") + axis]["rmse_Nm"].get<double>();
      CHECK(std::stod(row.at(std::string("moment_rmse_") + axis + "_Nm")) == Approx(rmse).epsilon(1e-9));
    }
  }
  // Loads without measured moments: those columns stay empty.
  request.base.loads = ReadLoadSeries(root / "loads" / "knee_bend.csv", LoadReadOptions{});
  request.base.loads.samples.resize(12);
  request.output_dir = base / "no-moments";
  RunSweep(request);
  for (const auto& row : ReadSummaryRows(base / "no-moments" / "summary.csv")) CHECK(row.at("moment_rmse_x_Nm").empty());
}

}  // namespace kneesim
