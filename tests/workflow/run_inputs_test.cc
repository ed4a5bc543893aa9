#include "kneesim/workflow/run_inputs.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "kneesim/common/error.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/loads/load_series_reader.h"

namespace kneesim {
namespace {

namespace fs = std::filesystem;

const DataFolders kFolders{KNEESIM_SOURCE_DIR, KNEESIM_SHARED_DIR};

int CountRole(const RunRequest& r, const std::string& role) {
  int n = 0;
  for (const InputFile& f : r.inputs) n += f.role == role;
  return n;
}

}  // namespace

TEST_CASE("BuildRunRequest: a shipped activity, the implant's files and the overrides, as the command line reads them",
          "[workflow]") {
  RunInputs in;
  in.activity = "sit_down";  // ParseActivity's spellings
  in.overrides = {"patellar_tendon.stiffness_N_per_mm=300"};
  const RunRequest r = BuildRunRequest(in, kFolders);
  CHECK(r.activity == "sit-down");
  REQUIRE(!r.inputs.empty());
  CHECK(r.inputs.front().role == "loads");
  CHECK(fs::equivalent(r.inputs.front().path, fs::path(KNEESIM_SOURCE_DIR) / "loads" / "sit_down.csv"));
  // The same file read directly: the same samples.
  const LoadSeries direct = ReadLoadSeries(fs::path(KNEESIM_SOURCE_DIR) / "loads" / "sit_down.csv", {});
  REQUIRE(r.loads.samples.size() == direct.samples.size());
  CHECK(r.loads.samples.back().f_B_T == direct.samples.back().f_B_T);
  // The implant description and both meshes of each part are inputs (hashed into the run key).
  CHECK(CountRole(r, "implant") == 1);
  CHECK(CountRole(r, "mesh") >= 6);
  CHECK(GetParameter(r.parameters, "patellar_tendon.stiffness_N_per_mm") == "300");
  CHECK(r.check_placement);
  // A changed override is another run; the same inputs the same run.
  RunInputs other = in;
  other.overrides = {"patellar_tendon.stiffness_N_per_mm=301"};
  CHECK(CalcRunKey(BuildRunRequest(other, kFolders)) != CalcRunKey(r));
  CHECK(CalcRunKey(BuildRunRequest(in, kFolders)) == CalcRunKey(r));
}

TEST_CASE("BuildRunRequest and ResolveImplant name the source of a bad input", "[workflow][bad-input]") {
  RunInputs in;
  in.activity = "moonwalk";
  in.activity_source = "activity";
  CHECK_THROWS_WITH(BuildRunRequest(in, kFolders), Catch::StartsWith("activity: "));
  std::vector<InputFile> inputs;
  CHECK_THROWS_WITH(ResolveImplant("generated:9", kFolders, &inputs, "implant"),
                    "implant: generated:SIZE takes size 3, 4 or 5, got '9'");
  in = RunInputs{};
  in.overrides = {"patellar_tendon.stiffness_N_per_mm=-1"};
  in.override_source = "parameters";
  CHECK_THROWS_WITH(BuildRunRequest(in, kFolders), Catch::StartsWith("parameters: key patellar_tendon.stiffness_N_per_mm"));
}

}  // namespace kneesim
