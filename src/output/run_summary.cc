#include "kneesim/output/run_summary.h"

#include <cmath>
#include <fstream>
#include <functional>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"

namespace kneesim {
namespace {

// The sample of largest |value(r)| among results[first, last).
Peak FindPeak(const std::vector<SampleResult>& results, int deepest, int first, int last,
              const std::function<double(const SampleResult&)>& value) {
  Peak peak;
  double best = -1.0;
  for (int i = first; i < last; ++i) {
    const double v = value(results[i]);
    if (std::abs(v) > best) {
      best = std::abs(v);
      peak.value = v;
      peak.flexion = results[i].flexion;
      peak.sample = results[i].sample;
      peak.direction = i <= deepest ? "down" : "up";
    }
  }
  return peak;
}

}  // namespace

double CalcMedialForce(const SampleResult& result) { return result.forces.tibial_regions[0].f_on_B_W.norm(); }
double CalcLateralForce(const SampleResult& result) { return result.forces.tibial_regions[1].f_on_B_W.norm(); }

RunSummary CalcRunSummary(const std::vector<SampleResult>& results) {
  RunSummary s;
  s.samples = int(results.size());
  if (results.empty()) return s;
  const int n = s.samples;
  int deepest = 0;
  for (int i = 1; i < n; ++i)
    if (results[i].flexion > results[deepest].flexion) deepest = i;
  s.deepest_sample = results[deepest].sample;
  const double mm = 1.0 / units::kMillimetre, deg = 1.0 / units::kDegree;
  auto all = [&](auto f) { return FindPeak(results, deepest, 0, n, f); };
  auto down = [&](auto f) { return FindPeak(results, deepest, 0, deepest + 1, f); };

  s.pf_force_N = all([](const SampleResult& r) { return r.forces.patellofemoral.f_on_B_W.norm(); });
  s.total_tibial_force_N = all([](const SampleResult& r) { return CalcMedialForce(r) + CalcLateralForce(r); });
  {
    const SampleResult* at = nullptr;
    for (const SampleResult& r : results)
      if (r.sample == s.total_tibial_force_N.sample) at = &r;
    const double total = CalcMedialForce(*at) + CalcLateralForce(*at);
    s.medial_share_at_peak_total = total > 0 ? CalcMedialForce(*at) / total : 0.0;
  }
  s.femoral_ap_mm = all([&](const SampleResult& r) { return r.kinematics.femoral_ap * mm; });
  s.tibial_rotation_deg = all([&](const SampleResult& r) { return -r.kinematics.femoral_rotation * deg; });
  auto flexion = [&](const SampleResult& r) { return r.kinematics.patella_flexion * deg; };
  auto spin = [&](const SampleResult& r) { return r.kinematics.patella_spin * deg; };
  auto tilt = [&](const SampleResult& r) { return r.kinematics.patella_tilt * deg; };
  auto shift = [&](const SampleResult& r) { return r.kinematics.patella_shift * mm; };
  s.patella_flexion_deg = all(flexion);
  s.patella_spin_deg = all(spin);
  s.patella_tilt_deg = all(tilt);
  s.patella_shift_mm = all(shift);
  s.down_patella_flexion_deg = down(flexion);
  s.down_patella_spin_deg = down(spin);
  s.down_patella_tilt_deg = down(tilt);
  s.down_patella_shift_mm = down(shift);
  const double MPa = 1.0 / units::kMegapascal;
  auto tibial = [](const SampleResult& r, auto field) {
    return std::max(r.forces.tibial_regions[0].*field, r.forces.tibial_regions[1].*field);
  };
  s.tibial_peak_pressure_MPa = all([&](const SampleResult& r) { return tibial(r, &ContactRegionSummary::peak_pressure) * MPa; });
  s.pf_peak_pressure_MPa = all([&](const SampleResult& r) { return r.forces.patellofemoral.peak_pressure * MPa; });
  s.insert_permanent_set_mm =
      all([&](const SampleResult& r) { return tibial(r, &ContactRegionSummary::max_permanent_set) * mm; });
  s.button_permanent_set_mm = all([&](const SampleResult& r) { return r.forces.patellofemoral.max_permanent_set * mm; });
  double mismatch_sum = 0, iterations = 0;
  for (const SampleResult& r : results) {
    s.max_mismatch_N = std::max(s.max_mismatch_N, r.CalcMismatch());
    mismatch_sum += r.CalcMismatch();
    s.peak_load_N = std::max(s.peak_load_N, r.f_B.norm());
    iterations += r.diagnostics.newton_iterations;
    if (r.split.tendon_clamped) ++s.clamped_tendon_samples;
  }
  s.mean_mismatch_N = mismatch_sum / n;
  s.mean_newton_iterations = iterations / n;
  s.has_measured_moments = results.front().has_measured_moments;
  if (s.has_measured_moments) {
    for (int axis = 0; axis < 3; ++axis) {
      double sum_sim = 0, sum_ref = 0, sq_err = 0;
      for (const SampleResult& r : results) {
        sum_sim += r.forces.m_contact_on_femur_O(axis);
        sum_ref += r.m_B(axis);
        sq_err += std::pow(r.forces.m_contact_on_femur_O(axis) - r.m_B(axis), 2);
      }
      const double mean_sim = sum_sim / n, mean_ref = sum_ref / n;
      double cov = 0, var_sim = 0, var_ref = 0;
      for (const SampleResult& r : results) {
        const double a = r.forces.m_contact_on_femur_O(axis) - mean_sim, b = r.m_B(axis) - mean_ref;
        cov += a * b;
        var_sim += a * a;
        var_ref += b * b;
      }
      s.moment_rmse_Nm(axis) = std::sqrt(sq_err / n);
      s.moment_correlation(axis) = var_sim > 0 && var_ref > 0 ? cov / std::sqrt(var_sim * var_ref) : 0.0;
    }
  }
  return s;
}

nlohmann::json ToJson(const Peak& peak) {
  return {{"value", peak.value}, {"flexion_deg", peak.flexion / units::kDegree},
          {"sample", peak.sample}, {"direction", peak.direction}};
}

nlohmann::json ToJson(const RunSummary& s) {
  nlohmann::json j;
  j["samples_solved"] = s.samples;
  j["deepest_sample"] = s.deepest_sample;
  j["peaks"] = {
      {"pf_force_N", ToJson(s.pf_force_N)},
      {"pf_force_BW", s.pf_force_N.value / units::kReferenceBodyWeight},
      {"total_tibial_force_N", ToJson(s.total_tibial_force_N)},
      {"medial_share_at_peak_total_force", s.medial_share_at_peak_total},
      {"femoral_ap_mm", ToJson(s.femoral_ap_mm)},
      {"tibial_rotation_deg", ToJson(s.tibial_rotation_deg)},
      {"patella_flexion_deg", ToJson(s.patella_flexion_deg)},
      {"patella_spin_deg", ToJson(s.patella_spin_deg)},
      {"patella_tilt_deg", ToJson(s.patella_tilt_deg)},
      {"patella_shift_mm", ToJson(s.patella_shift_mm)},
      {"down_patella_flexion_deg", ToJson(s.down_patella_flexion_deg)},
      {"down_patella_spin_deg", ToJson(s.down_patella_spin_deg)},
      {"down_patella_tilt_deg", ToJson(s.down_patella_tilt_deg)},
      {"down_patella_shift_mm", ToJson(s.down_patella_shift_mm)},
      {"tibial_peak_pressure_MPa", ToJson(s.tibial_peak_pressure_MPa)},
      {"pf_peak_pressure_MPa", ToJson(s.pf_peak_pressure_MPa)},
      {"insert_permanent_set_mm", ToJson(s.insert_permanent_set_mm)},
      {"button_permanent_set_mm", ToJson(s.button_permanent_set_mm)}};
  j["mismatch"] = {{"max_N", s.max_mismatch_N}, {"mean_N", s.mean_mismatch_N}, {"peak_load_N", s.peak_load_N}};
  j["clamped_tendon_samples"] = s.clamped_tendon_samples;
  j["mean_newton_iterations"] = s.mean_newton_iterations;
  if (s.has_measured_moments) {
    const char* axes[3] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
      j["measured_moments"][std::string("M_") + axes[axis]] = {
          {"rmse_Nm", s.moment_rmse_Nm(axis)}, {"correlation", s.moment_correlation(axis)}};
    }
  }
  return j;
}

}  // namespace kneesim
