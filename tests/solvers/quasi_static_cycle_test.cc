#include "kneesim/solvers/quasi_static_cycle.h"

#include <catch2/catch.hpp>

#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {

// A configuration moving uniformly with the flexion: every coordinate linear in it,
// the patella turning about a fixed axis at a constant rate.
KneeConfiguration UniformMotion(double flexion) {
  KneeConfiguration q;
  q.flexion = flexion;
  q.phi = 0.01 - 0.05 * flexion;
  q.psi = 0.02 + 0.1 * flexion;
  q.p_GI = Vector3(0.001, -0.002, 0.0005) + flexion * Vector3(-0.01, 0.002, 0.001);
  q.X_GP = MakeRigidTransform(ExpSO3(flexion * Vector3(-0.6, 0.1, 0.05)) * ExpSO3(Vector3(0.1, 0.2, -0.1)),
                              Vector3(0.01, 0.04, 0.0) + flexion * Vector3(0.0, -0.02, -0.03));
  q.quadriceps_tension = 300 + 2000 * flexion;
  return q;
}

double Distance(const KneeConfiguration& a, const KneeConfiguration& b) {
  return std::abs(a.flexion - b.flexion) + std::abs(a.phi - b.phi) + std::abs(a.psi - b.psi) +
         (a.p_GI - b.p_GI).norm() + (a.X_GP.linear() - b.X_GP.linear()).norm() +
         (a.X_GP.translation() - b.X_GP.translation()).norm() +
         1e-6 * std::abs(a.quadriceps_tension - b.quadriceps_tension);
}

}  // namespace

TEST_CASE("The start predictor continues a uniform motion exactly, and not past a reversal",
          "[solvers][predictor]") {
  const double before = 1.0, last = 1.005;
  const KneeConfiguration q_before = UniformMotion(before), q_last = UniformMotion(last);
  // Forward, by the same step, half of it and 1.9 times it: on the motion itself.
  for (double next : {1.01, 1.0075, 1.0145}) {
    INFO("flexion " << next);
    CHECK(Distance(PredictConfiguration(q_before, q_last, next), UniformMotion(next)) < 1e-12);
  }
  // Reversing, standing still, or stepping more than twice as far: the last
  // configuration at the new flexion.
  for (double next : {1.0, 1.005, 1.02}) {
    INFO("flexion " << next);
    KneeConfiguration expected = q_last;
    expected.flexion = next;
    CHECK(Distance(PredictConfiguration(q_before, q_last, next), expected) == 0.0);
  }
  // No step between the two: nothing to extrapolate.
  CHECK(Distance(PredictConfiguration(q_last, q_last, 1.01), UniformMotion(last)) ==
        Approx(0.005).margin(1e-15));
}

}  // namespace kneesim
