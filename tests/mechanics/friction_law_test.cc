// Regularised Coulomb friction (include/kneesim/mechanics/friction_law.h): the limits
// of stick and slide, the derivatives against central differences, and the slip a
// committed node keeps.

#include "kneesim/mechanics/friction_law.h"

#include <cmath>

#include <catch2/catch.hpp>

namespace kneesim {
namespace {

const FrictionLaw kLaw{0.05, 1e-5, 3.0};

TEST_CASE("FrictionLaw: sliding far beyond eps saturates at mu N against the slip") {
  const Vector3 slip(3e-3, -4e-3, 0.0);  // 500 eps
  const double N = 200.0;
  const FrictionLaw::Result r = kLaw.Calc(slip, N);
  CHECK(r.force.norm() == Approx(0.05 * N).epsilon(1e-5));
  CHECK(r.force.normalized().dot(slip.normalized()) == Approx(-1.0));
  CHECK(r.force.norm() < 0.05 * N);  // never above the Coulomb limit
}

TEST_CASE("FrictionLaw: well inside eps a node sticks with stiffness mu N / eps") {
  const double N = 200.0;
  const Vector3 slip(1e-9, 2e-9, 0.0);  // 1e-4 eps
  const FrictionLaw::Result r = kLaw.Calc(slip, N);
  const double k_stick = 0.05 * N / 1e-5;
  CHECK((r.force + k_stick * slip).norm() < 1e-6 * k_stick * slip.norm());
  CHECK(r.d_force_d_slip(0, 0) == Approx(-k_stick).epsilon(1e-6));
}

TEST_CASE("FrictionLaw: no force without a normal force or a coefficient") {
  CHECK(kLaw.Calc(Vector3(1e-4, 0, 0), 0.0).force.isZero());
  CHECK(FrictionLaw{0.0, 1e-5, 3.0}.Calc(Vector3(1e-4, 0, 0), 100.0).force.isZero());
  CHECK(kLaw.Calc(Vector3::Zero(), 100.0).force.isZero());
}

TEST_CASE("FrictionLaw: df/du and df/dN agree with central differences across stick and slide") {
  const double N = 150.0;
  for (const double scale : {0.3e-5, 1e-5, 4e-5}) {
    const Vector3 slip = scale * Vector3(0.6, -0.8, 0.1);
    const FrictionLaw::Result r = kLaw.Calc(slip, N);
    const double h = 1e-10;
    for (int k = 0; k < 3; ++k) {
      Vector3 du = Vector3::Zero();
      du(k) = h;
      const Vector3 fd = (kLaw.Calc(slip + du, N).force - kLaw.Calc(slip - du, N).force) / (2 * h);
      CHECK((fd - r.d_force_d_slip.col(k)).norm() < 1e-5 * r.d_force_d_slip.norm());
    }
    const Vector3 fd_N = (kLaw.Calc(slip, N + 1e-3).force - kLaw.Calc(slip, N - 1e-3).force) / 2e-3;
    CHECK((fd_N - r.d_force_d_normal).norm() < 1e-9);
  }
}

TEST_CASE("FrictionLaw::RetainSlip keeps up to c eps of the slip, in its direction") {
  const Vector3 small(1e-5, 1e-5, 0.0);  // |u| < 3 eps
  CHECK((kLaw.RetainSlip(small) - small).norm() == 0.0);
  const Vector3 large(0.0, 1e-3, 0.0);
  const Vector3 kept = kLaw.RetainSlip(large);
  CHECK(kept.norm() == Approx(3e-5));
  CHECK(kept.normalized().dot(large.normalized()) == Approx(1.0));
  // A sliding node keeps sliding at mu N c / sqrt(1 + c^2) (header).
  CHECK(kLaw.Calc(kept, 100.0).force.norm() == Approx(0.05 * 100.0 * 3.0 / std::sqrt(10.0)));
}

}  // namespace
}  // namespace kneesim
