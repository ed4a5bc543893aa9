// `kneesim sweep`: many runs that differ in configuration parameters.
//   kneesim sweep [run options] (--grid KEY=VALUES ... | --cases FILE.csv |
//                  --sample KEY=DIST ... --count N [--seed S]) --out DIR
//                 [--workers N] [--shard I/N]
//   kneesim sweep [run options] (--grid ... | --cases ... | --sample ...) --out DIR
//                 --slurm-array N [--slurm-option=--partition=x ...]
//   kneesim sweep merge --out DIR SHARD_DIR...
// VALUES: v1,v2,... or start:step:stop. DIST: uniform:LOW:HIGH or
// normal:MEAN:SD:LOW:HIGH. Every case gets a results folder DIR/cases/HASH; DIR/summary.csv
// has one row per case. Exit code 0 when every case completed, 4 when any failed (its
// row says why; the others ran); with --strict, 8 when every failed case is
// "implausible" (stopped on a plausibility warning). With --slurm-array no case runs: the options are
// checked as for a sweep, then DIR/slurm/ gets a job array of N shards, a merge job and
// submit.sh (apps/slurm_script.h).

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "option_checks.h"
#include "kneesim/workflow/output_folder.h"
#include "kneesim/common/error.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/workflow/parameter_sweep.h"
#include "run_options.h"
#include "slurm_script.h"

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
  bool merge_force = false;
  int slurm_array = 0;  ///< --slurm-array N: write the Slurm job-array scripts instead of running
  std::vector<std::string> slurm_options;
};

// Checks the options as a sweep does and returns the request (RunSweep then checks
// every case's assignments). Throws InputError naming the bad option.
SweepRequest BuildSweepRequest(const RunOptions& run, const SweepOptions& o) {
  if (run.out.empty()) throw InputError("--out", "", "kneesim sweep needs --out DIR");
  const int sources = int(!o.grid.empty()) + int(!o.cases.empty()) + int(!o.sample.empty());
  if (sources != 1) throw InputError("kneesim sweep", "", "give exactly one of --grid, --cases, --sample");
  SweepRequest request;
  request.base = BuildRunRequest(run);
  request.output_dir = run.out;
  request.workers = o.workers;
  request.force_output = run.force;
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
  return request;
}

void RunSweepCommand(const RunOptions& run, const SweepOptions& o) {
  SweepRequest request = BuildSweepRequest(run, o);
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
  int failed = 0, implausible = 0;
  for (const SweepCaseResult& r : results) {
    failed += r.status != "complete";
    implausible += r.status == "implausible";
  }
  std::cout << results.size() - failed << "/" << results.size() << " cases complete; summary: "
            << (std::filesystem::path(run.out) / "summary.csv").string() << "\n";
  for (const SweepCaseResult& r : results)
    if (r.status != "complete") std::cerr << "  case " << r.index << " (" << r.key << ") " << r.status << ": " << r.error << "\n";
  // Only implausible cases (--strict): exit 8; any other failure: 4.
  if (failed > 0) throw CommandExit{failed == implausible ? kExitImplausible : kExitNumerical};
}

std::string Absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

// The run and case options of this sweep as arguments of `kneesim sweep`, every file
// by its absolute path, so that an array task started in any folder runs the same
// cases. (A case's folder name hashes its input paths: these cases get other folders
// than the same sweep given relative paths.)
std::vector<std::string> SweepArguments(const RunOptions& run, const SweepOptions& o) {
  std::vector<std::string> a;
  auto add = [&a](const std::string& option, const std::string& value) {
    a.push_back(option);
    a.push_back(value);
  };
  if (!run.loads.empty())
    add("--loads", Absolute(run.loads));
  else
    add("--activity", run.activity);
  // The implant: a name (gc6, generated:SIZE, a committed kneesim-uc-sizeN) or a file.
  const bool implant_is_name = run.implant == "gc6" || run.implant.rfind("generated:", 0) == 0 ||
                               !std::filesystem::exists(run.implant);
  add("--implant", implant_is_name ? run.implant : Absolute(run.implant));
  if (!run.config.empty()) add("--config", Absolute(run.config));
  for (const std::string& set : run.sets) add("--set", set);
  char body_weight[64];  // shortest text that reads back as the same double
  const auto written = std::to_chars(body_weight, body_weight + sizeof body_weight, run.body_weight_N);
  add("--body-weight-N", std::string(body_weight, written.ptr));
  add("--side", run.side);
  add("--force-on", run.force_on);
  if (run.strict) a.push_back("--strict");
  if (run.no_placement_check) a.push_back("--no-placement-check");
  for (const std::string& g : o.grid) add("--grid", g);
  if (!o.cases.empty()) add("--cases", Absolute(o.cases));
  for (const std::string& s : o.sample) add("--sample", s);
  if (!o.sample.empty()) {
    add("--count", std::to_string(o.count));
    add("--seed", std::to_string(o.seed));
  }
  return a;
}

// --slurm-array N: checks the sweep as RunSweep would, then writes DIR/slurm/.
void WriteSlurmArray(const RunOptions& run, const SweepOptions& o) {
  const std::string n = std::to_string(o.slurm_array);
  if (o.slurm_array < 1) throw InputError("--slurm-array", n, "needs N >= 1 array tasks");
  if (o.shard != "0/1")
    throw InputError("--shard", o.shard, "--slurm-array " + n + " makes the shards itself; drop --shard");
  if (o.workers != 0)
    throw InputError("--workers", std::to_string(o.workers),
                     "array tasks use ${SLURM_CPUS_PER_TASK:-1} workers; ask for CPUs with "
                     "--slurm-option=--cpus-per-task=N instead");
  const SweepRequest request = BuildSweepRequest(run, o);
  for (const SweepCase& sweep_case : request.cases) CalcSweepCaseKey(request.base, sweep_case);  // checks every assignment
  if (o.slurm_array > int(request.cases.size()))
    throw InputError("--slurm-array", n,
                     "more array tasks than the sweep's " + std::to_string(request.cases.size()) + " cases");
  // DIR gets slurm/, shards/ and the merged summary.csv: a sweep folder.
  ClaimSweepFolder(Absolute(run.out), run.force);
  SlurmArrayPlan plan;
  plan.kneesim_path = std::filesystem::read_symlink("/proc/self/exe");
  plan.sweep_dir = Absolute(run.out);
  plan.sweep_arguments = SweepArguments(run, o);
  // Where the shipped loads, meshes and the Grand Challenge 6 implant were found
  // (apps/resources.cc): the same for the tasks, whatever the submitting shell has.
  for (const char* name : {"KNEESIM_DATA_DIR", "KNEESIM_SHARED_DIR"})
    if (const char* value = std::getenv(name)) plan.environment.emplace_back(name, value);
  plan.task_count = o.slurm_array;
  plan.sbatch_options = o.slurm_options;
  const std::filesystem::path slurm_dir = WriteSlurmArrayScripts(plan);
  std::cout << "kneesim sweep: " << request.cases.size() << " cases in " << n << " Slurm array tasks; scripts in "
            << slurm_dir.string() << "\n  submit: bash " << (slurm_dir / "submit.sh").string()
            << "  (prints ARRAY_JOB_ID MERGE_JOB_ID; the merged summary: "
            << (plan.sweep_dir / "summary.csv").string() << ")\n";
}

void MergeShards(const SweepOptions& o) {
  std::vector<std::filesystem::path> shards(o.merge_inputs.begin(), o.merge_inputs.end());
  const int cases = MergeSweepSummaries(shards, o.merge_out, o.merge_force);
  std::cout << cases << " cases merged into " << (std::filesystem::path(o.merge_out) / "summary.csv").string() << "\n";
}

}  // namespace

void WriteSweepSlurmArray(const RunOptions& run, const std::string& cases_csv, int tasks,
                          const std::vector<std::string>& sbatch_options) {
  SweepOptions o;
  o.cases = cases_csv;
  o.slurm_array = tasks;
  o.slurm_options = sbatch_options;
  WriteSlurmArray(run, o);
}

void AddSweepCommand(CLI::App& app) {
  auto run = std::make_shared<RunOptions>();
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run many cases that differ in configuration parameters, on every core; DIR/summary.csv has one "
               "row per case, DIR/cases/HASH the results folder of each. A case done before is skipped.");
  AddRunOptions(sweep, run);
  sweep->add_option("--out", run->out, "sweep folder: new, empty, or a kneesim sweep folder")->check(NonEmptyText());
  sweep->add_flag("--force", run->force, "write into --out even if it holds files kneesim did not write (never into /)");
  sweep->add_option("--grid", options->grid,
                    "KEY=v1,v2,... or KEY=start:step:stop; repeat for the cartesian product");
  sweep->add_option("--cases", options->cases, "a CSV table of cases: a header of parameter keys, a row per case");
  sweep->add_option("--sample", options->sample,
                    "KEY=uniform:LOW:HIGH or KEY=normal:MEAN:SD:LOW:HIGH (Monte Carlo; repeatable)");
  sweep->add_option("--count", options->count, "number of random cases for --sample");
  sweep->add_option("--seed", options->seed, "seed of the random cases")->capture_default_str();
  sweep->add_option("--workers", options->workers, "worker threads, >= 1 (default: every core)")
      ->check(WholeNumberAtLeast(1));
  sweep->add_option("--shard", options->shard, "run the cases with index % N == I (for job arrays)")
      ->capture_default_str()
      ->check(ShardSyntax());
  CLI::App* merge = sweep->add_subcommand("merge", "Combine the summaries of a sharded sweep.");
  merge->add_option("--out", options->merge_out, "merged sweep folder")->required()->check(NonEmptyText());
  merge->add_flag("--force", options->merge_force, "write into --out even if it holds files kneesim did not write");
  merge->add_option("shards", options->merge_inputs, "the shards' sweep folders")->required();
  merge->callback([options] { MergeShards(*options); });
  CLI::Option* slurm_array = sweep->add_option("--slurm-array", options->slurm_array,
                    "write DIR/slurm/: a Slurm job array of N shard tasks, a merge job and submit.sh "
                    "(runs no case)");
  sweep->add_option("--slurm-option", options->slurm_options,
                    "an sbatch option for both jobs, written --slurm-option=--partition=x (repeatable)");
  sweep->callback([sweep, slurm_array, run, options] {
    if (sweep->got_subcommand("merge")) return;
    if (slurm_array->count() > 0) return WriteSlurmArray(*run, *options);
    if (!options->slurm_options.empty())
      throw InputError("--slurm-option", options->slurm_options.front(), "only goes with --slurm-array N");
    RunSweepCommand(*run, *options);
  });
}

}  // namespace kneesim::app
