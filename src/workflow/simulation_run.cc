#include "kneesim/workflow/simulation_run.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"
#include "kneesim/common/hash.h"
#include "kneesim/common/input_file.h"
#include "kneesim/common/units.h"
#include "kneesim/config/configuration.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/geometry/mesh_io.h"
#include "kneesim/implant/component_placement.h"
#include "kneesim/implant/implant_placement_check.h"
#include "kneesim/model/knee_model.h"
#include "kneesim/output/knee_vtk_writer.h"
#include "kneesim/output/results_table.h"
#include "kneesim/solvers/cycle_solver.h"
#include "kneesim/workflow/output_folder.h"
#include "kneesim/workflow/run_checkpoint.h"

namespace kneesim {

const char* GetKneesimVersion() { return KNEESIM_VERSION; }

namespace {
// The request's input files, and the native patella's mesh when the run reads one
// (its content belongs to the run's identity, as the implant's meshes do).
std::vector<InputFile> ListInputFiles(const RunRequest& request) {
  std::vector<InputFile> files = request.inputs;
  const PatellaParameters& patella = request.parameters.patella;
  if (patella.kind != PatellaKind::kResurfaced && !patella.native.mesh_path.empty())
    files.push_back({"patella_mesh", patella.native.mesh_path});
  return files;
}

nlohmann::json DescribeInputs(const RunRequest& request) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const InputFile& input : ListInputFiles(request)) {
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

// The implant's geometry as loaded, hashed: the run key covers the meshes even when
// the request's inputs do not list their files (a library caller, a generated implant).
std::string CalcGeometryHash(const ImplantDescription& implant) {
  std::uint64_t hash = CalcFnv1a64("");
  for (const ImplantPart* part :
       {&implant.femoral_component, &implant.tibial_insert, &implant.patellar_button, &implant.patella_bone}) {
    for (const TriangleMesh* mesh : {&part->contact_surface_G, &part->body_G}) {
      static_assert(sizeof(Vector3) == 3 * sizeof(double), "vertices are packed");
      hash = CalcFnv1a64(std::string(reinterpret_cast<const char*>(mesh->vertices.data()),
                                     mesh->vertices.size() * sizeof(Vector3)),
                         hash);
      hash = CalcFnv1a64(std::string(reinterpret_cast<const char*>(mesh->triangles.data()),
                                     mesh->triangles.size() * sizeof(mesh->triangles[0])),
                         hash);
      hash = CalcFnv1a64("|", hash);  // parts and meshes apart
    }
  }
  return FormatHash(hash);
}

// The first input of `current` whose content hash differs from the one `stored` (a
// run marker's or summary.json's "inputs") has for the same role and path, described
// as "FILE: ..."; empty if every file is as it was.
std::string DescribeChangedInput(const nlohmann::json& stored, const nlohmann::json& current) {
  if (!stored.is_array()) return "";
  for (const nlohmann::json& now : current) {
    for (const nlohmann::json& then : stored) {
      if (!then.is_object() || then.value("role", "") != now.value("role", "") ||
          then.value("path", "") != now.value("path", ""))
        continue;
      const std::string old_hash = then.value("fnv1a64", ""), new_hash = now.value("fnv1a64", "");
      if (old_hash != new_hash)
        return now.value("path", "") + ": the " + now.value("role", "") + " file changed since the run began " +
               "(content hash " + (new_hash.empty() ? "none: unreadable" : new_hash) + ", the run's was " +
               (old_hash.empty() ? "none" : old_hash) + ")";
    }
  }
  return "";
}

nlohmann::json ToJson(const std::vector<PlausibilityWarning>& warnings) {
  nlohmann::json j = nlohmann::json::array();
  for (const PlausibilityWarning& w : warnings)
    j.push_back({{"sample", w.sample},
                 {"check", w.check},
                 {"value", w.value},
                 {"threshold", w.threshold},
                 {"message", w.message}});
  return j;
}

// Thrown from the sample callback to stop a strict run at an implausible sample.
struct ImplausibleSample {
  PlausibilityWarning warning;
};

std::string DescribeStrictStop(const PlausibilityWarning& w) {
  return "plausibility check failed (--strict): " + FormatPlausibilityWarning(w);
}

}  // namespace

namespace {

// The placement.* and attachments.* keys that differ from their defaults, as
// "key = value" (the values as written in a configuration).
std::string DescribePlacementKeys(const KneeParameters& parameters) {
  const KneeParameters defaults;
  std::string text;
  for (const ParameterInfo& info : ListParameters()) {
    if (info.key.rfind("placement.", 0) != 0 && info.key.rfind("attachments.", 0) != 0) continue;
    const std::string value = GetParameter(parameters, info.key);
    if (value != GetParameter(defaults, info.key)) text += (text.empty() ? "" : ", ") + info.key + " = " + value;
  }
  return text;
}

}  // namespace

void RefuseMisplacingParameters(const ImplantDescription& implant, const KneeParameters& parameters) {
  if (parameters.placement.IsIdentity()) return;
  const std::vector<PlacementCheckResult> given = ListPlacementChecks(CheckImplantPlacement(implant));
  const std::vector<PlacementCheckResult> placed =
      ListPlacementChecks(CheckImplantPlacement(PlaceComponents(implant, parameters.placement)));
  for (std::size_t i = 0; i < placed.size() && i < given.size(); ++i) {
    if (placed[i].pass || !given[i].pass) continue;  // only what the keys broke
    throw InputError("parameters", DescribePlacementKeys(parameters),
                     "the implant placed so fails a placement check it passes as given: " + placed[i].message +
                         " (kneesim implant-info shows the checks; --no-placement-check runs it anyway)");
  }
}

std::vector<PlausibilityWarning> CheckPlacementBeforeSolve(const ImplantDescription& implant) {
  std::vector<PlausibilityWarning> warnings;
  for (const PlacementCheckResult& r : ListPlacementChecks(CheckImplantPlacement(implant))) {
    if (r.pass) continue;
    PlausibilityWarning w;
    w.sample = -1;
    w.check = r.check;
    w.value = r.value;
    w.threshold = r.threshold;
    w.message = "implant " + implant.name + " (" + implant.source + "): " + r.message;
    warnings.push_back(w);
  }
  return warnings;
}

std::string CalcRunKey(const RunRequest& request, bool with_solver_settings) {
  KneeParameters parameters = request.parameters;
  if (!with_solver_settings) parameters.solver = SolverParameters{};
  std::ostringstream identity;
  identity << FormatConfiguration(parameters) << "\nimplant " << request.implant.name << " "
           << request.implant.source << " geometry " << CalcGeometryHash(request.implant) << "\nloads "
           << request.loads.source << " " << request.loads.samples.size() << "\nactivity " << request.activity;
  for (const InputFile& input : ListInputFiles(request)) {
    identity << "\ninput " << input.role << " " << input.path;
    if (std::filesystem::is_regular_file(input.path)) identity << " " << CalcFileHash(input.path);
  }
  return FormatHash(CalcFnv1a64(identity.str()));
}

bool IsRunComplete(const std::filesystem::path& output_dir) {
  if (std::filesystem::exists(output_dir / "checkpoint.bin")) return false;
  if (!std::filesystem::is_regular_file(output_dir / "summary.json")) return false;  // a FIFO would block
  std::ifstream in(output_dir / "summary.json");
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return !j.is_discarded() && j.value("complete", false);
}

RunOutcome RunSimulation(const RunRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  // Whose folder it is, before anything is written or removed.
  const std::string run_key = CalcRunKey(request, true);
  const nlohmann::json marker = ReadRunMarker(request.output_dir);
  const nlohmann::json inputs = DescribeInputs(request);
  RefuseFilesystemRoot(request.output_dir, "--out");  // resumed or not
  // A resumed run is checked against its checkpoint instead, below.
  if (!request.resume) CheckRunFolder(request.output_dir, marker, run_key, request.force_output);
  // Placement keys that put a part off (into another, off its mate): before any file.
  if (request.check_placement) RefuseMisplacingParameters(request.implant, request.parameters);
  std::error_code error;
  std::filesystem::create_directories(request.output_dir, error);
  if (error) throw InputError(request.output_dir.string(), "", "cannot create the results folder: " + error.message());

  const KneeModel model(request.implant, request.parameters);
  const std::unique_ptr<CycleSolver> solver = MakeCycleSolver(model);
  if (request.on_solver_diagnostic) solver->set_diagnostic_sink(request.on_solver_diagnostic);
  // A resumed run checks its checkpoint before it touches any file of the folder.
  const std::filesystem::path checkpoint_path = request.output_dir / "checkpoint.bin";
  RunCheckpoint checkpoint;
  checkpoint.run_key = CalcRunKey(request, false);
  if (request.resume) {
    // A FIFO or a device in its place would block or never end; its size is the
    // checkpoint reader's to judge (it grows with the run).
    CheckInputFile(checkpoint_path, std::numeric_limits<std::uintmax_t>::max(), "checkpoint");
    RunCheckpoint saved = ReadRunCheckpoint(checkpoint_path);
    if (saved.run_key != checkpoint.run_key) {
      // Name the input file that changed, from the hashes the run stored when it began
      // (its marker, or summary.json for a folder made before markers).
      nlohmann::json stored = marker.value("inputs", nlohmann::json());
      if (!stored.is_array() && std::filesystem::is_regular_file(request.output_dir / "summary.json")) {
        std::ifstream in(request.output_dir / "summary.json");
        const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
        if (summary.is_object()) stored = summary.value("inputs", nlohmann::json());
      }
      const std::string changed = DescribeChangedInput(stored, inputs);
      if (!changed.empty())
        throw InputError(changed, "",
                         "cannot resume the run in " + request.output_dir.string() +
                             ": its results would mix two versions of its inputs; start it anew (--force) or "
                             "into another --out");
    }
    if (saved.run_key != checkpoint.run_key)
      throw InputError(checkpoint_path.string(), "run key",
                       "the checkpoint belongs to another run (key " + saved.run_key + ", this run's is " +
                           checkpoint.run_key + "): same implant, loads and model parameters needed to resume");
    if (saved.results.size() > request.loads.samples.size())
      throw InputError(checkpoint_path.string(), "samples",
                       "the checkpoint holds " + std::to_string(saved.results.size()) + " samples, the loads " +
                           std::to_string(request.loads.samples.size()));
    checkpoint = std::move(saved);
  } else {
    // CheckRunFolder allowed it: the folder is new, this run's own, or forced.
    std::filesystem::remove(checkpoint_path, error);  // a stale one from an earlier run
    checkpoint.state = solver->MakeInitialState();
  }

  // The marker first: from here on the folder is this run's (CheckRunFolder).
  WriteRunMarker(request.output_dir, {{"kind", "run"},
                                      {"run_key", run_key},
                                      {"model_key", checkpoint.run_key},
                                      {"kneesim_version", GetKneesimVersion()},
                                      {"inputs", inputs}});
  nlohmann::json summary_json;
  summary_json["kneesim_version"] = GetKneesimVersion();
  summary_json["complete"] = false;
  summary_json["activity"] = request.activity;
  summary_json["implant"] = request.implant.name;
  summary_json["loads"] = {{"source", request.loads.source}, {"samples", request.loads.samples.size()}};
  summary_json["inputs"] = inputs;
  summary_json["parameters"] = DescribeParameters(request.parameters);
  summary_json["strict"] = request.strict_plausibility;
  summary_json["placement_checked"] = request.check_placement;
  summary_json["plausibility"] = nlohmann::json::array();
  // The polyethylene layers the compliant laws stand on (measured from the meshes
  // unless set), and the stiffness k each gives.
  summary_json["contact"] = {
      {"law", ToString(model.parameters().contact.law.kind)},
      {"insert_thickness_mm", model.insert_thickness() / units::kMillimetre},
      {"button_thickness_mm", model.button_thickness() / units::kMillimetre},
      {"insert_foundation_stiffness_N_per_mm3",
       model.tibiofemoral_contact().normal_law().foundation_stiffness * units::kMillimetre / 1e6},
      {"button_foundation_stiffness_N_per_mm3",
       model.patellofemoral_contact().normal_law().foundation_stiffness * units::kMillimetre / 1e6}};
  if (request.resume) summary_json["resumed_from_sample"] = checkpoint.results.size();
  const std::filesystem::path summary_path = request.output_dir / "summary.json";
  // Mark the folder incomplete before the first sample: a killed run is never
  // mistaken for a finished one.
  WriteFileAtomically(summary_path, summary_json.dump(2) + "\n");
  WriteFileAtomically(request.output_dir / "configuration.toml", FormatConfiguration(request.parameters));
  // A native or resurfaced-native patella is made for the run: its meshes, to look at
  // (in G at full extension, mm; docs/patella.md).
  if (request.parameters.patella.kind != PatellaKind::kResurfaced) {
    std::filesystem::create_directories(request.output_dir / "patella", error);
    const ImplantDescription& implant = model.implant();
    if (request.parameters.patella.kind == PatellaKind::kNative) {
      WriteStlFile(implant.patellar_button.body_G, request.output_dir / "patella" / "native_patella.stl",
                   LengthUnit::kMillimetre, "kneesim native patella, G, mm");
    } else {
      WriteStlFile(implant.patella_bone.body_G, request.output_dir / "patella" / "resected_patella.stl",
                   LengthUnit::kMillimetre, "kneesim resected patella, G, mm");
      WriteStlFile(implant.patellar_button.body_G, request.output_dir / "patella" / "patellar_button.stl",
                   LengthUnit::kMillimetre, "kneesim patellar button on the cut, G, mm");
    }
  }
  KneeState& state = checkpoint.state;
  std::vector<SampleResult>& results = checkpoint.results;
  RunOutcome outcome;
  outcome.first_sample_solved = int(results.size());
  // results.csv is rebuilt from the checkpoint's samples (a killed run may have
  // written rows after its last checkpoint; they are solved again).
  ResultsCsvWriter writer(request.output_dir / "results.csv", request.loads.has_moments);
  for (const SampleResult& result : results) writer.Append(result);
  results.reserve(request.loads.samples.size());
  const int total = int(request.loads.samples.size());
  std::unique_ptr<KneeVtkWriter> vtk;
  if (request.vtk_every_samples > 0)
    vtk = std::make_unique<KneeVtkWriter>(model, request.output_dir / "vtk", request.vtk_every_samples);
  auto last_checkpoint = std::chrono::steady_clock::now();
  // The plausibility checks see every sample in order: a resumed run's solved samples
  // first, so that its warnings (and the patella's start) are an uninterrupted run's.
  PlausibilityCheck plausibility(request.plausibility);
  for (const SampleResult& result : results) plausibility.CheckSample(result);
  // The implant's placement, before the first sample (a part placed off converges,
  // wrongly): its warnings come first.
  const std::vector<PlausibilityWarning> placement =
      request.check_placement ? CheckPlacementBeforeSolve(request.implant) : std::vector<PlausibilityWarning>{};
  try {
    if (request.strict_plausibility && !placement.empty()) throw ImplausibleSample{placement.front()};
    if (request.strict_plausibility && !plausibility.warnings().empty())
      throw ImplausibleSample{plausibility.warnings().front()};
    solver->SolveCycle(
        request.loads, &state,
        [&](const SampleResult& result) {
          writer.Append(result);
          results.push_back(result);
          if (vtk) vtk->WriteFrame(result, state, results);
          const auto now = std::chrono::steady_clock::now();
          if (results.size() % kCheckpointIntervalSamples == 0 &&
              std::chrono::duration<double>(now - last_checkpoint).count() >= request.checkpoint_interval_s) {
            WriteRunCheckpoint(checkpoint_path, checkpoint);
            last_checkpoint = now;
          }
          if (request.on_progress) request.on_progress(result, int(results.size()), total);
          // After the sample is kept: a strict run stops with it on disk.
          const std::vector<PlausibilityWarning> raised = plausibility.CheckSample(result);
          if (request.strict_plausibility && !raised.empty()) throw ImplausibleSample{raised.front()};
        },
        outcome.first_sample_solved);
    outcome.complete = true;
  } catch (const ImplausibleSample& stop) {
    outcome.error = DescribeStrictStop(stop.warning);
    outcome.implausible = true;
    // The state is the implausible sample's: a resumed run goes on after it (and,
    // strict again, stops at once on the same warning).
    if (!results.empty()) WriteRunCheckpoint(checkpoint_path, checkpoint);
  } catch (const NumericalError& e) {
    outcome.error = e.what();
    // A failed sample leaves the state of the last good one (the cycle solver
    // restores it), from which a resumed run goes on; a failure before the first
    // sample leaves nothing worth keeping.
    if (!results.empty()) WriteRunCheckpoint(checkpoint_path, checkpoint);
  }
  if (vtk) vtk->Finish(results);
  outcome.samples_solved = int(results.size());
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.summary = CalcRunSummary(results);
  if (const PublishedActivity* published = FindPublishedActivity(request.activity); published && !results.empty()) {
    outcome.comparison = CompareWithPublished(*published, results, outcome.summary, units::kReferenceBodyWeight);
    std::string title = "# kneesim " + request.activity + " on " + request.implant.name +
                        " against the published values (BW = 981 N; sources below the table)";
    if (!outcome.complete)
      title += "\n\nINCOMPLETE: " + std::to_string(results.size()) + " of " + std::to_string(total) + " samples";
    WriteFileAtomically(request.output_dir / "validation.md", FormatComparisonTable(title, outcome.comparison));
  }

  outcome.plausibility = placement;
  outcome.plausibility.insert(outcome.plausibility.end(), plausibility.warnings().begin(),
                              plausibility.warnings().end());
  summary_json["complete"] = outcome.complete;
  if (!outcome.complete) summary_json["error"] = outcome.error;
  summary_json["implausible"] = outcome.implausible;
  summary_json["plausibility"] = ToJson(outcome.plausibility);
  outcome.plausibility_margins.assign(plausibility.margins().begin(), plausibility.margins().end());
  summary_json["plausibility_margins"] = nlohmann::json::array();
  for (const PlausibilityMargin& m : outcome.plausibility_margins)
    summary_json["plausibility_margins"].push_back(
        {{"check", m.check}, {"sample", m.sample}, {"value", m.value}, {"threshold", m.threshold}});
  summary_json["samples_solved"] = outcome.samples_solved;
  // Times live here only, so that results.csv is byte-identical between runs.
  summary_json["wall_time_s"] = outcome.wall_time_s;
  double slowest_sample_s = 0.0;
  for (const SampleResult& r : results) slowest_sample_s = std::max(slowest_sample_s, r.diagnostics.wall_time);
  summary_json["slowest_sample_s"] = slowest_sample_s;
  summary_json["results"] = ToJson(outcome.summary);
  if (!outcome.comparison.empty()) summary_json["validation"] = ToJson(outcome.comparison);
  WriteFileAtomically(summary_path, summary_json.dump(2) + "\n");
  // Only after summary.json says complete: a run killed in between still resumes.
  if (outcome.complete) std::filesystem::remove(checkpoint_path, error);
  return outcome;
}

}  // namespace kneesim
