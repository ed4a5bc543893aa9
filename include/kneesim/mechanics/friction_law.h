#pragma once
// Regularised Coulomb friction on the slip between consecutive configurations.
//
//   f_t = -mu * N * u_t / sqrt(|u_t|^2 + eps^2)
//
// u_t: tangential slip of a contact node relative to the opposing surface since the
// last converged configuration (m); N: normal force of the node (N, >= 0); mu:
// Coulomb coefficient (0.05 for CoCr on UHMWPE, Sauer et al. 2021); eps: slip
// regularisation (m). For |u_t| << eps the node sticks elastically with tangential
// stiffness mu N / eps; for |u_t| >> eps it slides with |f_t| -> mu N. The smooth form
// keeps Newton's tangent continuous (regularised stick region).
//
// Memory: the slip is measured from an anchor that moves with the committed
// configurations. At a commit a node keeps up to `retained_slip_ratio` * eps of its
// tangential slip (RetainSlip), so a stuck node carries its traction into the next
// sample instead of starting again from zero (without that, a sustained tangential
// load would be re-built by a fresh slip of order eps every sample: creep), and a
// sliding node keeps sliding at mu N c / sqrt(1 + c^2) (0.95 mu N for c = 3) until
// the motion reverses by about 2 c eps.

#include <Eigen/Core>

#include "kneesim/math/frames.h"

namespace kneesim {

struct FrictionLaw {
  double coefficient = 0.05;  ///< mu, dimensionless, >= 0
  double regularisation_slip = 1e-5;  ///< eps, m, > 0
  double retained_slip_ratio = 3.0;   ///< c, dimensionless, >= 0 (0: no memory)

  /// Friction force on the node and its derivatives.
  struct Result {
    Vector3 force = Vector3::Zero();       ///< f_t, N
    Matrix3 d_force_d_slip = Matrix3::Zero();  ///< df_t/du_t, N/m
    Vector3 d_force_d_normal = Vector3::Zero();  ///< df_t/dN, dimensionless
  };

  /// `slip_t`: tangential slip u_t (m); `normal_force`: N (N).
  Result Calc(const Vector3& slip_t, double normal_force) const;

  /// The part of the tangential slip `slip_t` (m) a committed node keeps: slip_t
  /// itself up to the length c eps, else its direction at that length.
  Vector3 RetainSlip(const Vector3& slip_t) const;
};

}  // namespace kneesim
