// The loads-check and loads generate commands, run as the user runs them.

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "kneesim/common/units.h"
#include "kneesim/loads/activity_reconstruction.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/loads/load_series_writer.h"
#include "../test_support.h"

namespace kneesim {
namespace {

namespace fs = std::filesystem;

struct Run {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path TempDir() { return test::ProcessTempDir("kneesim_loads_cli_test_"); }

Run RunCli(const std::string& args) {
  const fs::path out = TempDir() / "stdout.txt", err = TempDir() / "stderr.txt";
  const std::string cmd = std::string("\"") + KNEESIM_CLI_PATH + "\" " + args + " >\"" +
                          out.string() + "\" 2>\"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

std::string Shipped(Activity a) {
  return (fs::path(KNEESIM_SOURCE_DIR) / "loads" / ReconstructedFileName(a)).string();
}

}  // namespace

TEST_CASE("loads-check reports what the reader read", "[loads]") {
  const std::string file = Shipped(Activity::kKneeBend);
  const Run r = RunCli("loads-check \"" + file + "\"");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  const LoadSeries s = ReadLoadSeries(file, {});
  std::size_t k = 0;
  for (std::size_t i = 1; i < s.samples.size(); ++i)
    if (s.samples[i].f_B_T.norm() > s.samples[k].f_B_T.norm()) k = i;
  char peak[160];
  std::snprintf(peak, sizeof peak, "resultant peak: %.1f N (%.1f %%BW) at t = %.5f s, flexion %.3f deg",
                s.samples[k].f_B_T.norm(),
                100 * s.samples[k].f_B_T.norm() / units::kReferenceBodyWeight, s.samples[k].time,
                s.samples[k].flexion / units::kDegree);
  CHECK(r.out.find("samples: " + std::to_string(s.samples.size())) != std::string::npos);
  CHECK(r.out.find(peak) != std::string::npos);
  CHECK(r.out.find("moments: absent") != std::string::npos);
  CHECK(r.out.find("time step: mean 0.010000 s") != std::string::npos);
}

TEST_CASE("loads-check applies side and force-on, and exits 3 on a bad file", "[loads]") {
  const fs::path good = TempDir() / "tibia_left.csv";
  std::ofstream(good) << "t,flexion,Fx [kN],Fy [kN],Fz [kN],Mx,My,Mz\n0,0,-0.05,0.06,-1.0,1,2,3\n"
                         "0.5,40,-0.05,0.06,-2.0,1,2,3\n";
  const Run r = RunCli("loads-check \"" + good.string() + "\" --side left --force-on tibia");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  // On the tibia: negated; left: Fx negated again, so Fx = -50 N, Fz = +2000 N.
  CHECK(r.out.find("read as: left knee, forces on the tibia") != std::string::npos);
  CHECK(r.out.find("Fx            -50.0        -50.0         50.0") != std::string::npos);
  CHECK(r.out.find("Fz           1000.0       2000.0       2000.0") != std::string::npos);
  CHECK(r.out.find("moments: present") != std::string::npos);

  const Run bad = RunCli("loads-check \"" + good.string() + "\"");  // tensile as on the femur
  CHECK(bad.exit_code == 3);
  CHECK(bad.err.find(good.string() + ": line 2") != std::string::npos);

  const Run weight = RunCli("loads-check \"" + good.string() + "\" --body-weight-N -5");
  CHECK(weight.exit_code == 3);
  CHECK(weight.err.find("--body-weight-N: must be a positive number of newtons, got -5") !=
        std::string::npos);

  const Run side = RunCli("loads-check \"" + good.string() + "\" --side up");
  CHECK(side.exit_code == 3);
  CHECK(side.err.find("--side") != std::string::npos);
}

TEST_CASE("loads generate rewrites the shipped files", "[loads]") {
  const fs::path dir = TempDir() / "generated";
  fs::remove_all(dir);
  const Run r = RunCli("loads generate --activity all --out \"" + dir.string() + "\"");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  for (Activity a : AllActivities()) {
    INFO(ToString(a));
    const std::string text = ReadText(dir / ReconstructedFileName(a));
    CHECK(text == FormatLoadSeriesCsv(ReconstructActivity(a)));
    CHECK(text == ReadText(Shipped(a)));
  }
  const Run one = RunCli("loads generate --activity sit-down --out \"" + (dir / "one").string() + "\"");
  CHECK(one.exit_code == 0);
  CHECK(fs::exists(dir / "one" / "sit_down.csv"));
  CHECK_FALSE(fs::exists(dir / "one" / "knee_bend.csv"));
  const Run bad = RunCli("loads generate --activity jogging --out \"" + dir.string() + "\"");
  CHECK(bad.exit_code == 3);
  CHECK(bad.err.find("'jogging'") != std::string::npos);
}

}  // namespace kneesim
