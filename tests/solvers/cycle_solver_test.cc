#include "kneesim/solvers/cycle_solver.h"

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "kneesim/common/error.h"

namespace kneesim {
namespace {

// A stand-in for a solver's step: it converges only over intervals no longer than
// `max_step_s`, advances the flexion to the step's end and counts the steps it
// committed. A failing step leaves the state spoiled, as a diverged Newton or
// integration does, so that a missing restore shows.
struct StepRecord {
  double from_s, to_s;
  bool last;
  bool had_start_copy;
};

struct FakeStepper {
  double max_step_s;
  KneeState* state;
  std::vector<StepRecord> calls;

  SampleResult operator()(const LoadSample& from, const LoadSample& to, bool last, const KneeStateSnapshot* start) {
    calls.push_back({from.time, to.time, last, start != nullptr});
    if (start) {  // the copy is of the state the step starts from
      REQUIRE(start->q().flexion == state->q.flexion);
    }
    REQUIRE(state->q.flexion == Approx(from.flexion).margin(1e-15));  // each substep from the last one's end
    if (to.time - from.time > max_step_s * (1 + 1e-12)) {
      state->q.flexion = std::numeric_limits<double>::quiet_NaN();
      throw NumericalError("step from " + std::to_string(from.time) + " s did not converge");
    }
    state->q.flexion = to.flexion;
    ++state->solved_samples;
    SampleResult result;
    result.time = to.time;
    return result;
  }
};

LoadSample Sample(double time_s, double flexion_rad) {
  LoadSample s;
  s.time = time_s;
  s.flexion = flexion_rad;
  return s;
}

}  // namespace

TEST_CASE("Cutbacks: a step that converges whole is solved once", "[solvers]") {
  KneeState state;
  state.q.flexion = 0.2;
  FakeStepper stepper{1.0, &state, {}};
  const SampleResult r = SolveWithCutbacks(Sample(0, 0.2), Sample(1, 0.6), {2, 4}, &state, std::ref(stepper));
  REQUIRE(stepper.calls.size() == 1);
  CHECK(stepper.calls[0].last);
  CHECK(stepper.calls[0].had_start_copy);
  CHECK(r.diagnostics.substeps == 1);
  CHECK(state.q.flexion == 0.6);
}

TEST_CASE("Cutbacks: a step that fails whole is solved in the fewest substeps that converge, each from the "
          "one before",
          "[solvers]") {
  KneeState state;
  state.q.flexion = 0.2;
  // Converges over a quarter of the interval, not over half of it.
  FakeStepper stepper{0.3, &state, {}};
  const SampleResult r = SolveWithCutbacks(Sample(0, 0.2), Sample(1, 0.6), {2, 4, 8}, &state, std::ref(stepper));
  CHECK(r.diagnostics.substeps == 4);
  CHECK(r.time == 1.0);
  CHECK(state.q.flexion == Approx(0.6).margin(1e-15));
  CHECK(state.solved_samples == 4);  // the failed attempts committed nothing
  // The whole step, the first half-step, then four quarter-steps.
  const std::vector<double> from{0, 0, 0, 0.25, 0.5, 0.75}, to{1, 0.5, 0.25, 0.5, 0.75, 1};
  REQUIRE(stepper.calls.size() == from.size());
  for (std::size_t k = 0; k < from.size(); ++k) {
    INFO("call " << k);
    CHECK(stepper.calls[k].from_s == Approx(from[k]).margin(1e-15));
    CHECK(stepper.calls[k].to_s == Approx(to[k]).margin(1e-15));
    CHECK(stepper.calls[k].last == (to[k] == 1));
    // Only an attempt's first step starts from the state the helper copied.
    CHECK(stepper.calls[k].had_start_copy == (from[k] == 0));
  }
}

TEST_CASE("Cutbacks: when every substepping fails, the state is restored and the error names what was tried",
          "[solvers]") {
  KneeState state;
  state.q.flexion = 0.2;
  state.solved_samples = 7;
  FakeStepper stepper{0.1, &state, {}};
  REQUIRE_THROWS_WITH(SolveWithCutbacks(Sample(2, 0.2), Sample(3, 0.6), {2, 4}, &state, std::ref(stepper)),
                      Catch::Contains("step from 2.000000 s did not converge") &&
                          Catch::Contains("then 2, 4 substeps from the previous sample"));
  CHECK(state.q.flexion == 0.2);
  CHECK(state.solved_samples == 7);
  CHECK(stepper.calls.size() == 3);  // the whole step and each substepping's first substep
}

}  // namespace kneesim
