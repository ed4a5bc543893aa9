#include "kneesim/workflow/simulation_run.h"

#include <algorithm>
#include <chrono>

#include "kneesim/common/error.h"
#include "kneesim/common/hash.h"
#include "kneesim/config/configuration.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/model/knee_model.h"
#include "kneesim/output/results_table.h"
#include "kneesim/solvers/quasi_static_cycle.h"

namespace kneesim {

const char* GetKneesimVersion() { return KNEESIM_VERSION; }

namespace {
nlohmann::json DescribeInputs(const RunRequest& request) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const InputFile& input : request.inputs) {
    nlohmann::json entry = {{"role", input.role}, {"path", input.path}};
    if (std::filesystem::is_regular_file(input.path)) entry["fnv1a64"] = CalcFileHash(input.path);
    inputs.push_back(entry);
  }
  return inputs;
}

nlohmann::json DescribeParameters(const KneeParameters& parameters) {
  nlohmann::json j = nlohmann::json::object();
  for (const ParameterInfo& info : ListParameters()) j[info.key] = GetParameter(parameters, info.key);
  return j;
}
}  // namespace

RunOutcome RunSimulation(const RunRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code error;
  std::filesystem::create_directories(request.output_dir, error);
  if (error) throw InputError(request.output_dir.string(), "", "cannot create the results folder: " + error.message());

  nlohmann::json summary_json;
  summary_json["kneesim_version"] = GetKneesimVersion();
  summary_json["complete"] = false;
  summary_json["activity"] = request.activity;
  summary_json["implant"] = request.implant.name;
  summary_json["loads"] = {{"source", request.loads.source}, {"samples", request.loads.samples.size()}};
  summary_json["inputs"] = DescribeInputs(request);
  summary_json["parameters"] = DescribeParameters(request.parameters);
  const std::filesystem::path summary_path = request.output_dir / "summary.json";
  // Mark the folder incomplete before the first sample: a killed run is never
  // mistaken for a finished one.
  WriteFileAtomically(summary_path, summary_json.dump(2) + "\n");
  WriteFileAtomically(request.output_dir / "configuration.toml", FormatConfiguration(request.parameters));

  const KneeModel model(request.implant, request.parameters);
  const QuasiStaticCycleSolver solver(model);
  KneeState state = solver.MakeInitialState();
  ResultsCsvWriter writer(request.output_dir / "results.csv", request.loads.has_moments);
  std::vector<SampleResult> results;
  results.reserve(request.loads.samples.size());
  RunOutcome outcome;
  const int total = int(request.loads.samples.size());
  try {
    solver.SolveCycle(request.loads, &state, [&](const SampleResult& result) {
      writer.Append(result);
      results.push_back(result);
      if (request.on_progress) request.on_progress(result, int(results.size()), total);
    });
    outcome.complete = true;
  } catch (const NumericalError& e) {
    outcome.error = e.what();
  }
  outcome.samples_solved = int(results.size());
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.summary = CalcRunSummary(results);

  summary_json["complete"] = outcome.complete;
  if (!outcome.complete) summary_json["error"] = outcome.error;
  summary_json["samples_solved"] = outcome.samples_solved;
  // Times live here only, so that results.csv is byte-identical between runs.
  summary_json["wall_time_s"] = outcome.wall_time_s;
  double slowest_sample_s = 0.0;
  for (const SampleResult& r : results) slowest_sample_s = std::max(slowest_sample_s, r.diagnostics.wall_time);
  summary_json["slowest_sample_s"] = slowest_sample_s;
  summary_json["results"] = ToJson(outcome.summary);
  WriteFileAtomically(summary_path, summary_json.dump(2) + "\n");
  return outcome;
}

}  // namespace kneesim
