#pragma once
// Where a run's inputs come from: a shipped activity or a load file, an implant by
// name or description file, a configuration file and KEY=VALUE overrides, turned into
// a RunRequest. The command line (`kneesim run`, `sweep`, `study`) and the Python
// module (python/) both build their runs here, so that a name means the same input
// in both and the run key (CalcRunKey) of the same run is the same.

#include <filesystem>
#include <string>
#include <vector>

#include "kneesim/implant/implant_description.h"
#include "kneesim/loads/activity_reconstruction.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/workflow/simulation_run.h"
#include "kneesim/workflow/study_file.h"

namespace kneesim {

/// The folders holding kneesim's shipped data and the project's shared implants.
struct DataFolders {
  std::filesystem::path data_dir;    ///< holds loads/*.csv and meshes/kneesim-uc-size*/
  std::filesystem::path shared_dir;  ///< holds implants/gc6-dm/ (Grand Challenge 6)
};

/// The shipped load file of `activity`: data_dir/loads/<ReconstructedFileName>.
std::filesystem::path ShippedLoadsPath(Activity activity, const DataFolders& folders);

/// Resolves an implant name: "kneesim-uc-size3|4|5" (committed under
/// data_dir/meshes/ unless a file of that name exists), "generated:SIZE" (the
/// parametric generator, now; SIZE 3, 4 or 5), "gc6" (the Grand Challenge 6 implant
/// under shared_dir), or a path to an implant description. Appends every file it read
/// (description, meshes) to `inputs`, so that a changed mesh changes the run key.
/// Throws InputError naming `source` (an option or argument name) for a bad
/// generated size, and as the readers do for a bad file.
ImplantDescription ResolveImplant(const std::string& name, const DataFolders& folders,
                                  std::vector<InputFile>* inputs, const std::string& source = "--implant");

/// The inputs of one run, as names and paths.
struct RunInputs {
  std::string activity = "knee-bend";  ///< a shipped activity (ParseActivity), used when `loads` is empty
  std::filesystem::path loads;         ///< a load file instead of the activity
  LoadReadOptions load_options;        ///< body weight, side, which body the forces act on
  std::string implant = "kneesim-uc-size4";  ///< see ResolveImplant
  std::filesystem::path configuration;       ///< a TOML configuration file, or empty
  std::vector<std::string> overrides;        ///< KEY=VALUE, applied after the file, in order
  bool strict_plausibility = false;          ///< RunRequest::strict_plausibility
  bool check_placement = true;               ///< RunRequest::check_placement
  /// The names errors give for the activity, the implant and the overrides.
  std::string activity_source = "--activity", implant_source = "--implant", override_source = "--set";
};

/// Reads the loads, the implant and the configuration that `inputs` names into a
/// request (output_dir left empty); request.inputs lists every file read, request.activity
/// is the activity's name or "file". Throws InputError for bad input.
RunRequest BuildRunRequest(const RunInputs& inputs, const DataFolders& folders);

/// The base run of a study (StudyRequest::base): its [base] table (activity or loads,
/// implant, configuration, [base.parameters], body weight, side, force_on, strict) read
/// as BuildRunRequest reads a run's inputs; errors name the study file.
RunRequest BuildStudyRunRequest(const StudyDefinition& study, const DataFolders& folders);

}  // namespace kneesim
