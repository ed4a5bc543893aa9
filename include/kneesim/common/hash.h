#pragma once
// A stable content hash for provenance (inputs in summary.json, sweep case keys):
// 64-bit FNV-1a, printed as 16 hex digits. Not cryptographic; stable across runs,
// machines and versions.

#include <cstdint>
#include <filesystem>
#include <string>

namespace kneesim {

/// FNV-1a 64 of `bytes`, continuing from `seed`.
std::uint64_t CalcFnv1a64(const std::string& bytes, std::uint64_t seed = 14695981039346656037ull);

/// A checksum of `bytes` for detecting damage, not for naming inputs: FNV-1a over
/// 8-byte words (the tail byte by byte), eight times fewer multiplications than
/// CalcFnv1a64 on the megabytes of a checkpoint. Changing any one word changes it.
std::uint64_t CalcWordChecksum64(const std::string& bytes);

/// 16 lowercase hex digits.
std::string FormatHash(std::uint64_t hash);

/// Hash of a file's bytes; throws InputError naming the file if it cannot be read.
std::string CalcFileHash(const std::filesystem::path& path);

}  // namespace kneesim
