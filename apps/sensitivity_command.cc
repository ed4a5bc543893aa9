// `kneesim sensitivity`: which parameters set each result, by global sensitivity
// analysis over a sweep (docs/sensitivity.md).
//   kneesim sensitivity [run options] --method morris|sobol --param KEY=LOW:HIGH ...
//                       [--output COLUMN ...] [--trajectories R] [--levels P]
//                       [--base-samples N] [--seed S] [--bootstrap B] [--workers N]
//                       [--python PROGRAM] --out DIR
//   ... --slurm-array N [--slurm-option=...]   writes the cases as a Slurm job array
//   ... --analyze                              only the indices, from DIR/summary.csv
// DIR/sensitivity/problem.json holds the design; plot/kneesim_sensitivity.py draws the
// sample with SALib (DIR/sensitivity/samples.csv), the cases run on the sweep engine
// into DIR (a sweep folder: all cores, resumable), and the same script computes the
// indices of each output column of DIR/summary.csv (indices.csv, indices.json,
// figures/, report.md). Exit codes: 0 written; 3 bad input; 4 a case failed (the
// indices need every case; the others are kept); 7 no Python with SALib.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/workflow/output_folder.h"
#include "kneesim/workflow/parameter_sweep.h"
#include "option_checks.h"
#include "run_options.h"

namespace kneesim::app {
namespace {

namespace fs = std::filesystem;

struct SensitivityOptions {
  std::string method;
  std::vector<std::string> parameters;  ///< KEY=LOW:HIGH
  std::vector<std::string> outputs;
  int trajectories = 10;  ///< Morris: r
  int levels = 4;         ///< Morris: p
  int base_samples = 128;  ///< Sobol': N
  std::uint64_t seed = 1;
  int bootstrap = 1000;
  int workers = 0;
  std::string python;
  bool analyze_only = false;
  int slurm_array = 0;
  std::vector<std::string> slurm_options;
};

// The default outputs: what the published sweep and an implant designer look at first.
const std::vector<std::string> kDefaultOutputs = {"peak_pf_force_N", "peak_total_tibial_force_N",
                                                  "medial_share_at_peak_total_force", "peak_patella_shift_mm",
                                                  "peak_pf_pressure_MPa", "peak_tibial_pressure_MPa"};

// KEY=LOW:HIGH, a real-valued key whose bounds it accepts.
nlohmann::json ParseRange(const std::string& text) {
  const std::size_t equals = text.find('=');
  const std::size_t colon = text.find(':', equals == std::string::npos ? 0 : equals);
  if (equals == std::string::npos || colon == std::string::npos)
    throw InputError("--param", text, "expected KEY=LOW:HIGH, e.g. patellar_tendon.stiffness_N_per_mm=300:1000");
  const std::string key = text.substr(0, equals);
  const ParameterInfo* info = FindParameter(key);
  if (!info) throw InputError("--param", "key " + key, "unknown parameter (`kneesim parameters` lists them all)");
  if (info->type != ParameterType::kReal)
    throw InputError("--param", "key " + key,
                     "is not a real-valued parameter: the designs sample continuous ranges (use kneesim sweep "
                     "--grid for whole numbers and text)");
  const std::string low_text = text.substr(equals + 1, colon - equals - 1), high_text = text.substr(colon + 1);
  KneeParameters check;
  SetParameter(&check, key, low_text, "--param " + key + " (low)");  // in the key's range, a number
  SetParameter(&check, key, high_text, "--param " + key + " (high)");
  const double low = std::stod(low_text), high = std::stod(high_text);
  if (!(low < high)) throw InputError("--param", text, "LOW must be below HIGH");
  return {{"key", key}, {"low", low}, {"high", high}};
}

bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

nlohmann::json BuildProblem(const SensitivityOptions& o) {
  if (o.method != "morris" && o.method != "sobol")
    throw InputError("--method", o.method, "expected morris (screening) or sobol (variance-based indices)");
  if (o.parameters.size() < 2) throw InputError("--param", "", "give at least two --param KEY=LOW:HIGH");
  nlohmann::json problem;
  problem["method"] = o.method;
  problem["parameters"] = nlohmann::json::array();
  for (const std::string& p : o.parameters) {
    nlohmann::json range = ParseRange(p);
    for (const nlohmann::json& other : problem["parameters"])
      if (other["key"] == range["key"]) throw InputError("--param", range["key"].get<std::string>(), "given twice");
    problem["parameters"].push_back(std::move(range));
  }
  if (o.method == "morris") {
    if (o.trajectories < 2) throw InputError("--trajectories", std::to_string(o.trajectories), "needs R >= 2");
    if (o.levels < 2 || o.levels % 2 != 0)
      throw InputError("--levels", std::to_string(o.levels), "needs an even number of grid levels >= 2");
    problem["sample_size"] = o.trajectories;
    problem["levels"] = o.levels;
  } else {
    // Saltelli's estimators keep the Sobol' sequence's balance at powers of two.
    if (!IsPowerOfTwo(o.base_samples) || o.base_samples < 8)
      throw InputError("--base-samples", std::to_string(o.base_samples), "needs a power of two >= 8");
    problem["sample_size"] = o.base_samples;
  }
  problem["seed"] = o.seed;
  if (o.bootstrap < 100) throw InputError("--bootstrap", std::to_string(o.bootstrap), "needs >= 100 resamples");
  problem["bootstrap_resamples"] = o.bootstrap;
  const std::vector<std::string> known = ListSweepSummaryOutputs();
  problem["outputs"] = nlohmann::json::array();
  for (const std::string& output : o.outputs.empty() ? kDefaultOutputs : o.outputs) {
    if (std::find(known.begin(), known.end(), output) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError("--output", output, "not a summary.csv column; one of: " + list);
    }
    problem["outputs"].push_back(output);
  }
  return problem;
}

// The fields that fix the cases: a folder holds one design (its outputs and bootstrap
// may change between analyses).
nlohmann::json DesignOf(const nlohmann::json& problem) {
  nlohmann::json design;
  for (const char* field : {"method", "parameters", "sample_size", "levels", "seed"})
    if (problem.contains(field)) design[field] = problem[field];
  return design;
}

void WriteProblem(const fs::path& dir, const nlohmann::json& problem) {
  const fs::path path = dir / "sensitivity" / "problem.json";
  if (fs::exists(path)) {
    std::ifstream in(path);
    nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
    if (old.is_discarded() || DesignOf(old) != DesignOf(problem))
      throw InputError(path.string(), "",
                       "holds another sensitivity design (" + (old.is_discarded() ? std::string("unreadable") : DesignOf(old).dump()) +
                           "): its cases would not be this one's; choose another --out");
  }
  fs::create_directories(path.parent_path());
  WriteFileAtomically(path, problem.dump(1) + "\n");
}

PythonScript SensitivityScript(const std::string& step, const fs::path& dir, const std::string& python) {
  return {"kneesim_sensitivity.py", {step, dir.string()}, python, "SALib, numpy and matplotlib",
          "run bash tools/setup.sh (it puts SALib 1.4 into the source tree's .venv)"};
}

void RunSensitivity(const RunOptions& run, const SensitivityOptions& o) {
  if (run.out.empty()) throw InputError("--out", "", "kneesim sensitivity needs --out DIR");
  const nlohmann::json problem = BuildProblem(o);
  const fs::path dir = run.out;
  if (o.analyze_only) {
    if (!fs::is_regular_file(dir / "sensitivity" / "samples.csv"))
      throw InputError((dir / "sensitivity" / "samples.csv").string(), "",
                       "missing: --analyze needs a folder whose cases kneesim sensitivity drew");
    WriteProblem(dir, problem);
  } else {
    ClaimSweepFolder(dir, run.force);
    WriteProblem(dir, problem);
    RunPythonScript(SensitivityScript("sample", dir, o.python));
    const fs::path samples = dir / "sensitivity" / "samples.csv";
    if (o.slurm_array > 0) {
      WriteSweepSlurmArray(run, samples.string(), o.slurm_array, o.slurm_options);
      std::cout << "after the merge job: the same kneesim sensitivity command with --analyze computes the indices\n";
      return;
    }
    SweepRequest request;
    request.base = BuildRunRequest(run);
    request.output_dir = dir;
    request.workers = o.workers;
    request.force_output = run.force;
    request.cases = ReadSweepCases(samples);
    std::cerr << "kneesim sensitivity: " << o.method << ", " << problem["parameters"].size() << " keys, "
              << request.cases.size() << " cases of " << request.base.activity << " on " << request.base.implant.name
              << " -> " << run.out << "\n";
    if (!run.quiet && isatty(STDERR_FILENO)) {
      request.on_progress = [](int done, int total, double elapsed) {
        std::fprintf(stderr, "\r  case %d/%d  %.0f s elapsed, about %.0f s left   ", done, total, elapsed,
                     elapsed / done * (total - done));
        if (done == total) std::fprintf(stderr, "\n");
      };
    }
    int failed = 0;
    for (const SweepCaseResult& r : RunSweep(request)) {
      if (r.status == "complete") continue;
      ++failed;
      std::cerr << "  case " << r.index << " (" << r.key << ") " << r.status << ": " << r.error << "\n";
    }
    if (failed > 0) {
      std::cerr << "kneesim sensitivity: " << failed << " of " << request.cases.size()
                << " cases did not complete; the indices need every case (the completed ones are kept, and a "
                   "run again with other solver settings skips them)\n";
      throw CommandExit{kExitNumerical};
    }
  }
  RunPythonScript(SensitivityScript("analyze", dir, o.python));
  std::cout << "report: " << (dir / "sensitivity" / "report.md").string() << "\n";
}

}  // namespace

void AddSensitivityCommand(CLI::App& app) {
  auto run = std::make_shared<RunOptions>();
  auto o = std::make_shared<SensitivityOptions>();
  CLI::App* command = app.add_subcommand(
      "sensitivity",
      "Global sensitivity of the results to parameters: Morris elementary effects or Sobol' first-order and total "
      "indices with bootstrap intervals (SALib), over cases run as a sweep into --out (resumable).");
  AddRunOptions(command, run);
  command->add_option("--out", run->out, "sensitivity folder: new, empty, or one this command wrote")
      ->check(NonEmptyText());
  command->add_flag("--force", run->force, "write into --out even if it holds files kneesim did not write");
  command->add_option("--method", o->method, "morris (screening, r (k + 1) cases) or sobol (N (k + 2) cases)")
      ->required();
  command->add_option("--param", o->parameters, "KEY=LOW:HIGH, a real-valued parameter and its range (repeatable)")
      ->required();
  command->add_option("--output", o->outputs,
                      "a summary.csv column to analyse (repeatable; default: peak PF and tibial forces, the medial "
                      "share, the patellar shift, the peak pressures)");
  command->add_option("--trajectories", o->trajectories, "Morris: trajectories r")->capture_default_str();
  command->add_option("--levels", o->levels, "Morris: grid levels p (even)")->capture_default_str();
  command->add_option("--base-samples", o->base_samples, "Sobol': base sample N (a power of two)")
      ->capture_default_str();
  command->add_option("--seed", o->seed, "seed of the Morris design and of the bootstrap")->capture_default_str();
  command->add_option("--bootstrap", o->bootstrap, "bootstrap resamples of the confidence intervals")
      ->capture_default_str();
  command->add_option("--workers", o->workers, "worker threads, >= 1 (default: every core)")
      ->check(WholeNumberAtLeast(1));
  command->add_option("--python", o->python,
                      "Python interpreter with SALib (default $KNEESIM_PYTHON, else the source tree's .venv, "
                      "python3, /usr/bin/python3)");
  command->add_flag("--analyze", o->analyze_only, "compute the indices from --out's summary.csv, running no case");
  CLI::Option* slurm = command->add_option("--slurm-array", o->slurm_array,
                                           "write the cases as a Slurm job array of N tasks (runs no case)");
  command->add_option("--slurm-option", o->slurm_options, "an sbatch option, written --slurm-option=--partition=x");
  command->callback([run, o, slurm] {
    if (slurm->count() > 0 && o->slurm_array < 1)
      throw InputError("--slurm-array", std::to_string(o->slurm_array), "needs N >= 1 array tasks");
    RunSensitivity(*run, *o);
  });
}

}  // namespace kneesim::app
