#include "kneesim/solvers/quasi_static_cycle.h"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/math/rotation.h"
#include "kneesim/numerics/pseudo_transient_solver.h"

namespace kneesim {
namespace {

constexpr double kMaxScaledNewtonStep = 5.0;
// Largest flexion step of the approach to a flexed first sample (ApproachFirstSample).
constexpr double kApproachStep = 1.0 * units::kDegree;
// Seating searches (SeatBodies): +-2 mm in 40 bisections (2 nm).
constexpr double kSeatingRange = 2e-3;
constexpr int kSeatingSteps = 40;

// Intrinsic x-y-z Cardan angles of R = Rx(a) Ry(b) Rz(c) (docs/model.md section 8, s = +1).
Vector3 CalcIntrinsicXyz(const RotationMatrix& R) {
  return Vector3(std::atan2(-R(1, 2), R(2, 2)), std::asin(std::clamp(R(0, 2), -1.0, 1.0)),
                 std::atan2(-R(0, 1), R(0, 0)));
}

// PredictConfiguration extrapolates at most this multiple of the last flexion step.
constexpr double kMaxPredictorRatio = 2.0;

}  // namespace

KneeConfiguration PredictConfiguration(const KneeConfiguration& before, const KneeConfiguration& last,
                                       double flexion) {
  KneeConfiguration q = last;
  q.flexion = flexion;
  const double last_step = last.flexion - before.flexion;
  if (std::abs(last_step) < 1e-9) return q;  // rad: standing still, no step to scale by
  const double r = (flexion - last.flexion) / last_step;
  if (!(r > 0 && r <= kMaxPredictorRatio)) return q;
  q.phi += r * (last.phi - before.phi);
  q.psi += r * (last.psi - before.psi);
  q.p_GI += r * (last.p_GI - before.p_GI);
  q.quadriceps_tension += r * (last.quadriceps_tension - before.quadriceps_tension);
  const Vector3 rotation = LogSO3(last.X_GP.linear() * before.X_GP.linear().transpose());
  q.X_GP.linear() = ExpSO3(r * rotation) * last.X_GP.linear();
  q.X_GP.translation() += r * (last.X_GP.translation() - before.X_GP.translation());
  return q;
}

SampleKinematics CalcSampleKinematics(const KneeModel& model, const KneeState& state) {
  const KneeConfiguration& q = state.q;
  SampleKinematics k;
  k.femoral_ap = q.p_GI.y();
  k.femoral_rotation = q.psi;
  k.varus_valgus = q.phi;
  k.R_GF = KneeModel::CalcFemurRotation(q.flexion, q.phi, q.psi);
  k.R_FP = k.R_GF.transpose() * q.X_GP.linear();
  k.p_FP = k.R_GF.transpose() * (q.X_GP.translation() - model.p_GC());
  // Patellar anatomical frame: parallel to F at the first sample.
  const RotationMatrix R_rel = k.R_FP * state.R_FP_reference.transpose();
  const Vector3 angles = CalcIntrinsicXyz(R_rel);
  k.patella_flexion = angles.x();
  k.patella_spin = angles.y();
  k.patella_tilt = angles.z();
  k.patella_shift = (k.p_FP - state.p_FP_reference).x();
  // Lowest point of each condyle in T (the insert frame): its AP position.
  const auto lowest = model.femur_vertex_scan().Find(MakeRigidTransform(k.R_GF, model.p_GC() - q.p_GI));
  const double ap[2] = {lowest[0].y, lowest[1].y};
  k.medial_lowest_point_ap = ap[0];
  k.lateral_lowest_point_ap = ap[1];
  return k;
}

SampleResult MakeSampleResult(int index, const LoadSample& load, bool has_moments) {
  SampleResult result;
  result.sample = index;
  result.time = load.time;
  result.flexion = load.flexion;
  result.f_B = load.f_B_T;
  result.m_B = load.m_B_T;
  result.has_measured_moments = has_moments;
  return result;
}

void CommitSolvedSample(const KneeModel& model, const KneeForces& forces, const KneeConfiguration& q_last,
                        KneeState* state) {
  // Friction slip is measured from here on; the split lags by one sample.
  model.tibiofemoral_contact().CommitConfiguration(&state->tibiofemoral);
  model.patellofemoral_contact().CommitConfiguration(&state->patellofemoral);
  state->f_collaterals_on_insert = forces.f_mcl_on_insert + forces.f_lcl_on_insert;
  if (forces.f_patellar_tendon_on_insert.norm() > 0)
    state->pt_direction = forces.f_patellar_tendon_on_insert.normalized();
  if (!state->kinematic_reference_set) {
    const RotationMatrix R_GF = KneeModel::CalcFemurRotation(state->q.flexion, state->q.phi, state->q.psi);
    state->R_FP_reference = R_GF.transpose() * state->q.X_GP.linear();
    state->p_FP_reference = R_GF.transpose() * (state->q.X_GP.translation() - model.p_GC());
    state->kinematic_reference_set = true;
  }
  state->q_before = q_last;
  ++state->solved_samples;
}

QuasiStaticCycleSolver::QuasiStaticCycleSolver(const KneeModel& model)
    : model_(model), newton_(std::make_unique<NewtonSolver>(KneeEquilibrium::kSize)) {}

KneeState QuasiStaticCycleSolver::MakeInitialState() const {
  KneeState state;
  const double seating = model_.parameters().solver.initial_seating;
  // Newton needs contact stiffness from its first iterate: start with the insert
  // raised into the femur and the patella pushed back onto the trochlea by `seating`.
  state.q.p_GI = Vector3(0, 0, seating);
  // The patellar tendon is unstrained at the reference pose; Newton needs it taut
  // (a slack tendon gives its equation no gradient), so the patella also starts
  // lifted along the tendon by the stretch that carries the minimum tension.
  const auto& pt = model_.patellar_tendon_lines();
  Vector3 pt_direction = Vector3::Zero();
  for (const TissueLine& line : pt) pt_direction += model_.X_GP_reference() * line.p_B - line.p_A;
  pt_direction.normalize();
  const double stretch = model_.parameters().patellar_tendon.minimum_tension /
                         model_.parameters().patellar_tendon.stiffness;
  state.q.X_GP = model_.X_GP_reference();
  state.q.X_GP.translation() += Vector3(0, -0.1 * seating, 0) + (stretch + 0.1 * seating) * pt_direction;
  state.q.quadriceps_tension = model_.parameters().patellar_tendon.minimum_tension;
  state.tibiofemoral = model_.tibiofemoral_contact().MakeState();
  state.patellofemoral = model_.patellofemoral_contact().MakeState();
  // Evaluate once to place the nodes, then commit that as the friction reference.
  const RigidTransform X_GF = MakeRigidTransform(Matrix3::Identity(), model_.p_GC());
  PairWrench scratch;
  model_.tibiofemoral_contact().Evaluate(X_GF, MakeRigidTransform(Matrix3::Identity(), state.q.p_GI),
                                         &state.tibiofemoral, &scratch, false);
  model_.tibiofemoral_contact().CommitConfiguration(&state.tibiofemoral);
  const auto [X_GA_pf, X_GB_pf] = model_.CalcPatellofemoralPoses(X_GF, state.q.X_GP);
  model_.patellofemoral_contact().Evaluate(X_GA_pf, X_GB_pf, &state.patellofemoral, &scratch, false);
  model_.patellofemoral_contact().CommitConfiguration(&state.patellofemoral);
  return state;
}

void QuasiStaticCycleSolver::CalibrateCollaterals(const LoadSample& load, KneeState* state) const {
  // First sample (docs/model.md section 4): the collaterals carry F^B_z - F^G (F^P = 0), shared
  // medial_share / (1 - medial_share), along their lines in full extension; their
  // pretensions define the reference lengths.
  const KneeParameters& p = model_.parameters();
  const RigidTransform X_GF =
      MakeRigidTransform(KneeModel::CalcFemurRotation(load.flexion, 0, 0), model_.p_GC());
  const double axial = std::max(0.0, load.f_B_T.z() - GroundReactionOf(load, p.split.ground_reaction));
  const TissueLine* lines[2] = {&model_.mcl(), &model_.lcl()};
  const double shares[2] = {p.collaterals.medial_share, 1 - p.collaterals.medial_share};
  const double stiffness[2] = {p.collaterals.mcl_stiffness, p.collaterals.lcl_stiffness};
  double reference[2];
  Vector3 f_total = Vector3::Zero();
  for (int k = 0; k < 2; ++k) {
    const Vector3 d = X_GF * lines[k]->p_A - lines[k]->p_B;  // insert at rest: p_GI = 0
    const double length = d.norm();
    const Vector3 e = d / length;  // pull on the insert, toward the femur
    if (!(e.z() > 0.1)) {
      std::ostringstream s;
      s << "collateral ligament " << (k == 0 ? "MCL" : "LCL")
        << " is not roughly proximo-distal in full extension (unit direction " << e.transpose()
        << "): check the implant's landmarks";
      throw InputError(model_.implant().source, "landmarks", s.str());
    }
    const double tension = shares[k] * axial / e.z();
    reference[k] = TensionSpring::CalcReferenceLength(stiffness[k], length, tension);
    f_total += tension * e;
  }
  state->mcl_reference_length = reference[0];
  state->lcl_reference_length = reference[1];
  state->collaterals_calibrated = true;
  state->f_collaterals_on_insert = f_total;
  // The tendon's first line of action: from the tuberosity to the distal pole.
  Vector3 direction = Vector3::Zero();
  for (const TissueLine& line : model_.patellar_tendon_lines())
    direction += state->q.X_GP * line.p_B - (state->q.p_GI + line.p_A);
  state->pt_direction = direction.normalized();
}

namespace {
// Bisection for the root of a function increasing in x on [lo, hi]; returns the
// end nearer the root if there is no sign change.
double Bisect(const std::function<double(double)>& f, double lo, double hi, int steps) {
  if (f(lo) > 0) return lo;
  if (f(hi) < 0) return hi;
  for (int i = 0; i < steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

void QuasiStaticCycleSolver::SeatBodies(const LoadSplit& split, KneeState* state) const {
  // Newton converges from near the solution; from the reference pose the contacts
  // are off by the overlap that carries the loads. Seat the insert (along z) until
  // the tibio-femoral contact carries F^B_z, then the patella (along the tendons'
  // resultant) until the patello-femoral contact carries the tendons' pull. Both are
  // monotonic one-dimensional searches.
  const RigidTransform X_GF =
      MakeRigidTransform(KneeModel::CalcFemurRotation(state->q.flexion, state->q.phi, state->q.psi), model_.p_GC());
  PairWrench pair;
  const double target_z = split.f_B.z();
  const Vector3 p_GI0 = state->q.p_GI;
  auto tibial_excess = [&](double dz) {
    pair.SetZero();
    model_.tibiofemoral_contact().Evaluate(X_GF, MakeRigidTransform(Matrix3::Identity(), p_GI0 + Vector3(0, 0, dz)),
                                           &state->tibiofemoral, &pair, false);
    return pair.force_on_A().z() - target_z;  // z force on the femur
  };
  state->q.p_GI = p_GI0 + Vector3(0, 0, Bisect(tibial_excess, -kSeatingRange, kSeatingRange, kSeatingSteps));

  // The tendons' pull on the patella at the target tension.
  const RigidTransform X_GP0 = state->q.X_GP;
  Vector3 pull = Vector3::Zero();
  const double T = split.tendon_tension_target;
  const auto& quads = model_.quadriceps_lines();
  for (std::size_t k = 0; k < quads.size(); ++k)
    pull += T / quads.size() * (model_.CalcQuadricepsPath(int(k), X_GF, X_GP0).tangent_B - X_GP0 * quads[k].p_B).normalized();
  for (const TissueLine& line : model_.patellar_tendon_lines())
    pull += T / model_.patellar_tendon_lines().size() *
            ((state->q.p_GI + line.p_A) - X_GP0 * line.p_B).normalized();
  if (pull.norm() > 0) {
    const Vector3 direction = pull.normalized();
    auto patellar_excess = [&](double s) {
      pair.SetZero();
      RigidTransform X_GP = X_GP0;
      X_GP.translation() += s * direction;
      const auto [X_GA_pf, X_GB_pf] = model_.CalcPatellofemoralPoses(X_GF, X_GP);
      model_.patellofemoral_contact().Evaluate(X_GA_pf, X_GB_pf, &state->patellofemoral, &pair, false);
      const Vector3 f_on_patella =
          model_.patellofemoral_nodes_on_button() ? pair.force_on_B() : pair.force_on_A();
      return -f_on_patella.dot(direction) - pull.norm();  // contact on the patella resists the pull
    };
    state->q.X_GP.translation() +=
        Bisect(patellar_excess, -kSeatingRange, kSeatingRange, kSeatingSteps) * direction;
  }
  state->q.quadriceps_tension = T;
}

SampleResult QuasiStaticCycleSolver::SolveSample(int index, const LoadSample& load, bool has_moments,
                                                 KneeState* state) const {
  const auto start = std::chrono::steady_clock::now();
  const KneeParameters& p = model_.parameters();
  const KneeConfiguration q_last = state->q;
  if (state->solved_samples >= 2) state->q = PredictConfiguration(state->q_before, q_last, load.flexion);
  state->q.flexion = load.flexion;
  if (!state->collaterals_calibrated) CalibrateCollaterals(load, state);

  SampleResult result = MakeSampleResult(index, load, has_moments);

  LoadSplit split = CalcLoadSplit(load.f_B_T, state->f_collaterals_on_insert, state->pt_direction,
                                  GroundReactionOf(load, p.split.ground_reaction), p.patellar_tendon.minimum_tension);
  if (state->solved_samples == 0) SeatBodies(split, state);
  const bool augmented = p.contact.law.kind == ContactLawKind::kAugmentedLagrangian;
  NewtonOptions options;
  options.residual_tolerance = 1.0;  // the scales are 1 / tolerance
  options.max_iterations = p.solver.max_iterations;
  // Steps longer than this (scaled: 5 mm, 50 mrad, 500 N) overshoot into deep
  // penetrations, whose evaluation is slow and whose contact forces mislead.
  options.max_scaled_step = kMaxScaledNewtonStep;
  SolverDiagnostics& diag = result.diagnostics;
  KneeForces forces;

  for (int split_pass = 0;; ++split_pass) {
    for (int update = 0;; ++update) {
      KneeEquilibrium equilibrium(model_, state, split);
      const Eigen::VectorXd u0 = equilibrium.GetUnknowns();
      Eigen::VectorXd u = u0;
      equilibrium.CalcScales(&options.u_scale, &options.f_scale);
      const auto solve_start = std::chrono::steady_clock::now();
      NewtonReport report = newton_->Solve(equilibrium, &u, options);
      diag.newton_iterations += report.iterations;
      if (diagnostic_sink_) {
        char line[512];
        std::snprintf(line, sizeof line, "sample %d update %d: conv=%d it=%d evals=%d res=%g %s (%.3f s)", index,
                      update, report.converged, report.iterations, report.residual_evaluations, report.residual_norm,
                      report.message.c_str(),
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count());
        diagnostic_sink_(line);
      }
      std::string tried = "Newton with line search from the previous sample";
      if (!report.converged) {
        // Newton's line search stalls where friction saturates in a weakly held
        // direction; pseudo-transient continuation from the same start follows the
        // bodies' relaxation instead and ends in Newton's method.
        u = u0;
        PseudoTransientOptions continuation;
        continuation.max_iterations = p.solver.continuation_iterations;
        report = PseudoTransientSolver().Solve(equilibrium, &u, options, KneeEquilibrium::CalcFlowSigns(),
                                               continuation);
        diag.newton_iterations += report.iterations;
        tried += "; then pseudo-transient continuation from the same start";
      }
      diag.residual = report.residual_norm;
      if (!report.converged) {
        // Name the worst equation and its value in its own unit.
        static const char* const kEquationNames[KneeEquilibrium::kSize] = {
            "femur axial moment (N m)", "femur varus-valgus moment (N m)", "insert force x (N)",
            "insert force y (N)", "insert force z (N)", "patella force x (N)", "patella force y (N)",
            "patella force z (N)", "patella moment x (N m)", "patella moment y (N m)",
            "patella moment z (N m)", "patellar tendon tension - target (N)"};
        Eigen::VectorXd F;
        equilibrium.CalcResidual(u, &F);
        int worst = 0;
        (options.f_scale.array() * F.array()).abs().maxCoeff(&worst);
        std::ostringstream s;
        s << "sample " << index << " (time " << load.time << " s, flexion "
          << load.flexion / units::kDegree << " deg) did not converge: " << report.message
          << "; worst equation: " << kEquationNames[worst] << " = " << F(worst)
          << " after " << report.iterations << " Newton iterations, scaled residual "
          << report.residual_norm << " (tolerance 1), multiplier update " << update
          << ", split pass " << split_pass << "; tried: " << tried;
        throw NumericalError(s.str());
      }
      equilibrium.SetFromUnknowns(u);
      forces = equilibrium.CalcForces();
      diag.max_penetration =
          std::max(model_.tibiofemoral_contact().CalcMaxPenetration(state->tibiofemoral),
                   model_.patellofemoral_contact().CalcMaxPenetration(state->patellofemoral));
      if (diagnostic_sink_ && augmented) {
        char line[256];
        std::snprintf(line, sizeof line, "sample %d update %d: penetration tf %.5f pf %.5f mm, penalty scale %g %g", index, update,
                      model_.tibiofemoral_contact().CalcMaxPenetration(state->tibiofemoral) / units::kMillimetre,
                      model_.patellofemoral_contact().CalcMaxPenetration(state->patellofemoral) / units::kMillimetre,
                      state->tibiofemoral.history.penalty_scale, state->patellofemoral.history.penalty_scale);
        diagnostic_sink_(line);
      }
      if (!augmented || diag.max_penetration <= p.contact.law.penetration_tolerance) break;
      if (update >= p.contact.max_multiplier_updates) {
        std::ostringstream s;
        s << "sample " << index << " (flexion " << load.flexion / units::kDegree
          << " deg): penetration " << diag.max_penetration / units::kMillimetre
          << " mm still above the tolerance after " << update << " multiplier updates";
        throw NumericalError(s.str());
      }
      model_.tibiofemoral_contact().UpdateMultipliers(&state->tibiofemoral);
      model_.patellofemoral_contact().UpdateMultipliers(&state->patellofemoral);
      ++diag.multiplier_updates;
    }
    // Optional within-sample iteration of the split on the sample's own kinematics.
    const double mismatch = (forces.f_contact_on_femur - load.f_B_T).norm();
    if (split_pass >= p.split.iterations || mismatch <= p.split.mismatch_tolerance) break;
    ++diag.split_iterations;
    const Vector3 direction = forces.f_patellar_tendon_on_insert.norm() > 0
                                  ? Vector3(forces.f_patellar_tendon_on_insert.normalized())
                                  : state->pt_direction;
    split = CalcLoadSplit(load.f_B_T, forces.f_mcl_on_insert + forces.f_lcl_on_insert, direction,
                          GroundReactionOf(load, p.split.ground_reaction), p.patellar_tendon.minimum_tension);
  }

  CommitSolvedSample(model_, forces, q_last, state);

  result.split = split;
  result.forces = forces;
  result.q = state->q;
  result.kinematics = CalcSampleKinematics(model_, *state);
  diag.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void QuasiStaticCycleSolver::ApproachFirstSample(const LoadSample& first, KneeState* state) const {
  // The model's reference is full extension (collateral calibration, patellar
  // angles, seating). A cycle that starts flexed (stand up starts seated) is
  // approached from there in steps of at most kApproachStep under the first
  // sample's force, as the knee would be brought to its start pose; the steps are
  // solved like samples but not reported.
  const int steps = int(std::ceil(std::abs(first.flexion) / kApproachStep));
  if (steps <= 1) return;
  for (int k = 0; k < steps; ++k) {
    LoadSample step = first;
    step.flexion = first.flexion * double(k) / double(steps);
    try {
      SolveSample(0, step, false, state);
    } catch (const NumericalError& e) {
      std::ostringstream s;
      s << "approach from full extension to the first sample's flexion " << first.flexion / units::kDegree
        << " deg, step " << k << " of " << steps << " (" << step.flexion / units::kDegree << " deg): " << e.what();
      throw NumericalError(s.str());
    }
  }
}

void QuasiStaticCycleSolver::SolveCycle(const LoadSeries& loads, KneeState* state,
                                        const std::function<void(const SampleResult&)>& on_sample,
                                        int first, int last) const {
  if (last < 0) last = int(loads.samples.size());
  if (state->solved_samples == 0 && first < last) ApproachFirstSample(loads.samples[first], state);
  for (int i = first; i < last; ++i) {
    if (i == 0) {
      on_sample(SolveSample(i, loads.samples[i], loads.has_moments, state));
      continue;
    }
    on_sample(SolveSampleWithCutbacks(i, loads.samples[i - 1], loads.samples[i], loads.has_moments, state));
  }
}

SampleResult QuasiStaticCycleSolver::SolveSampleWithCutbacks(int index, const LoadSample& previous,
                                                             const LoadSample& load, bool has_moments,
                                                             KneeState* state) const {
  // A sample the solver cannot reach from the previous one is approached in 2, 4, 8
  // substeps (flexion, time and forces interpolated linearly; friction committed at
  // each), as a finer load series would be: where the femur revolves about C off the
  // posterior condyles' centre, each 0.3 deg of deep flexion moves the contact by tens
  // of micrometres, kilonewtons on the polyethylene.
  return SolveWithCutbacks(previous, load, {2, 4, 8}, state,
                           [&](const LoadSample&, const LoadSample& to, bool last, const KneeStateSnapshot*) {
                             return SolveSample(index, to, last && has_moments, state);
                           });
}

}  // namespace kneesim
