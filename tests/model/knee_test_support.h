#pragma once
// Shared set-up of the knee model tests: the built-in implant's size 4, generated once,
// and a loaded, calibrated state near full extension.

#include "kneesim/implant/parametric_implant.h"
#include "kneesim/solvers/quasi_static_cycle.h"

namespace kneesim::test {

inline const ImplantDescription& Size4Implant() {
  static const ImplantDescription implant = GenerateParametricImplant(ParametersForSize(4));
  return implant;
}

/// The solver's start state, turned a little (psi 0.01, phi -0.005 rad), with a
/// quadriceps tension of 300 N and the collaterals calibrated at 70 and 50 mm.
inline KneeState MakeLoadedState(const QuasiStaticCycleSolver& solver) {
  KneeState state = solver.MakeInitialState();
  state.q.flexion = 0.0;
  state.q.psi = 0.01;
  state.q.phi = -0.005;
  state.q.quadriceps_tension = 300;
  state.collaterals_calibrated = true;
  state.mcl_reference_length = 0.07;
  state.lcl_reference_length = 0.05;
  return state;
}

}  // namespace kneesim::test
