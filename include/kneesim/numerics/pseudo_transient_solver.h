#pragma once
// Pseudo-transient continuation (Kelley & Keyes 1998) for F(u) = 0 where Newton's
// line search stalls: in a local minimum of |F| with a near-singular Jacobian, as
// where friction saturates in a weakly held direction.
//
// Each iteration takes one implicit-Euler step of the flow du/dtau = s F(u) (scaled),
//
//   (J_s - diag(s) / tau) du_s = -F_s,
//
// with J_s, F_s, du_s the Jacobian, residual and step in the scaled variables of
// NewtonOptions, and s_i = +1 where u_i moves along F_i at a stable equilibrium (a
// body moves along the net force on it: dF/du is minus a stiffness) or -1 where it
// moves against it. The pseudo time step grows by switched evolution relaxation,
// tau <- tau |F_s|_old / |F_s|_new (at least doubling when the residual falls), so
// the iteration turns into Newton's method as the residual falls; a step that raises
// the residual tenfold is refused and tau cut by four.

#include <Eigen/Core>

#include "kneesim/numerics/newton_solver.h"

namespace kneesim {

struct PseudoTransientOptions {
  double initial_pseudo_time = 1e-3;  ///< tau_0, in the scaled variables
  int max_iterations = 300;
};

class PseudoTransientSolver {
 public:
  /// Solves from *u with the tolerance, scales and largest scaled step of
  /// `newton`; `flow_sign` holds s (size of the system, entries +1 or -1). On return
  /// *u is the last accepted iterate.
  NewtonReport Solve(NonlinearSystem& system, Eigen::VectorXd* u, const NewtonOptions& newton,
                     const Eigen::VectorXd& flow_sign, const PseudoTransientOptions& options = {}) const;
};

}  // namespace kneesim
