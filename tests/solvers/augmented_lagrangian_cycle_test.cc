// The rigid insert's augmented Lagrangian along a knee bend: the tolerance holds at
// every contact node of every sample, and the penalty ramp is paid once per series
// (multipliers and penalty are history, carried from sample to sample).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "kneesim/implant/implant_description_io.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/model/knee_model.h"
#include "kneesim/solvers/quasi_static_cycle.h"

namespace kneesim {

TEST_CASE("Augmented Lagrangian knee bend: penetration below the tolerance, the penalty ramp paid once",
          "[solvers][augmented-lagrangian]") {
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  const ImplantDescription implant = ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
  LoadSeries loads = ReadLoadSeries(root / "loads" / "knee_bend.csv", LoadReadOptions{});
  // The first 40 samples (0-6 deg): the contact settles and slides; a fraction of a second.
  constexpr int kSamples = 40;
  loads.samples.resize(kSamples);
  KneeParameters parameters;
  parameters.contact.law.kind = ContactLawKind::kAugmentedLagrangian;
  const NormalContactLaw& law = parameters.contact.law;
  const KneeModel model(implant, parameters);
  const QuasiStaticCycleSolver solver(model);
  KneeState state = solver.MakeInitialState();

  const MeshContactPair* pairs[2] = {&model.tibiofemoral_contact(), &model.patellofemoral_contact()};
  const MeshContactState* states[2] = {&state.tibiofemoral, &state.patellofemoral};
  double last_scale[2] = {1.0, 1.0};
  int updates = 0;
  double peak_pressure = 0.0;  // Pa
  int solved = 0;
  solver.SolveCycle(loads, &state, [&](const SampleResult& r) {
    ++solved;
    INFO("sample " << r.sample);
    CHECK(r.diagnostics.max_penetration <= law.penetration_tolerance);
    for (int k = 0; k < 2; ++k) {
      // Every node that carries pressure, not only the largest reported.
      const MeshContactResults& res = states[k]->results;
      for (std::int32_t i : res.pressed_nodes) CHECK(-res.gap[i] <= law.penetration_tolerance);
      CHECK(pairs[k]->CalcMaxPenetration(*states[k]) <= law.penetration_tolerance);
      // The penalty is history: never lowered from one sample to the next, never past its cap.
      const double scale = states[k]->history.penalty_scale;
      CHECK(scale >= last_scale[k]);
      CHECK(scale <= law.max_penalty_growth);
      last_scale[k] = scale;
      for (std::int32_t i : res.pressed_nodes) peak_pressure = std::max(peak_pressure, res.pressure[i]);
    }
    updates += r.diagnostics.multiplier_updates;
  });
  REQUIRE(solved == kSamples);
  // Below its cap each update doubles the penalty, so at most log2(64) = 6 updates
  // are spent on the ramp in the whole series, once raised it stays. At the cap a
  // node penetrates (p - lambda) / k_cap, under the tolerance while p - lambda <
  // k_cap tol = 640 MPa, which the pressures here are far below (checked): so no
  // update beyond the ramp is needed. (Reset at each sample, the ramp was climbed
  // again wherever a sample needed an update: 18 updates in these 40 samples.)
  const double ramp_steps = std::log(law.max_penalty_growth) / std::log(law.penalty_growth);
  CHECK(peak_pressure < law.max_penalty_growth * law.penalty * law.penetration_tolerance);
  CHECK(updates <= std::lround(ramp_steps));
}

}  // namespace kneesim
