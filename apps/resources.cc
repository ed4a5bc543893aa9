#include "resources.h"

#include <cstdlib>

#include "kneesim/workflow/run_inputs.h"

namespace kneesim::app {

std::filesystem::path DataDir() {
  if (const char* dir = std::getenv("KNEESIM_DATA_DIR")) return dir;
  return KNEESIM_SOURCE_DIR;
}

std::filesystem::path SharedDir() {
  if (const char* dir = std::getenv("KNEESIM_SHARED_DIR")) return dir;
  return KNEESIM_DEFAULT_SHARED_DIR;
}

ImplantDescription ResolveImplant(const std::string& name, std::vector<InputFile>* inputs) {
  return ::kneesim::ResolveImplant(name, {DataDir(), SharedDir()}, inputs, "--implant");
}

}  // namespace kneesim::app
