// `kneesim run --resume`: a run killed at a checkpoint, or twice, or between
// checkpoints, is resumed to the files an uninterrupted run writes.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "kneesim/loads/load_series_reader.h"
#include "kneesim/loads/load_series_writer.h"
#include "../test_support.h"

namespace kneesim {
namespace {

namespace fs = std::filesystem;

const fs::path& Dir() {
  static const fs::path dir = test::ProcessTempDir("kneesim-resume-test-");
  return dir;
}

// The first 100 samples of the knee bend (five checkpoints' worth), as a load file.
constexpr int kShortSamples = 100;
const fs::path& ShortLoads() {
  static const fs::path path = [] {
    LoadSeries loads = ReadLoadSeries(fs::path(KNEESIM_SOURCE_DIR) / "loads" / "knee_bend.csv", LoadReadOptions{});
    loads.samples.resize(kShortSamples);
    const fs::path p = Dir() / "knee-bend-100.csv";
    WriteLoadSeriesCsv(loads, p);
    return p;
  }();
  return path;
}

int RunCli(const std::string& args, std::string* err = nullptr) {
  const fs::path err_path = Dir() / "stderr.txt";
  const std::string cmd = std::string("\"") + KNEESIM_CLI_PATH + "\" " + args + " >/dev/null 2>\"" +
                          err_path.string() + "\"";
  const int status = std::system(cmd.c_str());
  if (err) *err = test::ReadFileBytes(err_path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts `kneesim run` on the short loads into `out` (with --resume if asked).
pid_t StartRun(const fs::path& out, bool resume) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string loads = ShortLoads().string(), folder = out.string();
    if (resume)
      ::execl(KNEESIM_CLI_PATH, KNEESIM_CLI_PATH, "run", "--quiet", "--checkpoint-every-s", "0", "--loads",
              loads.c_str(), "--out", folder.c_str(), "--resume", static_cast<char*>(nullptr));
    else
      ::execl(KNEESIM_CLI_PATH, KNEESIM_CLI_PATH, "run", "--quiet", "--checkpoint-every-s", "0", "--loads",
              loads.c_str(), "--out", folder.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

std::uintmax_t CheckpointSize(const fs::path& out) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(out / "checkpoint.bin", ec);
  return ec ? 0 : size;
}

// Sample rows written to the run's results.csv so far.
int ResultRows(const fs::path& out) {
  std::ifstream in(out / "results.csv");
  int rows = 0;
  for (std::string line; std::getline(in, line);) rows += !line.empty() && line[0] >= '0' && line[0] <= '9';
  return rows;
}

// Waits until the run's checkpoint is larger than `than` bytes (it grows with the
// results it holds) and then until the run has written `rows_after` more result rows,
// then kills it with SIGKILL. Waiting for rows, not for a time, keeps the kill inside
// the run however fast the machine solves.
void KillAfterCheckpoint(pid_t pid, const fs::path& out, std::uintmax_t than, int rows_after) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  auto wait_until = [&](const auto& done) {
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      // A run that ends (or fails) first leaves nothing to kill.
      if (::waitpid(pid, &status, WNOHANG) == pid) FAIL("the run ended before it could be killed, status " << status);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  wait_until([&] { return CheckpointSize(out) > than; });
  const int rows = ResultRows(out);
  wait_until([&] { return ResultRows(out) >= rows + rows_after; });
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  // Killed, not finished: otherwise the test would test nothing.
  REQUIRE(WIFSIGNALED(status));
}

nlohmann::json ReadSummary(const fs::path& out) {
  return nlohmann::json::parse(test::ReadFileBytes(out / "summary.json"));
}

void CheckSameAsUninterrupted(const fs::path& out) {
  static const fs::path reference = [] {
    const fs::path ref = Dir() / "uninterrupted";
    REQUIRE(RunCli("run --quiet --loads \"" + ShortLoads().string() + "\" --out \"" + ref.string() + "\"") == 0);
    return ref;
  }();
  const std::string csv = test::ReadFileBytes(out / "results.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == kShortSamples + 1);  // header + samples
  CHECK(csv == test::ReadFileBytes(reference / "results.csv"));
  const nlohmann::json resumed = ReadSummary(out), uninterrupted = ReadSummary(reference);
  CHECK(resumed["complete"] == true);
  CHECK(resumed["results"] == uninterrupted["results"]);
  CHECK(resumed["parameters"] == uninterrupted["parameters"]);
  CHECK(!fs::exists(out / "checkpoint.bin"));  // a finished run leaves none
}

}  // namespace

TEST_CASE("A run killed just after a checkpoint resumes to the uninterrupted results", "[workflow][resume]") {
  const fs::path out = Dir() / "killed-at-checkpoint";
  KillAfterCheckpoint(StartRun(out, false), out, 0, 0);
  // The folder says it is incomplete; the killed run's rows may go past the checkpoint.
  CHECK(ReadSummary(out)["complete"] == false);
  REQUIRE(RunCli("run --quiet --loads \"" + ShortLoads().string() + "\" --out \"" + out.string() + "\" --resume") == 0);
  CHECK(ReadSummary(out)["resumed_from_sample"] == 20);
  CheckSameAsUninterrupted(out);
}

TEST_CASE("A run killed between checkpoints, and its resumed run killed again, still resumes to the same results",
          "[workflow][resume]") {
  const fs::path out = Dir() / "killed-twice";
  // First kill: some samples after the first checkpoint (rows past it exist).
  KillAfterCheckpoint(StartRun(out, false), out, 0, 10);
  const std::uintmax_t first = CheckpointSize(out);
  // Second kill: the resumed run, after it has written a later checkpoint.
  KillAfterCheckpoint(StartRun(out, true), out, first, 3);
  REQUIRE(CheckpointSize(out) > first);
  REQUIRE(RunCli("run --quiet --loads \"" + ShortLoads().string() + "\" --out \"" + out.string() + "\" --resume") == 0);
  const int resumed_from = ReadSummary(out)["resumed_from_sample"];
  CHECK((resumed_from >= 40 && resumed_from % 20 == 0));
  CheckSameAsUninterrupted(out);
  // Resuming a complete run does nothing and succeeds.
  const std::string before = test::ReadFileBytes(out / "summary.json");
  std::string err;
  CHECK(RunCli("run --quiet --loads \"" + ShortLoads().string() + "\" --out \"" + out.string() + "\" --resume",
               &err) == 0);
  CHECK(test::ReadFileBytes(out / "summary.json") == before);
}

TEST_CASE("A checkpoint is not resumed by a run with other model parameters, and the folder is left as it was",
          "[workflow][resume][bad-input]") {
  const fs::path out = Dir() / "other-run";
  KillAfterCheckpoint(StartRun(out, false), out, 0, 0);
  const std::string summary = test::ReadFileBytes(out / "summary.json");
  std::string err;
  CHECK(RunCli("run --quiet --loads \"" + ShortLoads().string() + "\" --out \"" + out.string() +
                   "\" --resume --set patellar_tendon.stiffness_N_per_mm=300",
               &err) != 0);
  CHECK_THAT(err, Catch::Contains((out / "checkpoint.bin").string()) && Catch::Contains("another run"));
  CHECK(test::ReadFileBytes(out / "summary.json") == summary);
  // No checkpoint at all: the error names the file it looked for.
  const fs::path empty = Dir() / "never-run";
  CHECK(RunCli("run --quiet --loads \"" + ShortLoads().string() + "\" --out \"" + empty.string() + "\" --resume",
               &err) != 0);
  CHECK_THAT(err, Catch::Contains((empty / "checkpoint.bin").string()) && Catch::Contains("no checkpoint"));
}

}  // namespace kneesim
