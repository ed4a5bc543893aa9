// `kneesim study FILE.toml --out DIR`: a paired study over a cohort of virtual
// specimens (docs/studies.md).
//   kneesim study FILE.toml --out DIR [--workers N] [--shard I/N] [--force] [--quiet]
//                 [--no-plot] [--python PROGRAM]
//   kneesim study FILE.toml --out DIR --slurm-array N [--slurm-option=--partition=x ...]
// Every specimen runs in every configuration as one sweep (DIR/summary.csv, DIR/cases/);
// then DIR/statistics/, DIR/study.json, DIR/report.md, and the figures (DIR/figures/,
// plot/kneesim_study_plot.py). Exit code 0 when every case completed and the figures
// were drawn; 4 when a case failed (it is left out of the statistics, which are written
// all the same); 7 when every case completed but no Python with matplotlib was found
// (the study is complete but for its figures); 3 for a bad study file.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "kneesim/common/error.h"
#include "kneesim/workflow/output_folder.h"
#include "kneesim/workflow/run_inputs.h"
#include "kneesim/workflow/study.h"
#include "option_checks.h"
#include "run_options.h"
#include "resources.h"
#include "slurm_script.h"

namespace kneesim::app {
namespace {

namespace fs = std::filesystem;

struct StudyOptions {
  std::string file;
  std::string out;
  int workers = 0;
  std::string shard = "0/1";
  bool force = false;
  bool quiet = false;
  bool no_plot = false;
  std::string python;
  int slurm_array = 0;
  std::vector<std::string> slurm_options;
};

std::string Absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

// The base run of the study, read as `kneesim run` reads its options.
RunRequest BuildBaseRun(const StudyDefinition& study) {
  return BuildStudyRunRequest(study, {DataDir(), SharedDir()});
}

std::string Format(double v, int precision = 3) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", precision, v);
  return text;
}

void PrintSummary(const StudyDefinition& study, const StudyResult& result) {
  const std::string& reference = study.configurations[std::size_t(study.reference_index)].name;
  std::cout << "mean difference to " << reference << " over the cycle (mean over specimens, "
            << Format(study.confidence_level * 100, 0) << " % CI):\n";
  for (const StudyCycleDifference& d : result.cycle_differences)
    std::printf("  %-24s %-24s n=%-3d %9s  [%s, %s]\n", d.configuration.c_str(), d.quantity.c_str(), d.n,
                Format(d.mean).c_str(), Format(d.ci_low).c_str(), Format(d.ci_high).c_str());
  if (!result.regressions.empty()) std::cout << "regressions:\n";
  for (const StudyRegressionResult& r : result.regressions) {
    std::printf("  %s %s difference (%s - %s) on %s: ", r.regression.summary.c_str(), r.regression.quantity.c_str(),
                r.regression.configuration.c_str(), reference.c_str(), r.regression.parameter.c_str());
    if (r.computed)
      std::printf("slope %s [%s, %s], R^2 %s, p %.3g (n=%d)\n", Format(r.fit.slope, 4).c_str(),
                  Format(r.fit.slope_ci_low, 4).c_str(), Format(r.fit.slope_ci_high, 4).c_str(),
                  Format(r.fit.r_squared).c_str(), r.fit.f_p_value, r.fit.n);
    else
      std::printf("not computed: %s\n", r.error.c_str());
  }
  std::fflush(stdout);
}

// --slurm-array N: checks the study as a run would, then writes DIR/slurm/.
void WriteSlurm(const StudyOptions& o, const StudyRequest& request) {
  const std::string n = std::to_string(o.slurm_array);
  if (o.slurm_array < 1) throw InputError("--slurm-array", n, "needs N >= 1 array tasks");
  if (o.shard != "0/1")
    throw InputError("--shard", o.shard, "--slurm-array " + n + " makes the shards itself; drop --shard");
  if (o.workers != 0)
    throw InputError("--workers", std::to_string(o.workers),
                     "array tasks use ${SLURM_CPUS_PER_TASK:-1} workers; ask for CPUs with "
                     "--slurm-option=--cpus-per-task=N instead");
  const std::vector<SweepCase> cases = MakeStudyCases(request.study);
  for (const SweepCase& c : cases) CalcSweepCaseKey(request.base, c);  // checks every assignment
  if (o.slurm_array > int(cases.size()))
    throw InputError("--slurm-array", n, "more array tasks than the study's " + std::to_string(cases.size()) + " cases");
  ClaimSweepFolder(Absolute(o.out), o.force);
  SlurmArrayPlan plan;
  plan.command = "study";
  plan.kneesim_path = fs::read_symlink("/proc/self/exe");
  plan.sweep_dir = Absolute(o.out);
  plan.sweep_arguments = {Absolute(o.file)};
  if (o.no_plot) plan.sweep_arguments.push_back("--no-plot");
  for (const char* name : {"KNEESIM_DATA_DIR", "KNEESIM_SHARED_DIR", "KNEESIM_PYTHON"})
    if (const char* value = std::getenv(name)) plan.environment.emplace_back(name, value);
  plan.task_count = o.slurm_array;
  plan.sbatch_options = o.slurm_options;
  const fs::path slurm_dir = WriteSlurmArrayScripts(plan);
  std::cout << "kneesim study: " << cases.size() << " cases in " << n << " Slurm array tasks; scripts in "
            << slurm_dir.string() << "\n  submit: bash " << (slurm_dir / "submit.sh").string()
            << "  (the last job writes " << (plan.sweep_dir / "report.md").string() << ")\n";
}

void RunStudyCommand(const StudyOptions& o) {
  StudyRequest request;
  request.study = ReadStudyFile(o.file);
  request.base = BuildBaseRun(request.study);
  request.output_dir = o.out;
  request.workers = o.workers;
  request.force_output = o.force;
  ParseShard(o.shard, &request.shard_index, &request.shard_count);
  if (o.slurm_array != 0 || !o.slurm_options.empty()) {
    if (o.slurm_array == 0)
      throw InputError("--slurm-option", o.slurm_options.front(), "only goes with --slurm-array N");
    return WriteSlurm(o, request);
  }
  const StudyDefinition& study = request.study;
  const std::size_t total = study.specimens.size() * study.configurations.size();
  std::cerr << "kneesim study " << study.name << ": " << study.specimens.size() << " specimens x "
            << study.configurations.size() << " configurations = " << total << " cases (shard " << o.shard
            << ") of " << request.base.activity << " on " << request.base.implant.name << " -> " << o.out << "\n";
  if (!o.quiet && isatty(STDERR_FILENO)) {
    request.on_progress = [](int done, int all, double elapsed) {
      std::fprintf(stderr, "\r  case %d/%d  %.0f s elapsed, about %.0f s left   ", done, all, elapsed,
                   elapsed / done * (all - done));
      if (done == all) std::fprintf(stderr, "\n");
    };
  }
  const StudyResult result = RunStudy(request);
  int failed = 0, not_run = 0;
  for (const StudyCase& c : result.cases) {
    failed += c.status != "complete" && c.status != "not run";
    not_run += c.status == "not run";
  }
  std::cout << result.cases.size() - failed - not_run << "/" << result.cases.size() << " cases complete";
  if (not_run) std::cout << ", " << not_run << " not run yet (other shards)";
  std::cout << "\n";
  for (const std::string& w : result.warnings) std::cerr << "kneesim study: warning: " << w << "\n";
  if (!result.statistics_written) {
    if (failed > 0) throw CommandExit{kExitNumerical};
    return;
  }
  PrintSummary(study, result);
  std::cout << "statistics: " << (fs::path(o.out) / "statistics").string() << "/, "
            << (fs::path(o.out) / "study.json").string() << "\n";
  int code = failed > 0 ? kExitNumerical : kExitOk;
  if (!o.no_plot) {
    try {
      RunPlotScript("kneesim_study_plot.py", o.out, o.python);
    } catch (const CommandExit& e) {
      // The study itself is complete: its statistics are on disk; only figures are missing.
      std::cerr << "kneesim study: the statistics, study.json and report.md are written; the figures are not\n";
      if (code == kExitOk) code = e.code;
    }
  } else {
    std::cout << "report: " << (fs::path(o.out) / "report.md").string() << "\n";
  }
  if (code != kExitOk) throw CommandExit{code};
}

}  // namespace

void AddStudyCommand(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* study = app.add_subcommand(
      "study", "A paired study: every specimen of a cohort in every configuration (docs/studies.md), on every "
               "core; then the statistics (DIR/statistics/, DIR/study.json), DIR/report.md and the figures. "
               "A case done before is skipped.");
  study->add_option("file", o->file, "the study file (TOML)")->required()->check(NonEmptyText());
  study->add_option("--out", o->out, "study folder: new, empty, or a kneesim study or sweep folder")
      ->required()
      ->check(NonEmptyText());
  study->add_flag("--force", o->force, "write into --out even if it holds files kneesim did not write (never into /)");
  study->add_option("--workers", o->workers, "worker threads, >= 1 (default: every core)")->check(WholeNumberAtLeast(1));
  study->add_option("--shard", o->shard,
                    "run the cases with index % N == I (then run the study again without --shard for the "
                    "statistics)")
      ->capture_default_str()
      ->check(ShardSyntax());
  study->add_flag("--quiet", o->quiet, "no progress display");
  study->add_flag("--no-plot", o->no_plot, "no figures (statistics, study.json and report.md only)");
  study->add_option("--python", o->python,
                    "Python interpreter with matplotlib and numpy (default $KNEESIM_PYTHON, else python3, then "
                    "/usr/bin/python3)");
  study->add_option("--slurm-array", o->slurm_array,
                    "write DIR/slurm/: a Slurm job array of N shard tasks, a statistics job and submit.sh (runs "
                    "no case)");
  study->add_option("--slurm-option", o->slurm_options,
                    "an sbatch option for both jobs, written --slurm-option=--partition=x (repeatable)");
  study->callback([o] { RunStudyCommand(*o); });
}

}  // namespace kneesim::app
