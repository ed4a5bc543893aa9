#pragma once
// Parameter sweeps: many runs of one activity that differ in configuration
// parameters, each into its own results folder, summarised one row per case.
//
// Cases come from a grid (the cartesian product of value lists per key), a table,
// or random sampling with a seed. Each case's folder is named by a hash of its full
// configuration and inputs, so a sweep run again skips the cases that completed and
// a killed sweep loses only the cases in flight. Cases run on worker threads; each
// case's results do not depend on the number of workers.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "kneesim/workflow/simulation_run.h"

namespace kneesim {

/// One key and its values, as texts the configuration parses (ApplyOverride).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// "KEY=v1,v2,..." or "KEY=start:step:stop" (inclusive, step > 0 going up or < 0
/// going down). Throws InputError naming `source` and the text when malformed or
/// when KEY is not a parameter.
SweepAxis ParseSweepAxis(const std::string& text, const std::string& source);

/// A case: KEY=VALUE assignments on top of the base parameters, in axis order.
struct SweepCase {
  std::vector<std::pair<std::string, std::string>> assignments;
};

/// The cartesian product of the axes; the last axis varies fastest.
std::vector<SweepCase> MakeGridCases(const std::vector<SweepAxis>& axes);

/// Random sampling for Monte Carlo studies: "KEY=uniform:LOW:HIGH" or
/// "KEY=normal:MEAN:SD:LOW:HIGH" (a normal truncated to [LOW, HIGH] by redrawing).
struct SweepDistribution {
  std::string key;
  bool normal = false;
  double a = 0.0, b = 0.0;      ///< uniform: low, high; normal: mean, sd
  double low = 0.0, high = 0.0;  ///< bounds
};
SweepDistribution ParseSweepDistribution(const std::string& text, const std::string& source);
/// `count` cases drawn with a 64-bit seed; the same seed gives the same cases on
/// every machine (the generator is specified, not the standard library's).
std::vector<SweepCase> MakeRandomCases(const std::vector<SweepDistribution>& distributions, int count,
                                       std::uint64_t seed);

/// Cases from a CSV table: a header of parameter keys, one case per row. Throws
/// InputError naming the file, line and column of a bad cell. With a `name_column`
/// (e.g. "specimen"), a header cell of that name is a column of case names, not a
/// parameter: its cells go to *names in row order ("" for every row without it).
std::vector<SweepCase> ReadSweepCases(const std::filesystem::path& path, const std::string& name_column = "",
                                      std::vector<std::string>* names = nullptr);

struct SweepRequest {
  RunRequest base;  ///< implant, loads, base parameters, inputs, activity; output_dir unused
  std::vector<SweepCase> cases;
  std::filesystem::path output_dir;  ///< summary.csv and cases/HASH/
  int workers = 0;                   ///< 0: every core
  int shard_index = 0, shard_count = 1;  ///< run the cases with index % count == shard_index
  /// Write into output_dir even if it is not empty and not a kneesim sweep folder
  /// (ClaimSweepFolder); never into the filesystem root.
  bool force_output = false;
  /// After each case: (cases finished, cases in this shard, seconds since start).
  std::function<void(int, int, double)> on_progress;
};

struct SweepCaseResult {
  int index = 0;  ///< in SweepRequest::cases
  SweepCase sweep_case;
  std::string key;     ///< configuration hash = folder name under cases/
  /// "complete", "incomplete" (a sample failed), "implausible" (base.strict_plausibility:
  /// a plausibility warning stopped it), "error" (bad input or no result)
  std::string status;
  std::string error;
  double wall_time_s = 0.0;
  nlohmann::json summary;  ///< the case's summary.json
};

/// Fills status, error, wall time and summary of `result` from a case folder's finished
/// summary.json, as RunSweep does for a case done before; false if the case has not
/// finished (no summary, or stopped on a plausibility warning in a sweep that is not
/// `strict`).
bool ReadFinishedSweepCase(const std::filesystem::path& case_folder, bool strict, SweepCaseResult* result);

/// The folder key of a case: a hash of its complete configuration and inputs.
std::string CalcSweepCaseKey(const RunRequest& base, const SweepCase& sweep_case);

/// Runs (or skips, when done before) the shard's cases and writes summary.csv in case
/// order. Never throws for a failing case: its row records the error. Throws
/// InputError, before any case runs, if output_dir is neither new, empty nor a kneesim
/// sweep folder (marker .kneesim-sweep) and !force_output, or is the filesystem root.
std::vector<SweepCaseResult> RunSweep(const SweepRequest& request);

/// The result columns of a sweep's summary.csv after its keys, status and wall time,
/// in order (docs/usage.md, "Sweeps"): the outputs `kneesim sensitivity` can analyse.
std::vector<std::string> ListSweepSummaryOutputs();

/// summary.csv: case, key, the swept keys, status, wall_time_s, the peaks of
/// summary.json (the down-movement patellar peaks, the PF force, ...), error.
void WriteSweepSummary(const std::filesystem::path& path, const std::vector<std::string>& keys,
                       const std::vector<SweepCaseResult>& results);

/// Combines the summary.csv of a sharded sweep's folders into `output_dir`/summary.csv,
/// rows in case order; returns the number of cases. Throws InputError naming the file
/// when a summary is missing, its columns differ, or a case appears twice, and as
/// RunSweep does for output_dir.
int MergeSweepSummaries(const std::vector<std::filesystem::path>& shard_dirs,
                        const std::filesystem::path& output_dir, bool force_output = false);

}  // namespace kneesim
