#include "kneesim/workflow/run_inputs.h"

#include "kneesim/common/error.h"
#include "kneesim/common/input_file.h"
#include "kneesim/config/configuration.h"
#include "kneesim/implant/implant_description_io.h"
#include "kneesim/implant/opensim_implant_import.h"
#include "kneesim/implant/parametric_implant.h"
#include "kneesim/loads/activity_reconstruction.h"

namespace kneesim {

std::filesystem::path ShippedLoadsPath(Activity activity, const DataFolders& folders) {
  return folders.data_dir / "loads" / ReconstructedFileName(activity);
}

ImplantDescription ResolveImplant(const std::string& name, const DataFolders& folders,
                                  std::vector<InputFile>* inputs, const std::string& source) {
  if (name == "gc6") {
    const std::filesystem::path dir = folders.shared_dir / "implants" / "gc6-dm";
    inputs->push_back({"implant", (dir / "DM.osim").string()});
    CheckInputFile(dir / "DM.osim", kMaxOpenSimModelBytes, "OpenSim model");  // before tinyxml2 opens it
    ImplantDescription implant = LoadGc6DmImplant(dir);
    // The meshes too: a changed mesh is a new run (CalcRunKey).
    const OpenSimImportOptions files = Gc6DmImportOptions(dir);
    for (const std::string& mesh :
         {files.femoral_contact_file, files.femoral_body_file, files.insert_contact_file, files.insert_body_file,
          files.patella_contact_file, files.patella_body_file, files.patella_bone_file})
      if (!mesh.empty()) inputs->push_back({"mesh", (dir / mesh).string()});
    return implant;
  }
  const std::string generated = "generated:";
  if (name.rfind(generated, 0) == 0) {
    const std::string size_text = name.substr(generated.size());
    if (size_text != "3" && size_text != "4" && size_text != "5")
      throw InputError(source, "", "generated:SIZE takes size 3, 4 or 5, got '" + size_text + "'");
    inputs->push_back({"implant", name});
    ImplantDescription implant = GenerateParametricImplant(ParametersForSize(std::stoi(size_text)));
    implant.source = name;
    return implant;
  }
  std::filesystem::path path = name;
  if (name.rfind("kneesim-uc-size", 0) == 0 && !std::filesystem::exists(path)) {
    path = folders.data_dir / "meshes" / name / "implant.toml";
  }
  inputs->push_back({"implant", path.string()});
  ImplantDescription implant = ReadImplantDescription(path);
  // The mesh files it names, each hashed into the run key (CalcRunKey), so that a
  // changed mesh makes a new sweep case and refuses a --resume.
  const ImplantDescriptionFile file = ParseImplantDescriptionFile(path);
  for (const ImplantPartFile* part :
       {&file.femoral_component, &file.tibial_insert, &file.patellar_button, &file.patella_bone}) {
    if (part == &file.patella_bone && !file.has_patella_bone) continue;
    for (const std::filesystem::path* mesh : {&part->contact_mesh, &part->body_mesh})
      if (!mesh->empty()) inputs->push_back({"mesh", mesh->string()});
  }
  return implant;
}

RunRequest BuildRunRequest(const RunInputs& in, const DataFolders& folders) {
  RunRequest request;
  // Loads: a file, or the shipped reconstruction of an activity.
  std::filesystem::path loads_path;
  if (!in.loads.empty()) {
    loads_path = in.loads;
    request.activity = "file";
  } else {
    const Activity activity = ParseActivity(in.activity, in.activity_source);
    loads_path = ShippedLoadsPath(activity, folders);
    request.activity = ToString(activity);
  }
  request.loads = ReadLoadSeries(loads_path, in.load_options);
  request.inputs.push_back({"loads", loads_path.string()});

  request.implant = ResolveImplant(in.implant, folders, &request.inputs, in.implant_source);

  if (!in.configuration.empty()) {
    ApplyConfigurationFile(in.configuration, &request.parameters);
    request.inputs.push_back({"configuration", in.configuration.string()});
  }
  for (const std::string& assignment : in.overrides) ApplyOverride(assignment, in.override_source, &request.parameters);
  request.strict_plausibility = in.strict_plausibility;
  request.check_placement = in.check_placement;
  return request;
}

RunRequest BuildStudyRunRequest(const StudyDefinition& study, const DataFolders& folders) {
  const std::string source = study.source.string();
  RunInputs in;
  in.activity = study.activity;
  in.loads = study.loads;
  if (study.body_weight_N > 0) in.load_options.body_weight_N = study.body_weight_N;
  in.load_options.side = ParseKneeSide(study.side, source);
  in.load_options.force_acts_on = ParseForceActsOn(study.force_on, source);
  in.implant = study.implant;
  in.configuration = study.config;
  for (const auto& [key, value] : study.parameters) in.overrides.push_back(key + "=" + value);
  in.strict_plausibility = study.strict;
  in.activity_source = in.implant_source = in.override_source = source;
  return BuildRunRequest(in, folders);
}

}  // namespace kneesim
