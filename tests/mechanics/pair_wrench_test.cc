// The pair wrench (include/kneesim/mechanics/pair_wrench.h): a point force and its
// reaction are in equilibrium, its moments are about each body's origin, and the
// point Jacobian is the derivative of a material point's motion.

#include "kneesim/mechanics/pair_wrench.h"

#include <catch2/catch.hpp>

namespace kneesim {
namespace {

// Moment of a body's wrench about the world origin: m + o x f.
Vector3 MomentAboutWorldOrigin(const Vector3& m, const Vector3& f, const Vector3& o) { return m + o.cross(f); }

TEST_CASE("PairWrench::AddPointForce: action and reaction at one point are in equilibrium") {
  const Vector3 o_A(0.01, -0.02, 0.03), o_B(-0.04, 0.05, 0.0);
  const Vector3 x(0.002, 0.001, -0.003);  // contact: the same point on both bodies
  const Vector3 f_B(3.0, -4.0, 12.0);
  PairWrench pair;
  pair.AddPointForce(o_A, o_B, x, ReactionPoint::kMovesWithB, x, f_B, Matrix3x12::Zero());

  CHECK((pair.force_on_B() - f_B).norm() < 1e-15);
  CHECK((pair.force_on_A() + f_B).norm() < 1e-15);
  CHECK((pair.moment_on_B() - (x - o_B).cross(f_B)).norm() < 1e-15);
  CHECK((pair.moment_on_A() + (x - o_A).cross(f_B)).norm() < 1e-15);
  const Vector3 net_moment = MomentAboutWorldOrigin(pair.moment_on_A(), pair.force_on_A(), o_A) +
                             MomentAboutWorldOrigin(pair.moment_on_B(), pair.force_on_B(), o_B);
  CHECK(net_moment.norm() < 1e-15);
}

TEST_CASE("PairWrench::AddPointForce: forces at two points along their line are in equilibrium") {
  const Vector3 o_A(0, 0, 0), o_B(0.1, 0, 0);
  const Vector3 x_A(0.01, 0.02, 0.0), x_B(0.09, -0.01, 0.02);
  const Vector3 f_B = -50.0 * (x_B - x_A).normalized();  // a spring pulling B toward A
  PairWrench pair;
  pair.AddPointForce(o_A, o_B, x_A, ReactionPoint::kMovesWithA, x_B, f_B, Matrix3x12::Zero());
  const Vector3 net_moment = MomentAboutWorldOrigin(pair.moment_on_A(), pair.force_on_A(), o_A) +
                             MomentAboutWorldOrigin(pair.moment_on_B(), pair.force_on_B(), o_B);
  CHECK(net_moment.norm() < 1e-12);
  CHECK((pair.force_on_A() + pair.force_on_B()).norm() < 1e-15);
}

TEST_CASE("CalcPointJacobian is the derivative of CalcDisplacementMotion's motion of a point") {
  const Vector3 o(0.02, -0.01, 0.04), x(-0.01, 0.03, 0.05);
  const Eigen::Matrix<double, 3, 6> J = CalcPointJacobian(x, o);
  const double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    Vector3 dtheta = Vector3::Zero(), d_o = Vector3::Zero();
    (k < 3 ? dtheta : d_o)(k % 3) = h;
    const Vector3 plus = CalcDisplacementMotion(o, dtheta, d_o) * x;
    const Vector3 minus = CalcDisplacementMotion(o, -dtheta, -d_o) * x;
    CHECK(((plus - minus) / (2 * h) - J.col(k)).norm() < 1e-8);
  }
}

TEST_CASE("CalcDisplacementMotion rotates about the origin, then moves it") {
  const Vector3 o(0.1, 0.2, 0.3);
  const Vector3 dtheta(0.0, 0.0, 0.5), d_o(0.01, 0.0, -0.02);
  const RigidTransform D = CalcDisplacementMotion(o, dtheta, d_o);
  CHECK((D * o - (o + d_o)).norm() < 1e-15);
  // A point 1 m from o along x turns by 0.5 rad about z.
  const Vector3 p = D * (o + Vector3::UnitX());
  CHECK((p - (o + d_o + Vector3(std::cos(0.5), std::sin(0.5), 0.0))).norm() < 1e-12);
}

}  // namespace
}  // namespace kneesim
