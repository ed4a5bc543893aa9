#pragma once
// Quasi-static equilibrium of the knee for one sample: the nonlinear system that
// Newton solves.
//
// Unknowns u (12): [psi, phi, p_GI (3), p_GP (3), v (3), T_q], with the patella's
// orientation R_GP = ExpSO3(v) R_GP0 about the orientation R_GP0 at the start of the
// solve, and T_q the total quadriceps tension.
// Equations F (12):
//   [0]    z . m_F        femur moment about C along the axial-rotation axis
//   [1]    a . m_F        ... along the floating (varus-valgus) axis a = Rz(psi) y
//   [2-4]  f_I            insert force balance (contact, tendon, ligaments, F^G, F^r)
//   [5-7]  f_P            patella force balance
//   [8-10] m_P            patella moment balance about its origin
//   [11]   T_PT - T_target  the patellar tendon carries the split's target
// The flexion moment on the femur is reacted by the prescribed flexion; the insert's
// moments by its fixed rotations (they are the tibial moments).

#include <vector>

#include <Eigen/Core>

#include "kneesim/model/knee_model.h"
#include "kneesim/model/knee_state.h"
#include "kneesim/model/load_split.h"
#include "kneesim/numerics/newton_solver.h"

namespace kneesim {

/// Everything the output needs from one evaluation of the forces, frame G.
struct KneeForces {
  /// Tibio-femoral contact force on the femur (F^B convention: compression +z), N.
  Vector3 f_contact_on_femur = Vector3::Zero();
  /// Moment of the tibio-femoral contact forces on the femur about the insert's
  /// origin O (moving with the insert), N m: the tibial moment, F^B convention.
  Vector3 m_contact_on_femur_O = Vector3::Zero();
  /// [medial, lateral]; the nodes are the insert's, so f_on_B_W is the force on the insert.
  std::vector<ContactRegionSummary> tibial_regions;
  /// f_on_B_W is the force on the body that carries the pair's nodes: the patella
  /// under the compliant laws, the femur under the rigid one
  /// (KneeModel::patellofemoral_nodes_on_button).
  ContactRegionSummary patellofemoral;
  double patellar_tendon_tension = 0.0;  ///< N, all lines
  Vector3 f_patellar_tendon_on_insert = Vector3::Zero();  ///< N
  double mcl_tension = 0.0, lcl_tension = 0.0;  ///< N
  Vector3 f_mcl_on_insert = Vector3::Zero(), f_lcl_on_insert = Vector3::Zero();  ///< N
  double mcl_length = 0.0, lcl_length = 0.0;  ///< m
  double quadriceps_tension = 0.0;  ///< N
  /// Force of the wrapped quadriceps lines on the trochlea (tendo-femoral contact),
  /// on the femur, N; zero while the lines run straight.
  Vector3 f_quadriceps_wrap_on_femur = Vector3::Zero();
};

class KneeEquilibrium : public NonlinearSystem {
 public:
  static constexpr int kSize = 12;
  // Indices into u and F.
  static constexpr int kPsi = 0, kPhi = 1, kInsert = 2, kPatellaPosition = 5,
                       kPatellaRotation = 8, kQuadriceps = 11;

  /// Works on `state` (its configuration is the linearisation base and receives the
  /// solution through SetFromUnknowns) for the given split. It answers a point it
  /// evaluated last from that evaluation, so the state's contacts must not change
  /// otherwise while it lives: a commit, a multiplier update or a restore of the
  /// state calls for a new KneeEquilibrium.
  KneeEquilibrium(const KneeModel& model, KneeState* state, const LoadSplit& split);

  int size() const override { return kSize; }
  bool CalcResidual(const Eigen::VectorXd& u, Eigen::VectorXd* F) override;
  bool CalcJacobian(const Eigen::VectorXd& u, Eigen::MatrixXd* J) override;

  /// Replaces the split (the dynamic mode moves it through a sample interval). The
  /// workspace's wrench holds the old split's force: it is spent.
  void SetSplit(const LoadSplit& split) {
    split_ = split;
    stiffness_u_.resize(0);
  }
  const LoadSplit& split() const { return split_; }

  /// Unknowns of the state's current configuration (v = 0).
  Eigen::VectorXd GetUnknowns() const;
  /// Writes u into the state's configuration and makes it the new base (v = 0).
  void SetFromUnknowns(const Eigen::VectorXd& u);
  /// Scales for Newton: 1/typical unknown, and 1/tolerance per equation.
  void CalcScales(Eigen::VectorXd* u_scale, Eigen::VectorXd* f_scale) const;

  /// Forces at the state's configuration (evaluates everything once; the contacts
  /// only if the last evaluation was at other poses).
  KneeForces CalcForces();

  /// Signs s of the stable pseudo-time flow du/dtau = s F for the
  /// PseudoTransientSolver: +1 for the force and moment balances (a body moves along
  /// the net force on it), -1 for the tendon equation (more quadriceps force
  /// stretches the patellar tendon).
  static Eigen::VectorXd CalcFlowSigns();

 private:
  KneeConfiguration ConfigurationOf(const Eigen::VectorXd& u) const;
  // Evaluates all force elements at u; fills wrench_ (18), stiffness_ (18x18),
  // dW_dTq_ (18), tendon derivative row (18) when with_stiffness.
  void Evaluate(const Eigen::VectorXd& u, bool with_stiffness, KneeForces* forces);
  // The bodies' poses at one evaluation, and their origins, G.
  struct BodyPoses {
    RigidTransform X_GF, X_GI, X_GP;
    Vector3 o_F, o_I, o_P;
  };
  // Evaluate's force elements, each adding its wrench (and stiffness) and filling
  // its part of `forces` when given.
  void AddContacts(const BodyPoses& b, bool with_stiffness, KneeForces* forces);
  void AddPatellarTendon(const BodyPoses& b, bool with_stiffness, KneeForces* forces);
  void AddQuadriceps(const BodyPoses& b, double quadriceps_tension, bool with_stiffness, KneeForces* forces);
  void AddCollaterals(const BodyPoses& b, bool with_stiffness, KneeForces* forces);

  const KneeModel& model_;
  KneeState* state_;
  LoadSplit split_;
  Matrix3 R_GP0_;
  // Workspace, sized once.
  Eigen::Matrix<double, 18, 1> wrench_;
  Eigen::Matrix<double, 18, 18> stiffness_;
  Eigen::Matrix<double, 18, 1> dW_dTq_;
  Eigen::Matrix<double, 1, 18> d_tendon_tension_;
  double tendon_tension_ = 0.0;
  Eigen::VectorXd stiffness_u_;  // the point of the last evaluation with stiffness, or empty
  bool IsWorkspaceAt(const Eigen::VectorXd& u) const { return stiffness_u_.size() == u.size() && stiffness_u_ == u; }
  // The poses of the last contact evaluation and its two pair wrenches: the
  // contacts' state holds that evaluation, so at the same poses its wrenches hold.
  bool has_contact_poses_ = false;
  RigidTransform contact_X_GF_, contact_X_GI_, contact_X_GP_;
  Eigen::Matrix<double, 12, 1> tibiofemoral_wrench_, patellofemoral_wrench_;
};

}  // namespace kneesim
