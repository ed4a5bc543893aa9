#pragma once
// What the workflow asks of a cycle solver, quasi-static or dynamic: a start state,
// and the samples of a load series solved in order, each handed on as soon as it is
// solved.

#include <functional>
#include <initializer_list>
#include <memory>
#include <string>

#include "kneesim/loads/load_series.h"
#include "kneesim/model/knee_model.h"
#include "kneesim/model/knee_state.h"
#include "kneesim/model/knee_state_snapshot.h"
#include "kneesim/solvers/sample_result.h"

namespace kneesim {

class CycleSolver {
 public:
  virtual ~CycleSolver() = default;

  /// The state at the reference pose, ready for the first sample.
  virtual KneeState MakeInitialState() const = 0;

  /// Solves the samples [first, last) of `loads` (last < 0: to the end) from `state`
  /// and hands each result to `on_sample`. Throws NumericalError naming the sample
  /// that failed; `state` is then that of the last solved sample.
  virtual void SolveCycle(const LoadSeries& loads, KneeState* state,
                          const std::function<void(const SampleResult&)>& on_sample, int first = 0,
                          int last = -1) const = 0;

  /// Receives one line per nonlinear solve or integration (iterations, residual, time)
  /// when set, for a user chasing a slow or failing sample (`kneesim run` prints them
  /// with KNEESIM_DEBUG=1).
  virtual void set_diagnostic_sink(std::function<void(const std::string&)> sink) {
    diagnostic_sink_ = std::move(sink);
  }

 protected:
  std::function<void(const std::string&)> diagnostic_sink_;
};

/// Solves one sample step from `previous` to `load` by `solve_step(from, to, last,
/// start)` (`last`: the step ends at `load`; `start`: a snapshot of the state the step
/// starts from, which the step may restore from, or null), and where that throws
/// NumericalError, again in
/// each of `substep_counts` interpolated substeps from the state before it, as a finer
/// load series would be (friction and the split's lags committed at each substep).
/// The result is the last substep's, with diagnostics.substeps set. If every
/// substepping fails, `state` is restored and the first failure is thrown, naming the
/// substeps tried.
SampleResult SolveWithCutbacks(const LoadSample& previous, const LoadSample& load,
                               std::initializer_list<int> substep_counts, KneeState* state,
                               const std::function<SampleResult(const LoadSample& from, const LoadSample& to,
                                                                bool last, const KneeStateSnapshot* start)>& solve_step);

/// The solver the model's parameters ask for (dynamics.mode): QuasiStaticCycleSolver
/// or DynamicCycleSolver. Throws InputError for a combination the dynamic mode does not
/// support.
std::unique_ptr<CycleSolver> MakeCycleSolver(const KneeModel& model);

}  // namespace kneesim
