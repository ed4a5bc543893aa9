#include "kneesim/mechanics/cable_wrap.h"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "kneesim/math/rotation.h"
#include "kneesim/mechanics/tension_spring.h"

namespace kneesim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A cylinder of radius 30 mm about x through the origin, wrapping on its +y side:
// the quadriceps wrap's shape.
WrapCylinder Trochlea() {
  WrapCylinder c;
  c.radius = 0.030;
  return c;
}

// Length of the path after the pair is displaced by d = [dtheta_A; do_A; dtheta_B; do_B].
double DisplacedLength(const WrapCylinder& c, const Vector3& o_A, const Vector3& x_A, const Vector3& o_B,
                       const Vector3& x_B, const Eigen::Matrix<double, 12, 1>& d) {
  const RigidTransform X_A = CalcDisplacementMotion(o_A, d.segment<3>(0), d.segment<3>(3));
  const RigidTransform X_B = CalcDisplacementMotion(o_B, d.segment<3>(6), d.segment<3>(9));
  return CalcWrappedPath(c.Transformed(X_A), X_A * x_A, X_B * x_B).length;
}

TEST_CASE("cable wrap: a segment that clears the cylinder stays straight", "[cable_wrap]") {
  const WrapCylinder c = Trochlea();
  // Both ends anterior of the cylinder: the segment never comes near it.
  const Vector3 x_A(0, 0.045, 0.15), x_B(0.002, 0.040, -0.02);
  const WrappedPath p = CalcWrappedPath(c, x_A, x_B);
  CHECK_FALSE(p.wrapped);
  CHECK(p.length == Approx((x_A - x_B).norm()).epsilon(1e-15));
  CHECK((p.tangent_B - x_A).norm() == 0.0);
}

TEST_CASE("cable wrap: a planar wrap is tangent, arc, tangent, with the textbook length", "[cable_wrap]") {
  const WrapCylinder c = Trochlea();
  const double r = c.radius;
  // Insertion below and anterior (60 deg below the +y side, 40 mm from the axis), the
  // origin far up the shaft: the straight segment cuts through the cylinder.
  const double dB = 0.040, aB = -60 * kPi / 180;
  const Vector3 x_B(0, dB * std::cos(aB), dB * std::sin(aB)), x_A(0, 0.032, 0.20);
  const WrappedPath p = CalcWrappedPath(c, x_A, x_B);
  REQUIRE(p.wrapped);
  // The tangent points lie on the cylinder, and each free segment is normal to the
  // radius there.
  for (const auto& [t, x] : {std::pair{p.tangent_B, x_B}, std::pair{p.tangent_A, x_A}}) {
    const Vector3 radial(0, t.y(), t.z());
    CHECK(radial.norm() == Approx(r).epsilon(1e-12));
    CHECK(std::abs(radial.normalized().dot((x - t).normalized())) < 1e-12);
  }
  const double dA = std::hypot(x_A.y(), x_A.z()), aA = std::atan2(x_A.z(), x_A.y());
  const double arc = (aA - std::acos(r / dA)) - (aB + std::acos(r / dB));
  CHECK(p.wrap_angle == Approx(arc).epsilon(1e-12));
  const double expected = std::sqrt(dB * dB - r * r) + r * arc + std::sqrt(dA * dA - r * r);
  CHECK(p.length == Approx(expected).epsilon(1e-12));
  CHECK(p.length > (x_A - x_B).norm());  // the straight segment was not admissible
}

TEST_CASE("cable wrap: the path is the shortest one over the cylinder (helical case)", "[cable_wrap]") {
  const WrapCylinder c = Trochlea();
  // Ends 14 mm apart along the axis: the arc is a helix.
  const Vector3 x_B(0.004, 0.020, -0.031), x_A(0.018, 0.030, 0.19);
  const WrappedPath p = CalcWrappedPath(c, x_A, x_B);
  REQUIRE(p.wrapped);
  // Any path leaving x_B to a point on the cylinder that x_B sees (at or before the
  // tangent point: later points hide behind the cylinder), on along the cylinder's
  // surface (the unrolled straight line) and to x_A is no shorter: try points around
  // the tangent point, in angle and along the axis.
  for (double da : {-0.05, -0.01, -0.002, 0.0})
    for (double dz : {-0.002, -0.0005, 0.0, 0.0005, 0.002}) {
      const Vector3 t(p.tangent_B.x() + dz, 0, 0);
      const double a = std::atan2(p.tangent_B.z(), p.tangent_B.y()) + da;
      const Vector3 q(t.x(), c.radius * std::cos(a), c.radius * std::sin(a));
      // From q the rest of the way: the shortest wrapped path from a point on the
      // cylinder (a point 1e-9 m outside it stands for q).
      const Vector3 q_out = q + 1e-9 * Vector3(0, std::cos(a), std::sin(a));
      const double rest = CalcWrappedPath(c, x_A, q_out).length;
      CHECK((x_B - q).norm() + rest >= p.length - 1e-9);
    }
}

TEST_CASE("cable wrap: the wrench does the virtual work of a constant tension, -T dL", "[cable_wrap]") {
  // For a cable of fixed tension T, the generalised forces on both bodies are
  // -T dL/dq: this checks the pull on B and the reaction's line of action on A
  // (origin pull plus wrap pressure) at once.
  const WrapCylinder c = Trochlea();
  const double T = 1200.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  int wrapped = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 o_A(jitter(rng), jitter(rng), jitter(rng));  // femur origin near the axis
    // The patella below and in front of the cylinder (deep flexion), the origin up
    // the shaft: the straight line would cut through the cylinder.
    const Vector3 o_B(0.01 + jitter(rng), 0.026 + jitter(rng), -0.040 + jitter(rng));
    const Vector3 x_A(0.01 + jitter(rng), 0.035 + jitter(rng), 0.18 + jitter(rng));
    const Vector3 x_B = o_B + Vector3(jitter(rng), -0.004 + 0.5 * jitter(rng), 0.006 + 0.5 * jitter(rng));
    PairWrench pair;
    WrappedPath path;
    ApplyWrappedPullingForce(T, c, o_A, x_A, o_B, x_B, true, &pair, &path);
    wrapped += path.wrapped;
    for (int k = 0; k < 12; ++k) {
      const double h = (k % 6) < 3 ? 1e-6 : 1e-7;
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      d(k) = h;
      const double plus = DisplacedLength(c, o_A, x_A, o_B, x_B, d);
      d(k) = -h;
      const double minus = DisplacedLength(c, o_A, x_A, o_B, x_B, d);
      const double generalised = -T * (plus - minus) / (2 * h);
      // N or N m; lever arms of about 0.1 m: 1e-4 N m is far below the solver's 5e-4.
      CHECK(pair.wrench(k) == Approx(generalised).margin(1e-4));
    }
  }
  CHECK(wrapped >= 15);  // the trials exercise the wrap, not only straight lines
}

TEST_CASE("cable wrap: the force stiffness on B is the derivative of the force", "[cable_wrap]") {
  const WrapCylinder c = Trochlea();
  const double T = 800.0;
  const Vector3 o_A = Vector3::Zero(), o_B(0.01, 0.026, -0.040);
  const Vector3 x_A(0.012, 0.034, 0.18), x_B = o_B + Vector3(0.001, -0.004, 0.006);
  PairWrench pair;
  ApplyWrappedPullingForce(T, c, o_A, x_A, o_B, x_B, true, &pair);
  REQUIRE(CalcWrappedPath(c, x_A, x_B).wrapped);
  // Move B's origin along each axis and compare the change of the force on B.
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6;
    Vector3 step = Vector3::Zero();
    step(i) = h;
    PairWrench plus, minus;
    ApplyWrappedPullingForce(T, c, o_A, x_A, o_B + step, x_B + step, true, &plus);
    ApplyWrappedPullingForce(T, c, o_A, x_A, o_B - step, x_B - step, true, &minus);
    const Vector3 df = (plus.wrench.segment<3>(9) - minus.wrench.segment<3>(9)) / (2 * h);
    CHECK((pair.stiffness.block<3, 1>(9, 9 + i) - df).norm() < 1e-4 * (T / 0.05));
  }
  // The whole 12 x 12 stiffness, A's moment included: central differences of the
  // wrench with both bodies displaced (moments about the displaced origins).
  for (int k = 0; k < 12; ++k) {
    const double h = (k % 6) < 3 ? 1e-6 : 1e-7;
    Vector12 wrench[2];
    for (int side = 0; side < 2; ++side) {
      Vector12 d = Vector12::Zero();
      d(k) = side == 0 ? h : -h;
      const RigidTransform X_A = CalcDisplacementMotion(o_A, d.segment<3>(0), d.segment<3>(3));
      const RigidTransform X_B = CalcDisplacementMotion(o_B, d.segment<3>(6), d.segment<3>(9));
      PairWrench displaced;
      ApplyWrappedPullingForce(T, c.Transformed(X_A), X_A * o_A, X_A * x_A, X_B * o_B, X_B * x_B, false, &displaced);
      wrench[side] = displaced.wrench;
    }
    const Vector12 numeric = (wrench[0] - wrench[1]) / (2 * h);
    INFO("coordinate " << k << ": analytic " << pair.stiffness.col(k).transpose() << "\nnumeric " << numeric.transpose());
    // N/m and N m/rad of order T / 0.05 m and T x 0.1 m: 1e-4 of those.
    CHECK((pair.stiffness.col(k) - numeric).norm() < 1e-4 * (k % 6 < 3 ? T * 0.1 : T / 0.05));
  }
  // Without the stiffness the wrench is the same, to the last bit.
  PairWrench forces_only;
  ApplyWrappedPullingForce(T, c, o_A, x_A, o_B, x_B, false, &forces_only);
  CHECK(forces_only.wrench == pair.wrench);
}

TEST_CASE("cable wrap: a line that clears the cylinder is the straight pulling force, stiffness included",
          "[cable_wrap]") {
  const WrapCylinder c = Trochlea();
  const double T = 800.0;
  const Vector3 o_A = Vector3::Zero(), o_B(0.002, 0.045, -0.020);
  const Vector3 x_A(0, 0.045, 0.15), x_B = o_B + Vector3(0, -0.002, 0.004);
  REQUIRE_FALSE(CalcWrappedPath(c, x_A, x_B).wrapped);
  PairWrench wrapped, straight;
  const Vector3 df_dT = ApplyWrappedPullingForce(T, c, o_A, x_A, o_B, x_B, true, &wrapped);
  CHECK(df_dT == ApplyPullingForce(T, o_A, x_A, o_B, x_B, &straight));
  CHECK(wrapped.wrench == straight.wrench);
  CHECK(wrapped.stiffness == straight.stiffness);
}

}  // namespace
}  // namespace kneesim
