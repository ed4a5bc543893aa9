// Where the module finds kneesim's shipped data (bindings.h, Folders).
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bindings.h"

namespace kneesim::python {
namespace {
std::string g_package_data_dir;
}  // namespace

void SetPackageDataDir(const std::string& dir) { g_package_data_dir = dir; }

DataFolders Folders() {
  namespace fs = std::filesystem;
  DataFolders folders;
  if (const char* dir = std::getenv("KNEESIM_DATA_DIR"); dir && *dir)
    folders.data_dir = dir;
  else if (!g_package_data_dir.empty() && fs::is_directory(fs::path(g_package_data_dir) / "loads"))
    folders.data_dir = g_package_data_dir;
  else
    folders.data_dir = KNEESIM_SOURCE_DIR;
  if (const char* dir = std::getenv("KNEESIM_SHARED_DIR"); dir && *dir)
    folders.shared_dir = dir;
  else
    folders.shared_dir = KNEESIM_DEFAULT_SHARED_DIR;
  return folders;
}

}  // namespace kneesim::python
