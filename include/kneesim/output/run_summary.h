#pragma once
// The peaks of a run, with the flexion angle and the movement direction at which
// each occurs, and summary.json.
//
// Movement direction: samples up to the deepest flexion are "down" (flexing), the
// rest "up" (extending). A peak is the value of largest magnitude, with its sign.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kneesim/solvers/sample_result.h"

namespace kneesim {

struct Peak {
  double value = 0.0;    ///< in the unit the summary names (see RunSummary)
  double flexion = 0.0;  ///< rad
  int sample = -1;
  std::string direction;  ///< "down" or "up"
};

/// Peaks of a run; units as named.
struct RunSummary {
  int samples = 0;
  int deepest_sample = -1;
  Peak pf_force_N;
  Peak total_tibial_force_N;    ///< medial + lateral
  double medial_share_at_peak_total = 0.0;  ///< medial / (medial + lateral) at that sample
  Peak femoral_ap_mm;
  Peak tibial_rotation_deg;
  Peak patella_flexion_deg, patella_spin_deg, patella_tilt_deg, patella_shift_mm;  ///< whole cycle
  /// During the downward movement only (the published sweep's figures).
  Peak down_patella_flexion_deg, down_patella_spin_deg, down_patella_tilt_deg, down_patella_shift_mm;
  /// Contact pressures and the polyethylene's permanent set (elastoplastic law):
  /// the largest node pressure on the insert (either compartment) and on the
  /// button, and the largest permanent set of each, over the cycle.
  Peak tibial_peak_pressure_MPa, pf_peak_pressure_MPa;
  Peak insert_permanent_set_mm, button_permanent_set_mm;
  double max_mismatch_N = 0.0;
  double mean_mismatch_N = 0.0;
  double peak_load_N = 0.0;  ///< max |F^B| over the cycle, the scale of the mismatch
  int clamped_tendon_samples = 0;
  double mean_newton_iterations = 0.0;
  /// Against the measured moments M^B, when the load series has them: per axis
  /// (x, y, z) the RMSE (N m) and Pearson's correlation of the simulated moments.
  bool has_measured_moments = false;
  Vector3 moment_rmse_Nm = Vector3::Zero();
  Vector3 moment_correlation = Vector3::Zero();
};

RunSummary CalcRunSummary(const std::vector<SampleResult>& results);

/// Medial and lateral tibial contact force of a sample (N): the magnitudes of the
/// compartments' total forces, as results.csv's medial_force_N and lateral_force_N.
double CalcMedialForce(const SampleResult& result);
double CalcLateralForce(const SampleResult& result);

nlohmann::json ToJson(const Peak& peak);
nlohmann::json ToJson(const RunSummary& summary);

}  // namespace kneesim
