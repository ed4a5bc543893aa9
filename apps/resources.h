#pragma once
// Where the command line finds kneesim's shipped data (loads/, meshes/) and the
// shared implants, and how implant names resolve.

#include <filesystem>
#include <string>
#include <vector>

#include "kneesim/implant/implant_description.h"
#include "kneesim/workflow/simulation_run.h"

namespace kneesim::app {

/// $KNEESIM_DATA_DIR if set, else the source tree the binary was built from.
std::filesystem::path DataDir();

/// $KNEESIM_SHARED_DIR if set, else the build's ../shared.
std::filesystem::path SharedDir();

/// Resolves --implant (kneesim::ResolveImplant, workflow/run_inputs.h) with DataDir()
/// and SharedDir(). Appends the files it read to `inputs`.
ImplantDescription ResolveImplant(const std::string& name, std::vector<InputFile>* inputs);

}  // namespace kneesim::app
