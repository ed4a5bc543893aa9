#include "kneesim/mechanics/point_force_sum.h"

#include "kneesim/math/rotation.h"

namespace kneesim {

void PointForceSum::Add(const Vector3& r, const Vector3& f) {
  force_ += f;
  moment_ += r.cross(f);
}

void PointForceSum::Add(const Vector3& r, const Vector3& f, const Matrix3& K) {
  Add(r, f);
  K_ += K;
  // Column by column: K S(r) e_j = K (r x e_j), S(r) M e_j = r x (M e_j).
  Matrix3 K_S;
  K_S.col(0) = r.z() * K.col(1) - r.y() * K.col(2);
  K_S.col(1) = r.x() * K.col(2) - r.z() * K.col(0);
  K_S.col(2) = r.y() * K.col(0) - r.x() * K.col(1);
  K_S_ += K_S;
  for (int j = 0; j < 3; ++j) {
    S_K_.col(j) += r.cross(K.col(j));
    S_K_S_.col(j) += r.cross(K_S.col(j));
  }
  r_f_.noalias() += r * f.transpose();
  r_dot_f_ += r.dot(f);
}

void PointForceSum::AddTo(const Matrix3& R_WA, const Vector3& o_A, const Vector3& o_B, bool with_stiffness,
                          PairWrench* pair) const {
  // To W: vectors R v, matrices R M R^T (S(R r) = R S(r) R^T).
  const Vector3 F = R_WA * force_;
  const Vector3 T = R_WA * moment_;  // sum (x - o_A) x f
  const Vector3 c = o_B - o_A;       // x - o_B = r - c
  pair->wrench.segment<3>(0) -= T;
  pair->wrench.segment<3>(3) -= F;
  pair->wrench.segment<3>(6) += T - c.cross(F);
  pair->wrench.segment<3>(9) += F;
  if (!with_stiffness) return;

  auto to_W = [&](const Matrix3& M) -> Matrix3 { return R_WA * M * R_WA.transpose(); };
  const Matrix3 K = to_W(K_), K_S = to_W(K_S_), S_K = to_W(S_K_), S_K_S = to_W(S_K_S_);
  const Matrix3 r_f = to_W(r_f_);
  const Matrix3 I = Matrix3::Identity();
  const Matrix3 S_r_S_f = r_f.transpose() - r_dot_f_ * I;  // sum S(r) S(f) = f r^T - (r . f) I
  const Matrix3 S_f_S_r = r_f - r_dot_f_ * I;              // sum S(f) S(r)
  const Matrix3 S_F = Skew(F), S_c = Skew(c);
  // Each force f_W = R f(r), r = R^T (x - o_A), x the material point of B, varies as
  // df_W = -S(f_W) dtheta_A + K_W (dx - do_A + S(r) dtheta_A), dx = do_B - S(x - o_B)
  // dtheta_B: by [dtheta_A; do_A; dtheta_B; do_B], D = [-S(f) + K S(r), -K, -K S(r - c), K]
  // in W (r from o_A). Summed:
  const Matrix3 D[4] = {-S_F + K_S, -K, -(K_S - K * S_c), K};
  // m_B = sum S(r - c) f: rows sum S(r - c) D, and S(f) S(r - c) dtheta_B from the arm.
  const Matrix3 S_K_c = S_K - S_c * K;  // sum S(r - c) K
  const Matrix3 arm_B = S_f_S_r - S_F * S_c;
  const Matrix3 E[4] = {-S_r_S_f + S_K_S - S_c * D[0], -S_K_c, -(S_K_S - S_K * S_c - S_c * K_S + S_c * K * S_c),
                        S_K_c};
  // m_A = -sum S(r) f: rows -sum S(r) D; its arm x - o_A moves with B (do_B, dtheta_B)
  // and with o_A.
  const Matrix3 G[4] = {S_r_S_f - S_K_S, S_K, S_K_S - S_K * S_c, -S_K};
  Matrix12& k = pair->stiffness;
  for (int j = 0; j < 4; ++j) {
    k.block<3, 3>(0, 3 * j) += G[j];
    k.block<3, 3>(3, 3 * j) -= D[j];
    k.block<3, 3>(6, 3 * j) += E[j];
    k.block<3, 3>(9, 3 * j) += D[j];
  }
  k.block<3, 3>(6, 6) += arm_B;
  k.block<3, 3>(0, 3) -= S_F;
  k.block<3, 3>(0, 6) -= arm_B;
  k.block<3, 3>(0, 9) += S_F;
}

}  // namespace kneesim
