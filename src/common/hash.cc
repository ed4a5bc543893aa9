#include "kneesim/common/hash.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "kneesim/common/error.h"

namespace kneesim {

std::uint64_t CalcFnv1a64(const std::string& bytes, std::uint64_t hash) {
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::uint64_t CalcWordChecksum64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  const std::size_t words = bytes.size() / 8;
  for (std::size_t i = 0; i < words; ++i) {
    std::uint64_t word;
    std::memcpy(&word, bytes.data() + 8 * i, 8);
    hash ^= word;
    hash *= 1099511628211ull;
  }
  for (std::size_t i = 8 * words; i < bytes.size(); ++i) {
    hash ^= static_cast<unsigned char>(bytes[i]);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string FormatHash(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string CalcFileHash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot read file to hash it");
  std::ostringstream content;
  content << in.rdbuf();
  return FormatHash(CalcFnv1a64(content.str()));
}

}  // namespace kneesim
