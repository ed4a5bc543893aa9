#include "kneesim/solvers/cycle_solver.h"

#include "kneesim/solvers/dynamic_cycle.h"
#include "kneesim/solvers/quasi_static_cycle.h"

namespace kneesim {

std::unique_ptr<CycleSolver> MakeCycleSolver(const KneeModel& model) {
  if (model.parameters().dynamics.enabled) return std::make_unique<DynamicCycleSolver>(model);
  return std::make_unique<QuasiStaticCycleSolver>(model);
}

}  // namespace kneesim
