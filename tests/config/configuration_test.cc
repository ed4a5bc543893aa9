#include "kneesim/config/configuration.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "../geometry/mesh_test_support.h"

namespace kneesim {

TEST_CASE("configuration text and file give the same parameters", "[config][reliability]") {
  const std::string text =
      "[patellar_tendon]\nstiffness_N_per_mm = 300\n[contact]\nfriction_coefficient = 0.08\n"
      "law = \"bilinear\"\n";
  KneeParameters from_text;
  ApplyConfigurationText(text, "memory.toml", &from_text);
  // 300 N/mm is 3e5 N/m exactly in double arithmetic (300 * 1000).
  CHECK(from_text.patellar_tendon.stiffness == 300.0 * units::kNewtonPerMillimetre);
  CHECK(from_text.contact.friction.coefficient == 0.08);
  // A penalty per unit area: 1 N/mm^3 is 1 N / 1e-9 m^3 = 1e9 Pa/m.
  KneeParameters penalty;
  ApplyConfigurationText("[contact]\npenalty_N_per_mm3 = 350\n", "memory.toml", &penalty);
  CHECK(penalty.contact.law.penalty == Approx(350e9).epsilon(1e-15));

  test::ScratchDir dir;
  const auto path = dir / "model.toml";
  test::WriteTextFile(path, text);
  KneeParameters from_file;
  ApplyConfigurationFile(path, &from_file);
  CHECK(FormatConfiguration(from_file) == FormatConfiguration(from_text));

  // The printed configuration reads back to itself.
  KneeParameters again;
  ApplyConfigurationText(FormatConfiguration(from_text), "printed.toml", &again);
  CHECK(FormatConfiguration(again) == FormatConfiguration(from_text));

  // A negative zero (found by the configuration fuzzer) prints as 0 and reads back.
  KneeParameters negative_zero;
  ApplyConfigurationText("[patella]\nheight_offset_mm = -0.0\n", "memory.toml", &negative_zero);
  const std::string printed = FormatConfiguration(negative_zero);
  CHECK(printed.find("height_offset_mm = 0\n") != std::string::npos);
  KneeParameters negative_zero_again;
  ApplyConfigurationText(printed, "printed.toml", &negative_zero_again);
  CHECK(FormatConfiguration(negative_zero_again) == printed);
}

TEST_CASE("configuration errors name the source, line, key and the value as written",
          "[config][reliability]") {
  KneeParameters p;
  CHECK_THROWS_WITH(ApplyConfigurationText("[contact]\nfriction_coefficient = -0.05\n", "m.toml", &p),
                    Catch::StartsWith("m.toml: line 2, key contact.friction_coefficient: value -0.05 "
                                      "out of range"));
  CHECK_THROWS_WITH(ApplyConfigurationText("x = [", "m.toml", &p),
                    Catch::StartsWith("m.toml: line 1") && Catch::Contains("not valid TOML"));
  CHECK_THROWS_WITH(ApplyConfigurationFile("/nonexistent/m.toml", &p),
                    Catch::Contains("/nonexistent/m.toml") && Catch::Contains("not found"));
}

}  // namespace kneesim
