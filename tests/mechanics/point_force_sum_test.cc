#include "kneesim/mechanics/point_force_sum.h"

#include <random>

#include <catch2/catch.hpp>

#include "kneesim/math/rotation.h"

namespace kneesim {

TEST_CASE("Point forces summed in A's frame give the wrench and stiffness of each added on its own",
          "[mechanics]") {
  // The reference is PairWrench::AddPointForce, with each force's derivative by the
  // pair's 12 coordinates written out from f_W = R_WA f(r), r = R_WA^T (x - o_A), x a
  // material point of B.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vector = [&](double scale) -> Vector3 { return Vector3(u(random), u(random), u(random)) * scale; };
  auto matrix = [&](double scale) {
    Matrix3 M;
    for (int k = 0; k < 9; ++k) M(k) = u(random) * scale;
    return M;
  };
  const Matrix3 R_WA = ExpSO3(Vector3(0.3, -1.1, 0.7));
  const Vector3 o_A(0.01, -0.03, 0.2), o_B(-0.02, 0.05, 0.16);
  PairWrench expected, summed, forces_only;
  PointForceSum sum, sum_forces_only;
  for (int i = 0; i < 50; ++i) {
    const Vector3 r = vector(0.04) + Vector3(0, 0, -0.03), f = vector(300.0);
    const Matrix3 K = matrix(2e5);  // N/m, not symmetric (friction)
    sum.Add(r, f, K);
    sum_forces_only.Add(r, f);
    const Vector3 x = o_A + R_WA * r, f_W = R_WA * f;
    const Matrix3 K_W = R_WA * K * R_WA.transpose();
    Matrix3x12 D;
    D.block<3, 3>(0, 0) = -Skew(f_W) + K_W * Skew(x - o_A);
    D.block<3, 3>(0, 3) = -K_W;
    D.block<3, 3>(0, 6) = -K_W * Skew(x - o_B);
    D.block<3, 3>(0, 9) = K_W;
    expected.AddPointForce(o_A, o_B, x, ReactionPoint::kMovesWithB, x, f_W, D);
  }
  sum.AddTo(R_WA, o_A, o_B, true, &summed);
  sum_forces_only.AddTo(R_WA, o_A, o_B, false, &forces_only);
  CHECK((summed.wrench - expected.wrench).norm() <= 1e-12 * expected.wrench.norm());
  CHECK((forces_only.wrench - expected.wrench).norm() <= 1e-12 * expected.wrench.norm());
  CHECK(forces_only.stiffness.norm() == 0.0);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      INFO("block " << row << ", " << col);
      const Matrix3 e = expected.stiffness.block<3, 3>(3 * row, 3 * col);
      const Matrix3 s = summed.stiffness.block<3, 3>(3 * row, 3 * col);
      CHECK((s - e).norm() <= 1e-12 * expected.stiffness.norm());
    }
  }
}

}  // namespace kneesim
