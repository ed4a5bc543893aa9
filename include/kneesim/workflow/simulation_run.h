#pragma once
// One simulation run: an implant, a load series and the parameters in; a results
// folder out (results.csv row by row, summary.json at the end, or marked
// incomplete with the error when a sample fails).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "kneesim/implant/implant_description.h"
#include "kneesim/loads/load_series.h"
#include "kneesim/model/knee_parameters.h"
#include "kneesim/output/published_comparison.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/workflow/plausibility_check.h"

namespace kneesim {

/// A file the run read, for provenance in summary.json.
struct InputFile {
  std::string role;  ///< "implant", "loads", "configuration", ...
  std::string path;  ///< as given, or a built-in name
};

/// The run writes output_dir/checkpoint.bin after every kCheckpointIntervalSamples-th
/// sample once at least RunRequest::checkpoint_interval_s of wall time has passed
/// since the last one (or the start), and after the last good sample when one
/// fails; it removes it when the run completes. A killed run loses at most about
/// that much work. Measured (kneesim_bench): a checkpoint holding the whole knee
/// bend is 3.8 MB and takes about 10 ms to write; every 20 samples regardless of
/// time, as before, it grew with the run and cost a tenth of a 2 s knee bend.
constexpr int kCheckpointIntervalSamples = 20;
constexpr double kDefaultCheckpointInterval_s = 10.0;

struct RunRequest {
  ImplantDescription implant;
  LoadSeries loads;
  KneeParameters parameters;
  std::vector<InputFile> inputs;
  std::string activity;  ///< "knee-bend", ..., or "file"
  std::filesystem::path output_dir;
  /// Called after each solved sample with (solved so far, total).
  std::function<void(const SampleResult&, int, int)> on_progress;
  /// Optional: the cycle solver's diagnostic lines (CycleSolver::set_diagnostic_sink).
  std::function<void(const std::string&)> on_solver_diagnostic;
  /// Continue from output_dir/checkpoint.bin instead of starting over (see
  /// RunSimulation).
  bool resume = false;
  /// Write into output_dir even if it holds files kneesim did not write, or another
  /// run's results (see RunSimulation); never into the filesystem root.
  bool force_output = false;
  /// Least wall time between checkpoints, s (0: every kCheckpointIntervalSamples).
  double checkpoint_interval_s = kDefaultCheckpointInterval_s;
  /// Write ParaView files of every this many samples into output_dir/vtk (0: none);
  /// see KneeVtkWriter.
  int vtk_every_samples = 0;
  /// The plausibility checks of every solved sample (workflow/plausibility_check.h).
  PlausibilityThresholds plausibility;
  /// A plausibility warning is an error (`--strict`): the run stops after the sample
  /// that raised it, keeps what it solved (with a checkpoint) and reports the warning
  /// as RunOutcome::error, with RunOutcome::implausible set.
  bool strict_plausibility = false;
  /// Run the implant placement checks before the solve (CheckPlacementBeforeSolve);
  /// false with `--no-placement-check`, for an implant misplaced on purpose.
  bool check_placement = true;
};


struct RunOutcome {
  bool complete = false;
  std::string error;  ///< the failure, when !complete
  /// The plausibility warnings of the run's samples (a resumed run's include those of
  /// the samples solved before), in sample order; also summary.json "plausibility".
  std::vector<PlausibilityWarning> plausibility;
  /// Per check, the sample nearest its threshold (summary.json "plausibility_margins").
  std::vector<PlausibilityMargin> plausibility_margins;
  /// The run stopped on a plausibility warning (RunRequest::strict_plausibility).
  bool implausible = false;
  int samples_solved = 0;
  double wall_time_s = 0.0;  ///< this process's, s
  /// The first sample this process solved: 0, or where a resumed run went on.
  int first_sample_solved = 0;
  RunSummary summary;
  /// For the shipped activities: the validation table against the published values
  /// (also written to output_dir/validation.md); empty for another load series.
  std::vector<ComparisonRow> comparison;
};

/// Runs the quasi-static cycle and writes the results folder. Never throws for a
/// sample that does not converge: the outcome says so, and the results up to it
/// stay on disk with summary.json "complete": false. Every solved sample passes the
/// plausibility checks (request.plausibility); their warnings go to the outcome and
/// summary.json ("plausibility": [{sample, check, value, threshold, message}]); with
/// request.strict_plausibility the first one stops the run as a failed sample does
/// (summary.json "complete": false, "error" naming sample, check, value and threshold). Throws InputError for bad
/// input or an unwritable folder.
///
/// With request.resume, the run continues from output_dir/checkpoint.bin: results.csv
/// is rewritten from the checkpoint's samples and the run goes on from the next one,
/// giving the files an uninterrupted run gives (but for the times in summary.json,
/// which also records "resumed_from_sample"). Throws InputError if there is no
/// checkpoint, or if it belongs to another run (different implant, loads or model
/// parameters; the solver.* settings may differ, so that a failed run can be resumed
/// with other solver settings); if an input file's content changed since the run
/// began, the message names that file.
///
/// The folder: output_dir is written only if it is missing or empty, or holds the
/// run marker (.kneesim-run, workflow/output_folder.h) of a run with the same run key
/// (the same run again); otherwise, unless request.force_output, InputError names the
/// folder and nothing in it is touched (another run's checkpoint is never deleted).
/// The filesystem root is always refused. The marker is written before any result.
///
/// Before the first sample the implant's placement checks run
/// (CheckPlacementBeforeSolve, unless request.check_placement is false): a failed one is a warning with sample -1, listed
/// before the samples' warnings, and with request.strict_plausibility it stops the
/// run before any sample is solved.
RunOutcome RunSimulation(const RunRequest& request);

/// Throws InputError naming the placement.* and attachments.* keys that are set when
/// the implant placed by them fails a placement check that `implant` as given passes
/// (a component moved into another or away from its mate).
void RefuseMisplacingParameters(const ImplantDescription& implant, const KneeParameters& parameters);

/// The implant placement checks (implant/implant_placement_check.h) that `implant`
/// fails, as warnings with sample -1, the check's name (unit in it), its value and
/// threshold, and a message naming the implant and its source file.
std::vector<PlausibilityWarning> CheckPlacementBeforeSolve(const ImplantDescription& implant);

/// True if output_dir/summary.json says the run completed (and no checkpoint is left).
bool IsRunComplete(const std::filesystem::path& output_dir);

/// A stable key of a run's identity (16 hex digits): its full configuration, the
/// implant (with a hash of its meshes as loaded), the loads and the content hashes of
/// its input files (request.inputs: loads, implant description, meshes, configuration). Without the solver
/// settings when !with_solver_settings (the key of a checkpoint).
std::string CalcRunKey(const RunRequest& request, bool with_solver_settings = true);

/// The library's version.
const char* GetKneesimVersion();

}  // namespace kneesim
