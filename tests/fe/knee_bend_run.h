#pragma once
// A kneesim run of the knee bend's first samples (loads/knee_bend.csv) on
// kneesim-uc-size4, for the FE tests that compare a solved pose: under 3 s.

#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/output/results_csv_reader.h"
#include "kneesim/workflow/simulation_run.h"

namespace kneesim::fe::test_support {

// The samples of loads/knee_bend.csv (601 samples over 6 s, flexion
// 98 deg (1 - cos(2 pi t / 6 s)) / 2): 77 at 15.09 deg, 172 at 60.19 deg, 267 at
// 95.10 deg, all going down.
constexpr int kSample15 = 77, kSample60 = 172, kSample95 = 267;

// The run of samples 0..last under `law`; `request` keeps the implant and parameters.
inline ResultsTable RunKneeBend(const std::filesystem::path& dir, int last, ContactLawKind law, RunRequest* request) {
  const std::filesystem::path loads = dir / "knee_bend_head.csv";
  {
    std::ifstream in(std::filesystem::path(KNEESIM_SOURCE_DIR) / "loads" / "knee_bend.csv");
    std::ofstream out(loads);
    std::string line;
    // 31 lines of header and comments, then samples 0..last.
    for (int i = 0; i < 31 + last + 1 && std::getline(in, line); ++i) out << line << "\n";
  }
  request->loads = ReadLoadSeries(loads, LoadReadOptions{});
  request->implant =
      ReadImplantDescription(std::filesystem::path(KNEESIM_SOURCE_DIR) / "meshes" / "kneesim-uc-size4" / "implant.toml");
  request->parameters.contact.law.kind = law;
  request->activity = "file";
  request->output_dir = dir / "run";
  const RunOutcome outcome = RunSimulation(*request);
  REQUIRE(outcome.complete);
  return ReadResultsCsv(request->output_dir / "results.csv");
}

}  // namespace kneesim::fe::test_support
