#pragma once
// Whole-file writes that a crash or a kill cannot leave half done: every writer of
// results, summaries and checkpoints goes through here, so a reader sees either the
// previous file or the complete new one (docs/usage.md, "Interrupted runs").

#include <filesystem>
#include <string>

namespace kneesim {

/// Writes `content` to `path` through a temporary file `path`.partial and a rename,
/// so the file is either the old one or complete. Throws InputError naming the path
/// on failure.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace kneesim
