#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/workflow/simulation_run.h"
#include "../test_support.h"

namespace kneesim {
namespace {

RunRequest MakeRequest(const std::filesystem::path& out, int samples) {
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  RunRequest request;
  request.implant = ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
  request.loads = ReadLoadSeries(root / "loads" / "knee_bend.csv", LoadReadOptions{});
  request.loads.samples.resize(samples);
  request.activity = "knee-bend";
  request.output_dir = out;
  return request;
}

}  // namespace

TEST_CASE("The same inputs write byte-identical results; summary.json differs only in its times",
          "[workflow][determinism]") {
  const auto base = std::filesystem::temp_directory_path() / "kneesim-determinism";
  std::filesystem::remove_all(base);
  const RunOutcome a = RunSimulation(MakeRequest(base / "a", 60));
  const RunOutcome b = RunSimulation(MakeRequest(base / "b", 60));
  REQUIRE(a.complete);
  REQUIRE(b.complete);
  const std::string csv_a = test::ReadFileBytes(base / "a" / "results.csv");
  REQUIRE(csv_a.size() > 1000);
  CHECK(csv_a == test::ReadFileBytes(base / "b" / "results.csv"));
  CHECK(test::ReadFileBytes(base / "a" / "configuration.toml") == test::ReadFileBytes(base / "b" / "configuration.toml"));
  nlohmann::json ja = nlohmann::json::parse(test::ReadFileBytes(base / "a" / "summary.json"));
  nlohmann::json jb = nlohmann::json::parse(test::ReadFileBytes(base / "b" / "summary.json"));
  for (const char* time_key : {"wall_time_s", "slowest_sample_s"}) {
    REQUIRE(ja.contains(time_key));
    ja.erase(time_key);
    jb.erase(time_key);
  }
  CHECK(ja == jb);
  std::filesystem::remove_all(base);
}

}  // namespace kneesim
