#include "kneesim/mechanics/pair_wrench.h"

#include "kneesim/math/rotation.h"

namespace kneesim {

RigidTransform CalcDisplacementMotion(const Vector3& o, const Vector3& dtheta, const Vector3& d_o) {
  RigidTransform X = RigidTransform::Identity();
  X.linear() = ExpSO3(dtheta);
  X.translation() = o + d_o - X.linear() * o;
  return X;
}

Eigen::Matrix<double, 3, 6> CalcPointJacobian(const Vector3& x, const Vector3& o) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = -Skew(x - o);
  J.rightCols<3>().setIdentity();
  return J;
}

void PairWrench::AddPointForce(const Vector3& o_A, const Vector3& o_B, const Vector3& x_A,
                               ReactionPoint reaction, const Vector3& x_B, const Vector3& f,
                               const Matrix3x12& D) {
  const Vector3 r_A = x_A - o_A;
  const Vector3 r_B = x_B - o_B;
  const Matrix3 S_rA = Skew(r_A), S_rB = Skew(r_B), S_f = Skew(f);

  wrench.segment<3>(0) -= r_A.cross(f);
  wrench.segment<3>(3) -= f;
  wrench.segment<3>(6) += r_B.cross(f);
  wrench.segment<3>(9) += f;

  // Force rows: df_A = -D, df_B = D.
  stiffness.middleRows<3>(3) -= D;
  stiffness.middleRows<3>(9) += D;
  // m_B = r_B x f: dm_B = dr_B x f + r_B x df, with dr_B = dtheta_B x r_B, so
  // dr_B x f = Skew(f) Skew(r_B) dtheta_B.
  stiffness.middleRows<3>(6) += S_rB * D;
  stiffness.block<3, 3>(6, 6) += S_f * S_rB;
  // m_A = r_A x (-f): dm_A = Skew(f) dr_A - Skew(r_A) df.
  stiffness.middleRows<3>(0) -= S_rA * D;
  if (reaction == ReactionPoint::kMovesWithA) {
    stiffness.block<3, 3>(0, 0) -= S_f * S_rA;  // dr_A = -Skew(r_A) dtheta_A
  } else {
    // dr_A = dx_B - do_A = do_B - Skew(r_B) dtheta_B - do_A
    stiffness.block<3, 3>(0, 3) -= S_f;
    stiffness.block<3, 3>(0, 6) -= S_f * S_rB;
    stiffness.block<3, 3>(0, 9) += S_f;
  }
}

}  // namespace kneesim
