#include "kneesim/common/atomic_file.h"

#include <fstream>
#include <system_error>

#include "kneesim/common/error.h"

namespace kneesim {

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::path temporary = path;
  temporary += ".partial";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw InputError(path.string(), "", "cannot open for writing");
    out << content;
    out.flush();
    if (!out) throw InputError(path.string(), "", "write failed");
  }
  std::error_code error;
  // rename() replaces the target in one step on POSIX file systems.
  std::filesystem::rename(temporary, path, error);
  if (error) throw InputError(path.string(), "", "cannot replace: " + error.message());
}

}  // namespace kneesim
