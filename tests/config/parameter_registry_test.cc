// The parameter registry (include/kneesim/config/parameter_registry.h): every key
// round-trips through its text, external units convert to SI, and every refusal
// names the source, the key and the value.

#include "kneesim/config/parameter_registry.h"

#include <set>

#include <catch2/catch.hpp>

#include "../test_support.h"

namespace kneesim {
namespace {

TEST_CASE("ListParameters: unique, documented keys of the form section.name") {
  std::set<std::string> keys;
  for (const ParameterInfo& info : ListParameters()) {
    INFO(info.key);
    CHECK(keys.insert(info.key).second);
    CHECK(info.key.find('.') != std::string::npos);
    CHECK(info.key.find(' ') == std::string::npos);
    CHECK_FALSE(info.documentation.empty());
    REQUIRE(FindParameter(info.key) != nullptr);
    CHECK(FindParameter(info.key)->key == info.key);
  }
  CHECK(keys.size() > 40);
  CHECK(FindParameter("no_such.key") == nullptr);
}

TEST_CASE("Every parameter's value round-trips through its text") {
  const KneeParameters defaults;
  for (const ParameterInfo& info : ListParameters()) {
    INFO(info.key);
    const std::string text = GetParameter(defaults, info.key);
    KneeParameters p;
    REQUIRE_NOTHROW(SetParameter(&p, info.key, text, "test"));
    CHECK(GetParameter(p, info.key) == text);
  }
}

TEST_CASE("SetParameter converts a key's external unit to SI") {
  KneeParameters p;
  SetParameter(&p, "patellar_tendon.stiffness_N_per_mm", "1000", "test");
  CHECK(p.patellar_tendon.stiffness == Approx(1.0e6));  // N/m
  CHECK(GetParameter(p, "patellar_tendon.stiffness_N_per_mm") == "1000");
  SetParameter(&p, "collaterals.mcl_stiffness_N_per_mm", "58.5", "test");
  CHECK(p.collaterals.mcl_stiffness == Approx(58.5e3));
}

TEST_CASE("SetParameter refuses unknown keys, wrong types and values out of range, naming them") {
  KneeParameters p;
  const std::string unknown = test::InputErrorOf([&] { SetParameter(&p, "patellar_tendon.stifness", "1", "run.toml"); });
  CHECK_THAT(unknown, Catch::Contains("run.toml") && Catch::Contains("patellar_tendon.stifness"));

  const std::string fraction = test::InputErrorOf([&] { SetParameter(&p, "patellar_tendon.lines", "2.5", "--set"); });
  CHECK_THAT(fraction, Catch::Contains("patellar_tendon.lines") && Catch::Contains("2.5"));

  // strtod would read hexadecimal; a TOML file would not.
  const std::string hex = test::InputErrorOf([&] { SetParameter(&p, "patellar_tendon.stiffness_N_per_mm", "0x10", "--set"); });
  CHECK_THAT(hex, Catch::Contains("0x10"));

  // The stiffness must be > 0.
  const std::string zero = test::InputErrorOf([&] { SetParameter(&p, "patellar_tendon.stiffness_N_per_mm", "0", "--set"); });
  CHECK_THAT(zero, Catch::Contains("out of range") && Catch::Contains("patellar_tendon.stiffness_N_per_mm"));

  const std::string law = test::InputErrorOf([&] { SetParameter(&p, "contact.law", "rubber", "--set"); });
  CHECK_THAT(law, Catch::Contains("rubber"));
  // A refused value leaves the parameters as they were.
  CHECK(GetParameter(p, "patellar_tendon.stiffness_N_per_mm") == GetParameter(KneeParameters{}, "patellar_tendon.stiffness_N_per_mm"));
}

}  // namespace
}  // namespace kneesim
