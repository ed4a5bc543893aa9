#include "kneesim/workflow/output_folder.h"

#include <algorithm>
#include <fstream>
#include <system_error>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"

namespace kneesim {

void RefuseFilesystemRoot(const std::filesystem::path& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::path resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(dir, ec), ec);
  if (ec) resolved = std::filesystem::absolute(dir).lexically_normal();
  if (resolved == resolved.root_path())
    throw InputError(option, dir.string(),
                     "is the filesystem root; kneesim writes results only into a folder of their own (even with "
                     "--force)");
}

namespace {

bool IsMissingOrEmptyFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return true;
  return std::filesystem::is_directory(dir, ec) && std::filesystem::is_empty(dir, ec) && !ec;
}

std::vector<std::string> ListSomeEntries(const std::filesystem::path& dir, std::size_t most) {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    names.push_back(it->path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.size() > most) names.resize(most);
  return names;
}

std::string DescribeEntries(const std::filesystem::path& dir) {
  std::string text;
  for (const std::string& name : ListSomeEntries(dir, 3)) text += (text.empty() ? "'" : ", '") + name + "'";
  return text;
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return nlohmann::json::object();  // a FIFO would block
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() ? j : nlohmann::json::object();
}

}  // namespace

void ClaimSweepFolder(const std::filesystem::path& dir, bool force) {
  RefuseFilesystemRoot(dir, "--out");
  const std::filesystem::path marker = dir / kSweepMarkerFileName;
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string(), "", "not a folder: a sweep writes into a folder");
  if (!force && !IsMissingOrEmptyFolder(dir) && ReadJsonFile(marker).value("kind", "") != "sweep") {
    throw InputError(dir.string(), "",
                     "not empty and not a kneesim sweep folder (no " + std::string(kSweepMarkerFileName) +
                         " marker; it holds " + DescribeEntries(dir) +
                         "): its files could be overwritten; choose a new or empty folder, or add --force");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "", "cannot create the sweep folder: " + ec.message());
  WriteFileAtomically(marker, nlohmann::json{{"kind", "sweep"}}.dump() + "\n");
}

void CheckRunFolder(const std::filesystem::path& dir, const nlohmann::json& marker, const std::string& run_key,
                    bool force) {
  RefuseFilesystemRoot(dir, "--out");
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string(), "", "not a folder: a run writes its results into a folder");
  if (force || IsMissingOrEmptyFolder(dir)) return;
  if (marker.value("kind", "") != "run") {
    throw InputError(dir.string(), "",
                     "not empty and not a kneesim results folder (no " + std::string(kRunMarkerFileName) +
                         " marker; it holds " + DescribeEntries(dir) +
                         "): the run would overwrite its files; choose a new or empty folder, or add --force");
  }
  const std::string their_key = marker.value("run_key", "");
  if (their_key == run_key) return;  // the same run again: its own files
  const bool unfinished = std::filesystem::exists(dir / "checkpoint.bin", ec);
  throw InputError(dir.string(), "",
                   "holds another kneesim run (run key " + their_key + ", this run's is " + run_key + ")" +
                       (unfinished ? ", unfinished, with its checkpoint.bin" : "") +
                       ": a new run would overwrite its results" + (unfinished ? " and delete its checkpoint" : "") +
                       "; " + (unfinished ? "continue it with --resume, " : "") +
                       "choose another --out, or add --force to replace it");
}

nlohmann::json ReadRunMarker(const std::filesystem::path& dir) { return ReadJsonFile(dir / kRunMarkerFileName); }

void WriteRunMarker(const std::filesystem::path& dir, const nlohmann::json& marker) {
  WriteFileAtomically(dir / kRunMarkerFileName, marker.dump(2) + "\n");
}

}  // namespace kneesim
