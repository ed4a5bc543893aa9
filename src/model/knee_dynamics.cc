#include "kneesim/model/knee_dynamics.h"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {

constexpr int kRotation = KneeEquilibrium::kPatellaRotation;

LoadSplit InterpolateSplit(const LoadSplit& a, const LoadSplit& b, double s) {
  LoadSplit split = b;
  split.f_B = a.f_B + s * (b.f_B - a.f_B);
  split.f_ground = a.f_ground + s * (b.f_ground - a.f_ground);
  split.f_collaterals = a.f_collaterals + s * (b.f_collaterals - a.f_collaterals);
  split.f_tendon_target = a.f_tendon_target + s * (b.f_tendon_target - a.f_tendon_target);
  split.tendon_tension_target = a.tendon_tension_target + s * (b.tendon_tension_target - a.tendon_tension_target);
  split.f_residual = a.f_residual + s * (b.f_residual - a.f_residual);
  return split;
}

}  // namespace

KneeDynamics::KneeDynamics(const KneeModel& model, KneeState* state, const KneeInterval& interval)
    : model_(model),
      state_(state),
      interval_(interval),
      equilibrium_(model, state, interval.split0),
      F_(KneeEquilibrium::kSize),
      J_(KneeEquilibrium::kSize, KneeEquilibrium::kSize) {}

Eigen::VectorXd KneeDynamics::GetCoordinates() const {
  return equilibrium_.GetUnknowns().head<kSize>();
}

Eigen::VectorXd KneeDynamics::GetVelocities() const {
  const KneeVelocity& v = state_->velocity;
  Eigen::VectorXd ydot(kSize);
  // At v = 0 the rotation coordinates' rate is the angular velocity (J_l(0) = I).
  ydot << v.psi_rate, v.phi_rate, v.v_GI, v.v_GP, v.w_GP;
  return ydot;
}

Eigen::VectorXd KneeDynamics::PrepareAt(double t, const Eigen::VectorXd& y) {
  const double span = interval_.t1 - interval_.t0;
  const double s = span > 0 ? std::clamp((t - interval_.t0) / span, 0.0, 1.0) : 1.0;
  state_->q.flexion = interval_.flexion0 + s * (interval_.flexion1 - interval_.flexion0);
  equilibrium_.SetSplit(InterpolateSplit(interval_.split0, interval_.split1, s));
  Eigen::VectorXd u(KneeEquilibrium::kSize);
  u.head<kSize>() = y;
  u(KneeEquilibrium::kQuadriceps) =
      interval_.quadriceps_tension0 + s * (interval_.quadriceps_tension1 - interval_.quadriceps_tension0);
  return u;
}

bool KneeDynamics::CalcMassMatrix(const Eigen::VectorXd& y, Eigen::MatrixXd* M) {
  const DynamicsParameters& d = model_.parameters().dynamics;
  M->setZero(kSize, kSize);
  (*M)(KneeEquilibrium::kPsi, KneeEquilibrium::kPsi) = d.femoral_component_inertia;
  (*M)(KneeEquilibrium::kPhi, KneeEquilibrium::kPhi) = d.femoral_component_inertia;
  M->block<3, 3>(KneeEquilibrium::kInsert, KneeEquilibrium::kInsert) = d.insert_mass * Matrix3::Identity();
  M->block<3, 3>(KneeEquilibrium::kPatellaPosition, KneeEquilibrium::kPatellaPosition) =
      d.patella_mass * Matrix3::Identity();
  const Matrix3 J_l = LeftJacobianSO3(y.segment<3>(kRotation));
  M->block<3, 3>(kRotation, kRotation) = d.patella_inertia * J_l.transpose() * J_l;
  return true;
}

bool KneeDynamics::EvaluateAt(double t, const Eigen::VectorXd& y) {
  const Eigen::VectorXd u = PrepareAt(t, y);
  // The residual evaluates the stiffness too; the Jacobian then reuses it.
  if (!equilibrium_.CalcResidual(u, &F_) || !equilibrium_.CalcJacobian(u, &J_)) return false;
  const Matrix3 J_l_T = LeftJacobianSO3(y.segment<3>(kRotation)).transpose();
  Q_ = F_.head<kSize>();
  Q_.segment<3>(kRotation) = J_l_T * F_.segment<3>(kRotation);
  dQ_dy_ = J_.topLeftCorner<kSize, kSize>();
  dQ_dy_.middleRows<3>(kRotation) = J_l_T * J_.block<3, kSize>(kRotation, 0);
  if (!Q_.allFinite() || !dQ_dy_.allFinite()) return false;
  // Modal damping: with K phi = lambda M phi (K the symmetric part of -dQ/dy,
  // Phi^T M Phi = I), C = M Phi diag(2 zeta sqrt(lambda)) Phi^T M for the stable modes.
  Eigen::MatrixXd M(kSize, kSize);
  CalcMassMatrix(y, &M);
  const Eigen::MatrixXd K = -0.5 * (dQ_dy_ + dQ_dy_.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(K, M);
  if (modes.info() != Eigen::Success) return false;
  const double zeta = model_.parameters().dynamics.damping_ratio;
  const Eigen::VectorXd c = (2 * zeta) * modes.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd M_Phi = M * modes.eigenvectors();
  damping_ = M_Phi * c.asDiagonal() * M_Phi.transpose();
  return true;
}

bool KneeDynamics::CalcForces(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& ydot, Eigen::VectorXd* Q) {
  if (!EvaluateAt(t, y)) return false;
  *Q = Q_ - damping_ * ydot;
  return Q->allFinite();
}

bool KneeDynamics::CalcForceJacobians(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& /*ydot*/,
                                      Eigen::MatrixXd* dQ_dy, Eigen::MatrixXd* dQ_dydot) {
  // The damping matrix's own change with y is left out of dQ/dy (it only slows
  // IDA's Newton iterations).
  if (!EvaluateAt(t, y)) return false;
  *dQ_dy = dQ_dy_;
  *dQ_dydot = -damping_;
  return true;
}

void KneeDynamics::SetEndState(const Eigen::VectorXd& y, const Eigen::VectorXd& ydot) {
  Eigen::VectorXd u = PrepareAt(interval_.t1, y);
  equilibrium_.SetFromUnknowns(u);  // also moves the base orientation to the end's
  KneeVelocity& v = state_->velocity;
  v.psi_rate = ydot(KneeEquilibrium::kPsi);
  v.phi_rate = ydot(KneeEquilibrium::kPhi);
  v.v_GI = ydot.segment<3>(KneeEquilibrium::kInsert);
  v.v_GP = ydot.segment<3>(KneeEquilibrium::kPatellaPosition);
  v.w_GP = LeftJacobianSO3(y.segment<3>(kRotation)) * ydot.segment<3>(kRotation);
}

void KneeDynamics::CalcEndResidual(Eigen::VectorXd* F, double* d_tendon_d_quadriceps) {
  // SetEndState made the end orientation the base: its unknowns have v = 0.
  state_->q.flexion = interval_.flexion1;
  equilibrium_.SetSplit(interval_.split1);
  const Eigen::VectorXd u = equilibrium_.GetUnknowns();
  equilibrium_.CalcResidual(u, F);
  equilibrium_.CalcJacobian(u, &J_);
  // Condense the 11 body equations out: with them in equilibrium,
  // dF_11/dT_q = J_11,11 - J_11,b J_bb^{-1} J_b,11.
  const Eigen::MatrixXd J_bb = J_.topLeftCorner<kSize, kSize>();
  const Eigen::VectorXd x = J_bb.partialPivLu().solve(J_.block<kSize, 1>(0, KneeEquilibrium::kQuadriceps));
  *d_tendon_d_quadriceps = J_(KneeEquilibrium::kQuadriceps, KneeEquilibrium::kQuadriceps) -
                           J_.block<1, kSize>(KneeEquilibrium::kQuadriceps, 0).dot(x);
}

}  // namespace kneesim
