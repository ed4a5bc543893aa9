#pragma once
// A checkpoint of a run: everything needed to continue it from its last good sample
// with the result an uninterrupted run would give (`kneesim run --resume`).
//
// It holds the full KneeState (configuration, both contacts' multipliers, friction
// anchors and retained slip, warm-start hints, the collateral calibration and the
// split's lagged quantities) and the results solved so far (so results.csv and the
// summary's peaks can be rebuilt exactly). The file is binary, for this machine only:
// a header names the format and its version, the sizes of the number types and the
// run's key; a 64-bit word checksum of the payload (CalcWordChecksum64) detects a
// damaged file.

#include <filesystem>
#include <string>
#include <vector>

#include "kneesim/model/knee_state.h"
#include "kneesim/solvers/sample_result.h"

namespace kneesim {

struct RunCheckpoint {
  /// Identity of the run (CalcRunKey without the solver settings): a checkpoint is
  /// only resumed by a run of the same implant, loads and model parameters.
  std::string run_key;
  /// Results of the samples solved so far, in order; the next sample to solve is
  /// results.size().
  std::vector<SampleResult> results;
  /// The state after the last of them (friction committed).
  KneeState state;
};

/// Writes `checkpoint` to `path` atomically (a temporary file, then a rename), so a
/// killed process leaves either the previous checkpoint or the new one. Throws
/// InputError naming the file if it cannot be written.
void WriteRunCheckpoint(const std::filesystem::path& path, const RunCheckpoint& checkpoint);

/// Reads a checkpoint. Throws InputError naming the file and what is wrong: missing,
/// not a checkpoint, another format version or machine, truncated, or damaged.
RunCheckpoint ReadRunCheckpoint(const std::filesystem::path& path);

}  // namespace kneesim
