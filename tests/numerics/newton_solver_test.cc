// Newton's method on KINSOL and pseudo-transient continuation
// (include/kneesim/numerics/): roots of systems with known solutions, quadratic
// convergence near a simple root, a failure reported rather than thrown, and the
// continuation reaching a stable equilibrium from far away.

#include "kneesim/numerics/newton_solver.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "kneesim/numerics/pseudo_transient_solver.h"

namespace kneesim {
namespace {

// x^2 + y^2 = 4 and x = y: the root (sqrt 2, sqrt 2) from the positive quadrant.
class CircleAndLine : public NonlinearSystem {
 public:
  int size() const override { return 2; }
  bool CalcResidual(const Eigen::VectorXd& u, Eigen::VectorXd* F) override {
    ++evaluations;
    (*F)(0) = u(0) * u(0) + u(1) * u(1) - 4.0;
    (*F)(1) = u(0) - u(1);
    return true;
  }
  bool CalcJacobian(const Eigen::VectorXd& u, Eigen::MatrixXd* J) override {
    *J << 2 * u(0), 2 * u(1), 1.0, -1.0;
    return true;
  }
  int evaluations = 0;
};

// x^2 + 1 = 0: no real root.
class NoRoot : public NonlinearSystem {
 public:
  int size() const override { return 1; }
  bool CalcResidual(const Eigen::VectorXd& u, Eigen::VectorXd* F) override {
    (*F)(0) = u(0) * u(0) + 1.0;
    return true;
  }
  bool CalcJacobian(const Eigen::VectorXd& u, Eigen::MatrixXd* J) override {
    (*J)(0, 0) = 2 * u(0);
    return true;
  }
};

// A stiffening spring against a load, as the solvers see a body: F is the net force,
// F(u) = 3 - u - u^3 (dF/du = -(1 + 3 u^2) < 0, a stable equilibrium).
class StiffeningSpring : public NonlinearSystem {
 public:
  int size() const override { return 1; }
  bool CalcResidual(const Eigen::VectorXd& u, Eigen::VectorXd* F) override {
    (*F)(0) = 3.0 - u(0) - u(0) * u(0) * u(0);
    return true;
  }
  bool CalcJacobian(const Eigen::VectorXd& u, Eigen::MatrixXd* J) override {
    (*J)(0, 0) = -1.0 - 3.0 * u(0) * u(0);
    return true;
  }
};

TEST_CASE("NewtonSolver: finds the root of a two-equation system to the tolerance") {
  CircleAndLine system;
  NewtonSolver solver(2);
  Eigen::VectorXd u(2);
  u << 3.0, 0.5;
  NewtonOptions options;
  options.residual_tolerance = 1e-12;
  const NewtonReport report = solver.Solve(system, &u, options);
  REQUIRE(report.converged);
  CHECK(u(0) == Approx(std::sqrt(2.0)).epsilon(1e-10));
  CHECK(u(1) == Approx(std::sqrt(2.0)).epsilon(1e-10));
  CHECK(report.residual_norm <= 1e-12);
  // Quadratic convergence: from an O(1) error, 1e-12 takes a handful of steps.
  CHECK(report.iterations <= 8);
  CHECK(report.residual_evaluations == system.evaluations);
}

TEST_CASE("NewtonSolver: a system without a root is reported as not converged") {
  NoRoot system;
  NewtonSolver solver(1);
  Eigen::VectorXd u(1);
  u << 1.0;
  NewtonOptions options;
  options.max_iterations = 30;
  NewtonReport report;
  REQUIRE_NOTHROW(report = solver.Solve(system, &u, options));
  CHECK_FALSE(report.converged);
  CHECK_FALSE(report.message.empty());
  CHECK(report.residual_norm >= 1.0);  // x^2 + 1 >= 1 everywhere
}

TEST_CASE("PseudoTransientSolver: reaches a stable equilibrium from far on either side") {
  const double root = 1.2134116627622296;  // the real root of u^3 + u - 3
  for (const double start : {-20.0, 20.0}) {
    StiffeningSpring system;
    Eigen::VectorXd u(1);
    u << start;
    NewtonOptions newton;
    newton.residual_tolerance = 1e-10;
    const NewtonReport report = PseudoTransientSolver().Solve(system, &u, newton, Eigen::VectorXd::Ones(1));
    REQUIRE(report.converged);
    CHECK(u(0) == Approx(root).epsilon(1e-9));
    CHECK(report.residual_norm <= 1e-10);
  }
}

}  // namespace
}  // namespace kneesim
