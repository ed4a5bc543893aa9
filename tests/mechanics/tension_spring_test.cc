// The tension-only spring and the pulling force (include/kneesim/mechanics/
// tension_spring.h): the law, the pretension rule, equilibrium of the pair, and the
// 12 x 12 stiffness against central differences of the wrench of moved bodies.

#include "kneesim/mechanics/tension_spring.h"

#include <functional>

#include <catch2/catch.hpp>

namespace kneesim {
namespace {

struct PairPose {
  Vector3 o_A, x_A, o_B, x_B;
};

// The pose after the small displacement u = [dtheta_A; do_A; dtheta_B; do_B].
PairPose Displace(const PairPose& p, const Vector12& u) {
  const RigidTransform D_A = CalcDisplacementMotion(p.o_A, u.segment<3>(0), u.segment<3>(3));
  const RigidTransform D_B = CalcDisplacementMotion(p.o_B, u.segment<3>(6), u.segment<3>(9));
  return {D_A * p.o_A, D_A * p.x_A, D_B * p.o_B, D_B * p.x_B};
}

// Largest difference between `pair.stiffness` and central differences of
// `wrench_at`'s wrench, relative to the largest stiffness entry.
double StiffnessError(const PairWrench& pair, const std::function<Vector12(const PairPose&)>& wrench_at,
                      const PairPose& pose) {
  const double h = 1e-7;
  Matrix12 fd;
  for (int k = 0; k < 12; ++k) {
    Vector12 u = Vector12::Zero();
    u(k) = h;
    fd.col(k) = (wrench_at(Displace(pose, u)) - wrench_at(Displace(pose, -u))) / (2 * h);
  }
  return (fd - pair.stiffness).cwiseAbs().maxCoeff() / pair.stiffness.cwiseAbs().maxCoeff();
}

const PairPose kPose{Vector3(0.0, 0.0, 0.0), Vector3(0.01, 0.02, -0.005),
                     Vector3(0.03, -0.04, 0.10), Vector3(0.02, -0.01, 0.06)};

TEST_CASE("TensionSpring: slack below its reference length, linear above") {
  const TensionSpring spring{2.0e4, 0.05};
  CHECK(spring.CalcTension(0.049) == 0.0);
  CHECK(spring.CalcTension(0.05) == 0.0);
  CHECK(spring.CalcTension(0.052) == Approx(40.0));
  // The pretension rule: L0 gives T0 at the given length.
  const double L0 = TensionSpring::CalcReferenceLength(2.0e4, 0.06, 100.0);
  CHECK(TensionSpring{2.0e4, L0}.CalcTension(0.06) == Approx(100.0));
}

TEST_CASE("TensionSpring::Apply: the pull lies along the spring, and the pair is in equilibrium") {
  const double L = (kPose.x_B - kPose.x_A).norm();
  const TensionSpring spring{1.5e4, 0.9 * L};
  PairWrench pair;
  const TensionSpring::Evaluation ev = spring.Apply(kPose.o_A, kPose.x_A, kPose.o_B, kPose.x_B, &pair);
  CHECK(ev.length == Approx(L));
  CHECK(ev.tension == Approx(1.5e4 * 0.1 * L));
  const Vector3 e = (kPose.x_B - kPose.x_A) / L;
  CHECK((ev.f_B + ev.tension * e).norm() < 1e-12);  // B is pulled toward A
  CHECK((pair.force_on_A() + pair.force_on_B()).norm() < 1e-12);
  const Vector3 net_moment = pair.moment_on_A() + kPose.o_A.cross(pair.force_on_A()) + pair.moment_on_B() +
                             kPose.o_B.cross(pair.force_on_B());
  CHECK(net_moment.norm() < 1e-12);
}

TEST_CASE("TensionSpring::Apply: stiffness and dT/du agree with central differences") {
  const double L = (kPose.x_B - kPose.x_A).norm();
  const TensionSpring spring{1.5e4, 0.9 * L};
  PairWrench pair;
  const TensionSpring::Evaluation ev = spring.Apply(kPose.o_A, kPose.x_A, kPose.o_B, kPose.x_B, &pair);
  const auto wrench_at = [&](const PairPose& p) {
    PairWrench w;
    spring.Apply(p.o_A, p.x_A, p.o_B, p.x_B, &w);
    return Vector12(w.wrench);
  };
  CHECK(StiffnessError(pair, wrench_at, kPose) < 1e-6);

  const double h = 1e-7;
  for (int k = 0; k < 12; ++k) {
    Vector12 u = Vector12::Zero();
    u(k) = h;
    const PairPose plus = Displace(kPose, u), minus = Displace(kPose, -u);
    const double dT = (spring.CalcTension((plus.x_B - plus.x_A).norm()) -
                       spring.CalcTension((minus.x_B - minus.x_A).norm())) / (2 * h);
    CHECK(dT == Approx(ev.d_tension(k)).margin(1e-6 * ev.d_tension.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("TensionSpring::Apply: a slack spring adds nothing") {
  const double L = (kPose.x_B - kPose.x_A).norm();
  PairWrench pair;
  const TensionSpring::Evaluation ev = TensionSpring{1.5e4, 1.1 * L}.Apply(kPose.o_A, kPose.x_A, kPose.o_B, kPose.x_B, &pair);
  CHECK(ev.tension == 0.0);
  CHECK(pair.wrench.isZero());
  CHECK(pair.stiffness.isZero());
}

TEST_CASE("ApplyPullingForce: a fixed tension toward A, with its geometric stiffness") {
  const double T = 800.0;
  PairWrench pair;
  const Vector3 df_dT = ApplyPullingForce(T, kPose.o_A, kPose.x_A, kPose.o_B, kPose.x_B, &pair);
  const Vector3 e = (kPose.x_B - kPose.x_A).normalized();
  CHECK((df_dT + e).norm() < 1e-12);
  CHECK((pair.force_on_B() + T * e).norm() < 1e-9);
  const auto wrench_at = [&](const PairPose& p) {
    PairWrench w;
    ApplyPullingForce(T, p.o_A, p.x_A, p.o_B, p.x_B, &w);
    return Vector12(w.wrench);
  };
  CHECK(StiffnessError(pair, wrench_at, kPose) < 1e-6);
}

}  // namespace
}  // namespace kneesim
