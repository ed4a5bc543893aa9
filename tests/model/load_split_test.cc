// The residual-force split (include/kneesim/model/load_split.h): equations (1) and
// (2) balance for any load, the tendon takes the axial share, and a tendon asked to
// push is clamped with the remainder in the residual.

#include "kneesim/model/load_split.h"

#include <catch2/catch.hpp>

#include "kneesim/common/error.h"

namespace kneesim {
namespace {

// The split's parts added up: F^G e_z + F^r + F^P + F^C.
Vector3 SumOfParts(const LoadSplit& split) {
  return Vector3(0, 0, split.f_ground) + split.f_residual + split.f_tendon_target + split.f_collaterals;
}

TEST_CASE("CalcLoadSplit: the tendon carries the axial load left by the ground and the collaterals") {
  const Vector3 f_B(120.0, -300.0, 2400.0);
  const Vector3 f_collaterals(-10.0, 25.0, 140.0);
  const Vector3 tendon_direction = Vector3(0.05, -0.45, 0.89).normalized();
  const double ground = 600.0;
  const LoadSplit split = CalcLoadSplit(f_B, f_collaterals, tendon_direction, ground, 20.0);

  CHECK_FALSE(split.tendon_clamped);
  // (1) with F^r_z = 0: T d_z = F^B_z - F^G - F^C_z.
  CHECK(split.tendon_tension_target * tendon_direction.z() ==
        Approx(f_B.z() - ground - f_collaterals.z()).epsilon(1e-12));
  CHECK(split.f_residual.z() == Approx(0.0).margin(1e-9));
  // F^P lies along the tendon.
  CHECK((split.f_tendon_target - split.tendon_tension_target * tendon_direction).norm() < 1e-9);
  // (1) and (2): the parts sum to the load in every component.
  CHECK((SumOfParts(split) - f_B).norm() < 1e-9);
  CHECK((split.CalcExternalForceOnInsert() - (Vector3(0, 0, ground) + split.f_residual)).norm() < 1e-12);
}

TEST_CASE("CalcLoadSplit: a tendon asked for less than its minimum is clamped, the residual takes the rest") {
  // The ground reaction exceeds the load: (1) would ask the tendon to push.
  const Vector3 f_B(0.0, 50.0, 300.0);
  const Vector3 f_collaterals(0.0, 0.0, 40.0);
  const Vector3 tendon_direction = Vector3(0.0, -0.3, 0.95).normalized();
  const double minimum = 20.0;
  const LoadSplit split = CalcLoadSplit(f_B, f_collaterals, tendon_direction, 500.0, minimum);

  CHECK(split.tendon_clamped);
  CHECK(split.tendon_tension_target == minimum);
  // The axial remainder, negative here, is residual.
  CHECK(split.f_residual.z() ==
        Approx(f_B.z() - 500.0 - f_collaterals.z() - minimum * tendon_direction.z()).epsilon(1e-12));
  CHECK(split.f_residual.z() < 0.0);
  CHECK((SumOfParts(split) - f_B).norm() < 1e-9);
}

TEST_CASE("CalcLoadSplit: exactly the minimum tension is not a clamp") {
  const Vector3 tendon_direction(0.0, 0.0, 1.0);
  const LoadSplit split = CalcLoadSplit(Vector3(0, 0, 100.0), Vector3::Zero(), tendon_direction, 80.0, 20.0);
  CHECK_FALSE(split.tendon_clamped);
  CHECK(split.tendon_tension_target == Approx(20.0));
}

TEST_CASE("CalcLoadSplit: a tendon line without a proximal component is a numerical error") {
  const Vector3 f_B(0.0, 0.0, 1000.0);
  // Horizontal, and pointing distally: (1) has no solution for T.
  CHECK_THROWS_AS(CalcLoadSplit(f_B, Vector3::Zero(), Vector3(0, 1, 0), 0.0, 20.0), NumericalError);
  CHECK_THROWS_AS(CalcLoadSplit(f_B, Vector3::Zero(), Vector3(0, 0.6, -0.8), 0.0, 20.0), NumericalError);
}

}  // namespace
}  // namespace kneesim
