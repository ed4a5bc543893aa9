// The checkpoint's word checksum: any one damaged byte is detected.

#include "kneesim/common/hash.h"

#include <random>

#include <catch2/catch.hpp>

namespace kneesim {
namespace {

TEST_CASE("Word checksum changes with any one byte, including the tail after the last whole word",
          "[common][hash]") {
  std::mt19937 rng(5);
  for (std::size_t length : {0u, 7u, 8u, 1001u}) {
    std::string bytes(length, '\0');
    for (char& c : bytes) c = char(rng() & 0xff);
    const std::uint64_t reference = CalcWordChecksum64(bytes);
    CHECK(CalcWordChecksum64(bytes) == reference);  // deterministic
    for (std::size_t i = 0; i < length; ++i) {
      std::string damaged = bytes;
      damaged[i] = char(damaged[i] ^ (1 << (i % 8)));
      REQUIRE(CalcWordChecksum64(damaged) != reference);
    }
    CHECK(CalcWordChecksum64(bytes + '\0') != reference);  // a byte more
  }
}

}  // namespace
}  // namespace kneesim
