#include "kneesim/numerics/newton_solver.h"

#include <cmath>
#include <limits>

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "kneesim/common/error.h"

namespace kneesim {

struct NewtonSolver::Impl {
  int n = 0;
  SUNContext context = nullptr;
  void* kinsol = nullptr;
  N_Vector u = nullptr, u_scale = nullptr, f_scale = nullptr;
  SUNMatrix J = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  // Per solve:
  NonlinearSystem* system = nullptr;
  Eigen::VectorXd u_work, f_work;
  Eigen::MatrixXd J_work;
  int residual_evaluations = 0;
  int max_residual_evaluations = 0;
  bool budget_exhausted = false;

  static int Residual(N_Vector uu, N_Vector ff, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->u_work = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(uu), self->n);
    // KINSOL's line search can loop on a rough merit function (its beta condition);
    // past this budget the solve stops as failed instead of spinning.
    if (++self->residual_evaluations > self->max_residual_evaluations) {
      self->budget_exhausted = true;
      return -1;  // unrecoverable: KINSOL returns KIN_SYSFUNC_FAIL
    }
    if (!self->system->CalcResidual(self->u_work, &self->f_work)) return 1;  // recoverable
    if (!self->f_work.allFinite()) return 1;
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ff), self->n) = self->f_work;
    return 0;
  }

  static int Jacobian(N_Vector uu, N_Vector, SUNMatrix JJ, void* data, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    self->u_work = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(uu), self->n);
    if (!self->system->CalcJacobian(self->u_work, &self->J_work)) return 1;
    if (!self->J_work.allFinite()) return 1;
    // SUNDIALS dense matrices are column-major, as Eigen's default.
    Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(JJ), self->n, self->n) = self->J_work;
    return 0;
  }

  static void SilenceErrors(int, const char*, const char*, char*, void*) {}
};

NewtonSolver::NewtonSolver(int size) : impl_(std::make_unique<Impl>()) {
  KNEESIM_DEMAND(size > 0);
  Impl& m = *impl_;
  m.n = size;
  KNEESIM_DEMAND(SUNContext_Create(nullptr, &m.context) == 0);
  m.u = N_VNew_Serial(size, m.context);
  m.u_scale = N_VNew_Serial(size, m.context);
  m.f_scale = N_VNew_Serial(size, m.context);
  m.J = SUNDenseMatrix(size, size, m.context);
  m.linear_solver = SUNLinSol_Dense(m.u, m.J, m.context);
  m.kinsol = KINCreate(m.context);
  KNEESIM_DEMAND(m.kinsol != nullptr);
  KNEESIM_DEMAND(KINInit(m.kinsol, &Impl::Residual, m.u) == KIN_SUCCESS);
  KNEESIM_DEMAND(KINSetUserData(m.kinsol, &m) == KIN_SUCCESS);
  KNEESIM_DEMAND(KINSetLinearSolver(m.kinsol, m.linear_solver, m.J) == KIN_SUCCESS);
  KNEESIM_DEMAND(KINSetJacFn(m.kinsol, &Impl::Jacobian) == KIN_SUCCESS);
  KINSetMaxSetupCalls(m.kinsol, 1);  // exact Newton: a fresh Jacobian every iteration
  KINSetErrHandlerFn(m.kinsol, &Impl::SilenceErrors, nullptr);  // failures go to the report
  KINSetPrintLevel(m.kinsol, 0);
  m.u_work.resize(size);
  m.f_work.resize(size);
  m.J_work.resize(size, size);
}

NewtonSolver::~NewtonSolver() {
  Impl& m = *impl_;
  KINFree(&m.kinsol);
  SUNLinSolFree(m.linear_solver);
  SUNMatDestroy(m.J);
  N_VDestroy(m.u);
  N_VDestroy(m.u_scale);
  N_VDestroy(m.f_scale);
  SUNContext_Free(&m.context);
}

namespace {
const char* DescribeKinsolFlag(int flag) {
  switch (flag) {
    case KIN_SUCCESS: return "converged";
    case KIN_INITIAL_GUESS_OK: return "initial guess satisfies the tolerance";
    case KIN_STEP_LT_STPTOL: return "step below the step tolerance";
    case KIN_LINESEARCH_NONCONV: return "line search could not reduce the residual";
    case KIN_MAXITER_REACHED: return "maximum iterations reached";
    case KIN_MXNEWT_5X_EXCEEDED: return "five maximum-length steps in a row (diverging)";
    case KIN_LINESEARCH_BCFAIL: return "line search beta condition failed";
    case KIN_LINSOLV_NO_RECOVERY: return "singular Jacobian";
    case KIN_LSETUP_FAIL: return "Jacobian evaluation failed";
    case KIN_SYSFUNC_FAIL: return "residual evaluation failed";
    case KIN_FIRST_SYSFUNC_ERR: return "residual not evaluable at the initial guess";
    case KIN_REPTD_SYSFUNC_ERR: return "residual repeatedly not evaluable";
    default: return "KINSOL failure";
  }
}
}  // namespace

NewtonReport NewtonSolver::Solve(NonlinearSystem& system, Eigen::VectorXd* u,
                                 const NewtonOptions& options) {
  Impl& m = *impl_;
  KNEESIM_DEMAND(system.size() == m.n && u->size() == m.n);
  m.system = &system;
  m.residual_evaluations = 0;
  m.budget_exhausted = false;
  m.max_residual_evaluations = options.max_residual_evaluations_per_iteration * options.max_iterations;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(m.u), m.n) = *u;
  Eigen::Map<Eigen::VectorXd> us(N_VGetArrayPointer(m.u_scale), m.n);
  Eigen::Map<Eigen::VectorXd> fs(N_VGetArrayPointer(m.f_scale), m.n);
  if (options.u_scale.size() == m.n) us = options.u_scale; else us.setOnes();
  if (options.f_scale.size() == m.n) fs = options.f_scale; else fs.setOnes();
  KINSetFuncNormTol(m.kinsol, options.residual_tolerance);
  KINSetScaledStepTol(m.kinsol, options.step_tolerance);
  KINSetNumMaxIters(m.kinsol, options.max_iterations);
  if (options.max_scaled_step > 0) KINSetMaxNewtonStep(m.kinsol, options.max_scaled_step);

  const int flag =
      KINSol(m.kinsol, m.u, options.line_search ? KIN_LINESEARCH : KIN_NONE, m.u_scale, m.f_scale);

  NewtonReport report;
  report.kinsol_flag = flag;
  report.message = m.budget_exhausted ? "line search exceeded its budget of residual evaluations"
                                      : DescribeKinsolFlag(flag);
  long iterations = 0;
  KINGetNumNonlinSolvIters(m.kinsol, &iterations);
  report.iterations = int(iterations);
  *u = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(m.u), m.n);
  // The residual at the returned iterate, measured here rather than trusted (a
  // system may answer from its evaluation at that very point).
  Eigen::VectorXd F(m.n);
  if (system.CalcResidual(*u, &F) && F.allFinite()) {
    report.residual_norm = (fs.array() * F.array()).abs().maxCoeff();
  } else {
    report.residual_norm = std::numeric_limits<double>::infinity();
  }
  report.residual_evaluations = m.residual_evaluations + 1;
  report.converged = report.residual_norm <= options.residual_tolerance;
  m.system = nullptr;
  return report;
}

}  // namespace kneesim
