#include "kneesim/numerics/pseudo_transient_solver.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "kneesim/common/error.h"

namespace kneesim {
namespace {
constexpr double kRefusedGrowth = 10.0;  // a step may raise |F_s| this much
constexpr double kRefusalCut = 0.25;     // tau after a refused step
constexpr double kMaxTauRatio = 10.0;    // tau changes at most tenfold per step
constexpr double kMinGrowth = 2.0;       // tau growth after a step that lowers |F_s|
}  // namespace

NewtonReport PseudoTransientSolver::Solve(NonlinearSystem& system, Eigen::VectorXd* u,
                                          const NewtonOptions& newton, const Eigen::VectorXd& flow_sign,
                                          const PseudoTransientOptions& options) const {
  const int n = system.size();
  KNEESIM_DEMAND(u->size() == n && flow_sign.size() == n);
  const Eigen::VectorXd us = newton.u_scale.size() == n ? newton.u_scale : Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd fs = newton.f_scale.size() == n ? newton.f_scale : Eigen::VectorXd::Ones(n);

  NewtonReport report;
  report.message = "pseudo-transient continuation: iteration limit reached";
  Eigen::VectorXd F(n), F_trial(n);
  Eigen::MatrixXd J(n, n);
  ++report.residual_evaluations;
  if (!system.CalcResidual(*u, &F) || !F.allFinite()) {
    report.message = "residual not evaluable at the initial guess";
    report.residual_norm = INFINITY;
    return report;
  }
  Eigen::VectorXd F_s = fs.cwiseProduct(F);
  double norm = F_s.norm();
  double tau = options.initial_pseudo_time;
  for (int k = 0; k < options.max_iterations; ++k) {
    if (F_s.cwiseAbs().maxCoeff() <= newton.residual_tolerance) {
      report.converged = true;
      report.message = "converged (pseudo-transient continuation)";
      break;
    }
    if (!system.CalcJacobian(*u, &J) || !J.allFinite()) {
      report.message = "Jacobian evaluation failed";
      break;
    }
    ++report.iterations;
    Eigen::MatrixXd A = fs.asDiagonal() * J * us.cwiseInverse().asDiagonal();
    A.diagonal() -= flow_sign / tau;
    Eigen::VectorXd step_s = -A.partialPivLu().solve(F_s);
    const double longest = step_s.cwiseAbs().maxCoeff();
    if (newton.max_scaled_step > 0 && longest > newton.max_scaled_step)
      step_s *= newton.max_scaled_step / longest;
    const Eigen::VectorXd u_trial = *u + step_s.cwiseQuotient(us);
    ++report.residual_evaluations;
    const bool evaluable = system.CalcResidual(u_trial, &F_trial) && F_trial.allFinite();
    const double trial_norm = evaluable ? fs.cwiseProduct(F_trial).norm() : INFINITY;
    if (!(trial_norm < kRefusedGrowth * norm)) {
      tau *= kRefusalCut;
      continue;
    }
    // A step that lowers the residual at least doubles tau, so that a run of small
    // improvements cannot hold tau (and the step) down near a stall.
    const double ratio = norm / trial_norm;
    tau *= std::clamp(ratio >= 1 ? std::max(ratio, kMinGrowth) : ratio, 1.0 / kMaxTauRatio, kMaxTauRatio);
    *u = u_trial;
    F = F_trial;
    F_s = fs.cwiseProduct(F);
    norm = trial_norm;
  }
  report.residual_norm = F_s.cwiseAbs().maxCoeff();
  report.converged = report.residual_norm <= newton.residual_tolerance;
  return report;
}

}  // namespace kneesim
