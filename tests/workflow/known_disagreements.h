#pragma once
// Every known disagreement of kneesim's validation, in one place: the quantity, the
// value measured when it was recorded, and a tolerance. The validation tests assert
// each one equals its recorded value within the tolerance, and that a band claim
// with a recorded disagreement is still outside its band: a change in either
// direction (better or worse) fails the test, so it is seen and recorded here again,
// with its reason in docs/validation.md ("Known disagreements", item numbers below).
// A quantity not listed must meet its band.
//
// Recorded on 2026-12-19 with the elastoplastic foundation as the default law
// (commit "Known disagreements recorded with tolerances"), by
//   ./build/tests/kneesim_tests "[validation]"
// Tolerances: 0.5 % of the value (0.005 for the shares and ratios): results are
// deterministic (byte-identical between runs), so this passes only an unchanged model,
// and any model change that moves a disagreement by more than half a percent shows.

#include <cmath>
#include <string>

namespace kneesim::test {

struct KnownDisagreement {
  const char* quantity;  ///< "<activity> <quantity>" as the validation test names it
  double recorded;       ///< the measured value, in the unit of the quantity
  double tolerance;      ///< the same unit
  const char* why;       ///< where docs/validation.md explains it
};

inline constexpr KnownDisagreement kKnownDisagreements[] = {
    // In-vivo band 42 +- 8 % (Kutzner et al. 2010): the UC insert's congruent medial
    // and lateral compartments share the load about equally.
    {"knee-bend medial share of the tibial force at its peak", 0.502, 0.005, "item 3"},
    {"sit-down medial share of the tibial force at its peak", 0.507, 0.005, "item 3"},
    {"stand-up medial share of the tibial force at its peak", 0.523, 0.005, "item 3"},
    // The published tibial contact force sums (ratio kneesim / published, band 0.85-1.15):
    // the reconstructed loads' F^B_z against the published model's contact forces.
    {"knee-bend tibial force going down at 30 deg / published", 0.759, 0.005, "item 2"},
    {"knee-bend tibial force going down at 60 deg / published", 0.762, 0.005, "item 2"},
    {"knee-bend tibial force going down at 75 deg / published", 0.761, 0.005, "item 2"},
    {"knee-bend tibial force going down at 90 deg / published", 0.763, 0.005, "item 2"},
    // Against the published model alone (another implant; no band): ratios.
    {"knee-bend peak patello-femoral force / published", 1.314, 0.007, "item 1"},
    {"stand-up peak patello-femoral force / published", 1.150, 0.006, "item 1"},
    {"knee-bend max femoral AP translation / published", 1.387, 0.007, "item 4"},
    {"knee-bend max tibial rotation / published", 0.794, 0.005, "item 5"},
    // The Grand Challenge 6 implant (../shared), the same claims.
    {"knee-bend on gc6-dm medial share of the tibial force at its peak", 0.506, 0.005, "item 3"},
    {"knee-bend on gc6-dm tibial force going down at 30 deg / published", 0.761, 0.005, "item 2"},
    {"knee-bend on gc6-dm tibial force going down at 60 deg / published", 0.762, 0.005, "item 2"},
    {"knee-bend on gc6-dm tibial force going down at 75 deg / published", 0.758, 0.005, "item 2"},
    {"knee-bend on gc6-dm tibial force going down at 90 deg / published", 0.761, 0.005, "item 2"},
    {"knee-bend on gc6-dm peak patello-femoral force / published", 1.095, 0.006, "item 1"},
    {"knee-bend on gc6-dm max femoral AP translation / published", 0.768, 0.005, "item 4"},
    {"knee-bend on gc6-dm max tibial rotation / published", 0.710, 0.005, "item 5"},
    // Sauer et al. 2022's resurfacing study, 8 virtual specimens on the rig squat: the
    // centred button medializes the patella by 2.7 +- 1.2 mm in the cadavers (band: mean
    // +- SD), 0.852 mm here (recorded 2026-12-20 by the test "Validation: the
    // resurfacing study's medialization ...").
    {"resurfacing study medialization after a centred button (mm)", 0.852, 0.005, "item 12"},
};

inline const KnownDisagreement* FindKnownDisagreement(const std::string& quantity) {
  for (const KnownDisagreement& d : kKnownDisagreements)
    if (quantity == d.quantity) return &d;
  return nullptr;
}

}  // namespace kneesim::test
