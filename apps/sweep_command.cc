// `kneesim sweep`: many runs that differ in configuration parameters.
//   kneesim sweep [run options] (--grid KEY=VALUES ... | --cases FILE.csv |
//                  --sample KEY=DIST ... --count N [--seed S]) --out DIR
//                 [--workers N] [--shard I/N]
//   kneesim sweep merge --out DIR SHARD_DIR...
// VALUES: v1,v2,... or start:step:stop. DIST: uniform:LOW:HIGH or
// normal:MEAN:SD:LOW:HIGH. Every case gets a results folder DIR/cases/HASH; DIR/summary.csv
// has one row per case. Exit code 0 when every case completed, 4 when any failed (its
// row says why; the others ran).

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "kneesim/common/error.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/workflow/parameter_sweep.h"
#include "run_options.h"

namespace kneesim::app {
namespace {

struct SweepOptions {
  std::vector<std::string> grid, sample;
  std::string cases;
  int count = 0;
  std::uint64_t seed = 1;
  int workers = 0;
  std::string shard = "0/1";
  std::vector<std::string> merge_inputs;
  std::string merge_out;
};

void ParseShard(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    *index = std::stoi(text.substr(0, slash));
    *count = std::stoi(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("--shard", text, "expected I/N, e.g. 0/4");
  }
  if (*count < 1 || *index < 0 || *index >= *count)
    throw InputError("--shard", text, "needs 0 <= I < N");
}

void RunSweepCommand(const RunOptions& run, const SweepOptions& o) {
  if (run.out.empty()) throw InputError("--out", "", "kneesim sweep needs --out DIR");
  const int sources = int(!o.grid.empty()) + int(!o.cases.empty()) + int(!o.sample.empty());
  if (sources != 1) throw InputError("kneesim sweep", "", "give exactly one of --grid, --cases, --sample");
  SweepRequest request;
  request.base = BuildRunRequest(run);
  request.output_dir = run.out;
  request.workers = o.workers;
  ParseShard(o.shard, &request.shard_index, &request.shard_count);
  if (!o.grid.empty()) {
    std::vector<SweepAxis> axes;
    for (const std::string& g : o.grid) axes.push_back(ParseSweepAxis(g, "--grid"));
    request.cases = MakeGridCases(axes);
  } else if (!o.cases.empty()) {
    request.cases = ReadSweepCases(o.cases);
  } else {
    if (o.count < 1) throw InputError("--count", std::to_string(o.count), "--sample needs --count N >= 1");
    std::vector<SweepDistribution> distributions;
    for (const std::string& s : o.sample) distributions.push_back(ParseSweepDistribution(s, "--sample"));
    request.cases = MakeRandomCases(distributions, o.count, o.seed);
  }
  const bool terminal = !run.quiet && isatty(STDERR_FILENO);
  std::cerr << "kneesim sweep: " << request.cases.size() << " cases (shard " << o.shard << ") of "
            << request.base.activity << " on " << request.base.implant.name << " -> " << run.out << "\n";
  if (terminal) {
    request.on_progress = [](int done, int total, double elapsed) {
      std::fprintf(stderr, "\r  case %d/%d  %.0f s elapsed, about %.0f s left   ", done, total, elapsed,
                   elapsed / done * (total - done));
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  const std::vector<SweepCaseResult> results = RunSweep(request);
  int failed = 0;
  for (const SweepCaseResult& r : results) failed += r.status != "complete";
  std::cout << results.size() - failed << "/" << results.size() << " cases complete; summary: "
            << (std::filesystem::path(run.out) / "summary.csv").string() << "\n";
  for (const SweepCaseResult& r : results)
    if (r.status != "complete") std::cerr << "  case " << r.index << " (" << r.key << ") " << r.status << ": " << r.error << "\n";
  if (failed > 0) throw CommandExit{kExitNumerical};
}

void MergeShards(const SweepOptions& o) {
  std::vector<std::filesystem::path> shards(o.merge_inputs.begin(), o.merge_inputs.end());
  const int cases = MergeSweepSummaries(shards, o.merge_out);
  std::cout << cases << " cases merged into " << (std::filesystem::path(o.merge_out) / "summary.csv").string() << "\n";
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto run = std::make_shared<RunOptions>();
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run many cases that differ in configuration parameters, on every core; DIR/summary.csv has one "
               "row per case, DIR/cases/HASH the results folder of each. A case done before is skipped.");
  AddRunOptions(sweep, run);
  sweep->add_option("--out", run->out, "sweep folder");
  sweep->add_option("--grid", options->grid,
                    "KEY=v1,v2,... or KEY=start:step:stop; repeat for the cartesian product");
  sweep->add_option("--cases", options->cases, "a CSV table of cases: a header of parameter keys, a row per case");
  sweep->add_option("--sample", options->sample,
                    "KEY=uniform:LOW:HIGH or KEY=normal:MEAN:SD:LOW:HIGH (Monte Carlo; repeatable)");
  sweep->add_option("--count", options->count, "number of random cases for --sample");
  sweep->add_option("--seed", options->seed, "seed of the random cases")->capture_default_str();
  sweep->add_option("--workers", options->workers, "worker threads (default: every core)");
  sweep->add_option("--shard", options->shard, "run the cases with index % N == I (for job arrays)")
      ->capture_default_str();
  CLI::App* merge = sweep->add_subcommand("merge", "Combine the summaries of a sharded sweep.");
  merge->add_option("--out", options->merge_out, "merged sweep folder")->required();
  merge->add_option("shards", options->merge_inputs, "the shards' sweep folders")->required();
  merge->callback([options] { MergeShards(*options); });
  sweep->callback([sweep, run, options] {
    if (sweep->got_subcommand("merge")) return;
    RunSweepCommand(*run, *options);
  });
}

}  // namespace kneesim::app
