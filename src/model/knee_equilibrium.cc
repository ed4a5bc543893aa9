#include "kneesim/model/knee_equilibrium.h"

#include "kneesim/math/rotation.h"

namespace kneesim {
namespace {
// Body blocks in the 18-vectors: [dtheta; do] per body.
constexpr int kFemur = 0, kInsertBody = 1, kPatella = 2;
// Slope of a slack patellar-tendon line in the tendon equation, as a fraction of its
// stiffness (see Evaluate): 1, the signed spring tension, tells Newton exactly how
// far the line is from carrying the target. It differs from the tension-only force
// only when a line is slack at the solution (then the other lines carry the
// difference, and results.csv reports the actual tension).
constexpr double kSlackEquationSlope = 1.0;

template <typename W, typename K>
void Scatter(int a, int b, const PairWrench& pair, bool with_stiffness, W* wrench, K* stiffness) {
  wrench->template segment<6>(6 * a) += pair.wrench.head<6>();
  wrench->template segment<6>(6 * b) += pair.wrench.tail<6>();
  if (!with_stiffness) return;
  stiffness->template block<6, 6>(6 * a, 6 * a) += pair.stiffness.block<6, 6>(0, 0);
  stiffness->template block<6, 6>(6 * a, 6 * b) += pair.stiffness.block<6, 6>(0, 6);
  stiffness->template block<6, 6>(6 * b, 6 * a) += pair.stiffness.block<6, 6>(6, 0);
  stiffness->template block<6, 6>(6 * b, 6 * b) += pair.stiffness.block<6, 6>(6, 6);
}
}  // namespace

KneeEquilibrium::KneeEquilibrium(const KneeModel& model, KneeState* state, const LoadSplit& split)
    : model_(model), state_(state), split_(split), R_GP0_(state->q.X_GP.linear()) {}

Eigen::VectorXd KneeEquilibrium::GetUnknowns() const {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(kSize);
  const KneeConfiguration& q = state_->q;
  u(kPsi) = q.psi;
  u(kPhi) = q.phi;
  u.segment<3>(kInsert) = q.p_GI;
  u.segment<3>(kPatellaPosition) = q.X_GP.translation();
  u(kQuadriceps) = q.quadriceps_tension;
  return u;
}

KneeConfiguration KneeEquilibrium::ConfigurationOf(const Eigen::VectorXd& u) const {
  KneeConfiguration q = state_->q;
  q.psi = u(kPsi);
  q.phi = u(kPhi);
  q.p_GI = u.segment<3>(kInsert);
  q.X_GP = MakeRigidTransform(ExpSO3(u.segment<3>(kPatellaRotation)) * R_GP0_, u.segment<3>(kPatellaPosition));
  q.quadriceps_tension = u(kQuadriceps);
  return q;
}

void KneeEquilibrium::SetFromUnknowns(const Eigen::VectorXd& u) {
  state_->q = ConfigurationOf(u);
  R_GP0_ = state_->q.X_GP.linear();
}

void KneeEquilibrium::CalcScales(Eigen::VectorXd* u_scale, Eigen::VectorXd* f_scale) const {
  // Typical magnitudes: rotations 0.01 rad, translations 1 mm, quadriceps 100 N.
  u_scale->resize(kSize);
  *u_scale << 100, 100, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3, 100, 100, 100, 0.01;
  const SolverParameters& s = model_.parameters().solver;
  f_scale->resize(kSize);
  const double m = 1.0 / s.moment_tolerance, f = 1.0 / s.force_tolerance;
  *f_scale << m, m, f, f, f, f, f, f, m, m, m, f;
}

void KneeEquilibrium::Evaluate(const Eigen::VectorXd& u, bool with_stiffness, KneeForces* forces) {
  stiffness_u_.resize(0);  // the workspace no longer belongs to an earlier point
  const KneeConfiguration q = ConfigurationOf(u);
  BodyPoses b;
  b.X_GF = MakeRigidTransform(KneeModel::CalcFemurRotation(q.flexion, q.phi, q.psi), model_.p_GC());
  b.X_GI = MakeRigidTransform(Matrix3::Identity(), q.p_GI);
  b.X_GP = q.X_GP;
  b.o_F = b.X_GF.translation(), b.o_I = b.X_GI.translation(), b.o_P = b.X_GP.translation();

  wrench_.setZero();
  if (with_stiffness) {
    stiffness_.setZero();
    dW_dTq_.setZero();
    d_tendon_tension_.setZero();
  }
  AddContacts(b, with_stiffness, forces);
  AddPatellarTendon(b, with_stiffness, forces);
  AddQuadriceps(b, q.quadriceps_tension, with_stiffness, forces);
  AddCollaterals(b, with_stiffness, forces);
  // Ground reaction and residual force on the insert (their point of application
  // does not matter: the insert's rotations are fixed).
  wrench_.segment<3>(6 * kInsertBody + 3) += split_.CalcExternalForceOnInsert();
}

void KneeEquilibrium::AddContacts(const BodyPoses& b, bool with_stiffness, KneeForces* forces) {
  PairWrench pair;
  // Without stiffness at the last evaluation's poses (the forces after a solve, at
  // its last iterate), the contacts are not evaluated again: their state and
  // wrenches are those poses'.
  const bool contacts_known = !with_stiffness && has_contact_poses_ && b.X_GF.matrix() == contact_X_GF_.matrix() &&
                              b.X_GI.matrix() == contact_X_GI_.matrix() && b.X_GP.matrix() == contact_X_GP_.matrix();

  // Tibio-femoral contact: master femur, nodes on the insert.
  if (contacts_known) {
    pair.wrench = tibiofemoral_wrench_;
  } else {
    has_contact_poses_ = false;  // until both pairs hold these poses
    model_.tibiofemoral_contact().Evaluate(b.X_GF, b.X_GI, &state_->tibiofemoral, &pair, with_stiffness);
    tibiofemoral_wrench_ = pair.wrench;
  }
  Scatter(kFemur, kInsertBody, pair, with_stiffness, &wrench_, &stiffness_);
  if (forces) {
    forces->f_contact_on_femur = pair.force_on_A();
    forces->m_contact_on_femur_O = -pair.moment_on_B();  // (about O, the insert's origin)
    forces->tibial_regions = model_.tibiofemoral_contact().Summarise(b.X_GF, state_->tibiofemoral);
  }

  // Patello-femoral contact: nodes on the button under the compliant laws, on the
  // femur under the rigid one (KneeModel).
  pair.SetZero();
  const auto [X_GA_pf, X_GB_pf] = model_.CalcPatellofemoralPoses(b.X_GF, b.X_GP);
  const bool button_nodes = model_.patellofemoral_nodes_on_button();
  if (contacts_known) {
    pair.wrench = patellofemoral_wrench_;
  } else {
    model_.patellofemoral_contact().Evaluate(X_GA_pf, X_GB_pf, &state_->patellofemoral, &pair, with_stiffness);
    patellofemoral_wrench_ = pair.wrench;
    has_contact_poses_ = true;
    contact_X_GF_ = b.X_GF;
    contact_X_GI_ = b.X_GI;
    contact_X_GP_ = b.X_GP;
  }
  Scatter(button_nodes ? kFemur : kPatella, button_nodes ? kPatella : kFemur, pair, with_stiffness, &wrench_,
          &stiffness_);
  if (forces) {
    forces->patellofemoral = model_.patellofemoral_contact().Summarise(X_GA_pf, state_->patellofemoral)[0];
  }
}

void KneeEquilibrium::AddPatellarTendon(const BodyPoses& b, bool with_stiffness, KneeForces* forces) {
  // Springs from the insert (A) to the patella (B). Its equation sees a slack line
  // with the slope kSlackEquationSlope of its stiffness, so that Newton always knows
  // how far stretching it is; the forces stay tension-only.
  PairWrench pair;
  tendon_tension_ = 0.0;
  Vector3 f_tendon_on_insert = Vector3::Zero();
  double tendon_force = 0.0;  // tension-only sum, for the output
  for (std::size_t k = 0; k < model_.patellar_tendon_lines().size(); ++k) {
    const TissueLine& line = model_.patellar_tendon_lines()[k];
    const TensionSpring& spring = model_.patellar_tendon_springs()[k];
    pair.SetZero();
    const Vector3 x_A = b.X_GI * line.p_A, x_B = b.X_GP * line.p_B;
    const TensionSpring::Evaluation ev = spring.Apply(b.o_I, x_A, b.o_P, x_B, &pair);
    Scatter(kInsertBody, kPatella, pair, with_stiffness, &wrench_, &stiffness_);
    f_tendon_on_insert -= ev.f_B;
    tendon_force += ev.tension;
    if (ev.tension > 0) {
      tendon_tension_ += ev.tension;
      if (with_stiffness) {
        d_tendon_tension_.segment<6>(6 * kInsertBody) += ev.d_tension.head<6>();
        d_tendon_tension_.segment<6>(6 * kPatella) += ev.d_tension.tail<6>();
      }
    } else {
      const double slope = kSlackEquationSlope * spring.stiffness;
      tendon_tension_ += slope * (ev.length - spring.reference_length);
      if (with_stiffness) {
        const Vector3 e = (x_B - x_A) / ev.length;
        d_tendon_tension_.segment<6>(6 * kInsertBody) -= slope * e.transpose() * CalcPointJacobian(x_A, b.o_I);
        d_tendon_tension_.segment<6>(6 * kPatella) += slope * e.transpose() * CalcPointJacobian(x_B, b.o_P);
      }
    }
  }
  if (forces) {
    forces->patellar_tendon_tension = tendon_force;
    forces->f_patellar_tendon_on_insert = f_tendon_on_insert;
  }
}

void KneeEquilibrium::AddQuadriceps(const BodyPoses& b, double quadriceps_tension, bool with_stiffness,
                                    KneeForces* forces) {
  // Equal shares of T_q pulling the patella (B) toward femur-fixed origins (A); the
  // reaction acts on the femur. With the wrap, each line pulls toward its tangent
  // point on the trochlea, and the femur takes the reaction on that line (origin pull
  // plus wrap pressure).
  PairWrench pair;
  const auto& quads = model_.quadriceps_lines();
  const double share = quadriceps_tension / double(quads.size());
  Vector3 f_wrap_on_femur = Vector3::Zero();
  for (std::size_t k = 0; k < quads.size(); ++k) {
    const TissueLine& line = quads[k];
    pair.SetZero();
    const Vector3 x_A = b.X_GF * line.p_A, x_B = b.X_GP * line.p_B;
    Vector3 df_dT, x_reaction = x_A;
    if (const WrapCylinder* wrap_F = model_.quadriceps_wrap(int(k))) {
      WrappedPath path;
      df_dT = ApplyWrappedPullingForce(share, wrap_F->Transformed(b.X_GF), b.o_F, x_A, b.o_P, x_B, with_stiffness,
                                       &pair, &path);
      x_reaction = path.tangent_B;
      if (forces && path.wrapped)
        f_wrap_on_femur += share * ((x_B - path.tangent_B).normalized() - (path.tangent_A - x_A).normalized());
    } else {
      df_dT = ApplyPullingForce(share, b.o_F, x_A, b.o_P, x_B, &pair);
    }
    df_dT /= double(quads.size());
    Scatter(kFemur, kPatella, pair, with_stiffness, &wrench_, &stiffness_);
    if (with_stiffness) {
      dW_dTq_.segment<3>(6 * kPatella) += (x_B - b.o_P).cross(df_dT);
      dW_dTq_.segment<3>(6 * kPatella + 3) += df_dT;
      dW_dTq_.segment<3>(6 * kFemur) -= (x_reaction - b.o_F).cross(df_dT);
      dW_dTq_.segment<3>(6 * kFemur + 3) -= df_dT;
    }
  }
  if (forces) {
    forces->quadriceps_tension = quadriceps_tension;
    forces->f_quadriceps_wrap_on_femur = f_wrap_on_femur;
  }
}

void KneeEquilibrium::AddCollaterals(const BodyPoses& b, bool with_stiffness, KneeForces* forces) {
  // Femur (A) to insert (B); nothing before they are calibrated at the first sample.
  PairWrench pair;
  Vector3 f_collateral[2];
  double tension[2], length[2];
  const TissueLine* ligaments[2] = {&model_.mcl(), &model_.lcl()};
  const double stiffness[2] = {model_.parameters().collaterals.mcl_stiffness,
                               model_.parameters().collaterals.lcl_stiffness};
  const double reference[2] = {state_->mcl_reference_length, state_->lcl_reference_length};
  for (int k = 0; k < 2; ++k) {
    TensionSpring spring{stiffness[k], reference[k]};
    pair.SetZero();
    const auto ev = spring.Apply(b.o_F, b.X_GF * ligaments[k]->p_A, b.o_I, b.X_GI * ligaments[k]->p_B, &pair);
    if (state_->collaterals_calibrated) Scatter(kFemur, kInsertBody, pair, with_stiffness, &wrench_, &stiffness_);
    f_collateral[k] = state_->collaterals_calibrated ? ev.f_B : Vector3::Zero();
    tension[k] = state_->collaterals_calibrated ? ev.tension : 0.0;
    length[k] = ev.length;
  }
  if (forces) {
    forces->mcl_tension = tension[0];
    forces->lcl_tension = tension[1];
    forces->f_mcl_on_insert = f_collateral[0];
    forces->f_lcl_on_insert = f_collateral[1];
    forces->mcl_length = length[0];
    forces->lcl_length = length[1];
  }
}

Eigen::VectorXd KneeEquilibrium::CalcFlowSigns() {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(kSize);
  s(kQuadriceps) = -1.0;
  return s;
}

bool KneeEquilibrium::CalcResidual(const Eigen::VectorXd& u, Eigen::VectorXd* F) {
  // With the stiffness: Newton asks for the Jacobian at the accepted trial point,
  // which is nearly always the last residual's point (see CalcJacobian). At that
  // point again (the solver's check of its answer) the workspace holds.
  if (!IsWorkspaceAt(u)) {
    Evaluate(u, true, nullptr);
    stiffness_u_ = u;
  }
  const Vector3 m_F = wrench_.segment<3>(0);
  const Vector3 a = RotZ(u(kPsi)) * Vector3::UnitY();
  F->resize(kSize);
  (*F)(kPsi) = m_F.z();
  (*F)(kPhi) = a.dot(m_F);
  F->segment<3>(kInsert) = wrench_.segment<3>(6 * kInsertBody + 3);
  F->segment<3>(kPatellaPosition) = wrench_.segment<3>(6 * kPatella + 3);
  F->segment<3>(kPatellaRotation) = wrench_.segment<3>(6 * kPatella);
  (*F)(kQuadriceps) = tendon_tension_ - split_.tendon_tension_target;
  return true;
}

bool KneeEquilibrium::CalcJacobian(const Eigen::VectorXd& u, Eigen::MatrixXd* J) {
  if (!IsWorkspaceAt(u)) {
    Evaluate(u, true, nullptr);
    stiffness_u_ = u;
  }
  // Body displacements per unknown: J_q (18 x 12).
  Eigen::Matrix<double, 18, kSize> J_q = Eigen::Matrix<double, 18, kSize>::Zero();
  const Vector3 z = Vector3::UnitZ();
  const Vector3 a = RotZ(u(kPsi)) * Vector3::UnitY();
  J_q.block<3, 1>(6 * kFemur, kPsi) = z;
  J_q.block<3, 1>(6 * kFemur, kPhi) = a;
  J_q.block<3, 3>(6 * kInsertBody + 3, kInsert).setIdentity();
  J_q.block<3, 3>(6 * kPatella, kPatellaRotation) = LeftJacobianSO3(u.segment<3>(kPatellaRotation));
  J_q.block<3, 3>(6 * kPatella + 3, kPatellaPosition).setIdentity();

  Eigen::Matrix<double, 18, kSize> dW = stiffness_ * J_q;
  dW.col(kQuadriceps) += dW_dTq_;

  J->resize(kSize, kSize);
  const Vector3 m_F = wrench_.segment<3>(0);
  J->row(kPsi) = z.transpose() * dW.middleRows<3>(6 * kFemur);
  J->row(kPhi) = a.transpose() * dW.middleRows<3>(6 * kFemur);
  (*J)(kPhi, kPsi) += z.cross(a).dot(m_F);  // the floating axis turns with psi
  J->middleRows<3>(kInsert) = dW.middleRows<3>(6 * kInsertBody + 3);
  J->middleRows<3>(kPatellaPosition) = dW.middleRows<3>(6 * kPatella + 3);
  J->middleRows<3>(kPatellaRotation) = dW.middleRows<3>(6 * kPatella);
  J->row(kQuadriceps) = d_tendon_tension_ * J_q;
  return true;
}

KneeForces KneeEquilibrium::CalcForces() {
  KneeForces forces;
  Evaluate(GetUnknowns(), false, &forces);
  return forces;
}

}  // namespace kneesim
