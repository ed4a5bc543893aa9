#include "kneesim/workflow/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"
#include "kneesim/output/results_csv_reader.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/workflow/output_folder.h"

namespace kneesim {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// 10 significant digits as results.csv; NaN as "nan" (pandas and numpy read it).
std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

// A column name with the quantity's unit: mean_mm, or mean for a dimensionless one.
std::string Col(const std::string& name, const std::string& unit) { return unit.empty() ? name : name + "_" + unit; }

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// One quantity's curves: curves[configuration][specimen] on the grid, per movement;
// a specimen whose case is not complete is a row of NaN (CalcMeanCurve and
// CalcPairedDifferences then leave it out).
struct QuantityCurves {
  std::vector<CurveMatrix> down, up;
};

// The flexion grid: multiples of the step inside [lo, hi].
std::vector<double> MakeGrid(double lo, double hi, double step) {
  std::vector<double> grid;
  const double eps = 1e-9 * step;
  for (long k = long(std::ceil((lo - eps) / step)); double(k) * step <= hi + eps; ++k) grid.push_back(double(k) * step);
  return grid;
}

// Concatenates the two movements (a summary over the whole cycle), or picks one.
std::vector<double> Movement(const std::vector<double>& down, const std::vector<double>& up,
                             const std::string& movement) {
  if (movement == "down") return down;
  if (movement == "up") return up;
  std::vector<double> both = down;
  both.insert(both.end(), up.begin(), up.end());
  return both;
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string Markdown(double v, int precision = 3) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", precision, v);
  return text;
}

std::string FormatP(double p) {
  if (!std::isfinite(p)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, p < 0.001 ? "%.1e" : "%.3f", p);
  return text;
}

// The state of one study between its steps.
struct StudyWork {
  StudyWork(const StudyRequest& r)
      : request(r),
        study(r.study),
        n_specimens(int(r.study.specimens.size())),
        n_configurations(int(r.study.configurations.size())),
        reference(r.study.reference_index),
        reference_name(r.study.configurations[std::size_t(r.study.reference_index)].name) {}
  const StudyCase& CaseOf(int specimen, int configuration) const {
    return result.cases[std::size_t(specimen * n_configurations + configuration)];
  }

  const StudyRequest& request;
  const StudyDefinition& study;
  const int n_specimens, n_configurations;
  const int reference;          // index of the reference configuration
  const std::string reference_name;
  StudyResult result;
  int not_run = 0;              // cases of other shards not finished yet
  std::vector<double> grid;     // flexion grid, deg
  std::vector<QuantityCurves> curves;  // per quantity
  // summaries[q][c][s]: each specimen's difference summary per movement key.
  std::vector<std::vector<std::vector<std::map<std::string, DifferenceSummary>>>> summaries;
};

// 1. The cases, as one sweep: every core, completed cases skipped, this shard only.
void RunStudyCases(StudyWork& w) {
  const StudyRequest& request = w.request;
  const StudyDefinition& study = w.study;
  StudyResult& result = w.result;
  const int n_configurations = w.n_configurations;
  SweepRequest sweep;
  sweep.base = request.base;
  sweep.cases = MakeStudyCases(study);
  sweep.output_dir = request.output_dir;
  sweep.workers = request.workers;
  sweep.shard_index = request.shard_index;
  sweep.shard_count = request.shard_count;
  sweep.force_output = request.force_output;
  sweep.on_progress = request.on_progress;
  const std::vector<SweepCaseResult> ran = RunSweep(sweep);

  std::vector<SweepCaseResult> all(sweep.cases.size());
  for (const SweepCaseResult& r : ran) all[std::size_t(r.index)] = r;
  for (std::size_t i = 0; i < all.size(); ++i) {
    SweepCaseResult& r = all[i];
    if (r.key.empty()) {  // another shard's case: finished there, or not yet
      r.index = int(i);
      r.sweep_case = sweep.cases[i];
      r.key = CalcSweepCaseKey(request.base, r.sweep_case);
      if (!ReadFinishedSweepCase(request.output_dir / "cases" / r.key, request.base.strict_plausibility, &r)) {
        r.status = "not run";
        ++w.not_run;
      }
    }
    StudyCase c;
    c.specimen = int(i) / n_configurations;
    c.configuration = int(i) % n_configurations;
    c.key = r.key;
    c.status = r.status;
    c.error = r.error;
    result.cases.push_back(c);
  }
  for (const StudyCase& c : result.cases) {
    if (c.status == "complete" || c.status == "not run") continue;
    result.warnings.push_back("specimen " + study.specimens[std::size_t(c.specimen)].name + " in configuration " +
                              study.configurations[std::size_t(c.configuration)].name + " (case " + c.key +
                              ") is " + c.status + " and left out of the statistics: " + c.error);
  }
}

// 2. The curves of every complete case, resampled onto one flexion grid spanning the
// flexion the complete cases cover.
void ResampleStudyCurves(StudyWork& w) {
  const StudyRequest& request = w.request;
  const StudyDefinition& study = w.study;
  StudyResult& result = w.result;
  const int n_specimens = w.n_specimens, n_configurations = w.n_configurations;
  std::map<int, ResultsTable> tables;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  if (w.not_run == 0) {
    for (std::size_t i = 0; i < result.cases.size(); ++i) {
      if (result.cases[i].status != "complete") continue;
      ResultsTable table = ReadResultsCsv(request.output_dir / "cases" / result.cases[i].key / "results.csv");
      const std::size_t f = table.FindColumn("flexion_deg");
      for (const std::vector<double>& row : table.rows) {
        lo = std::min(lo, row[f]);
        hi = std::max(hi, row[f]);
      }
      tables.emplace(int(i), std::move(table));
    }
  }
  w.grid = tables.empty() ? std::vector<double>() : MakeGrid(lo, hi, study.flexion_step_deg);
  const std::vector<double>& grid = w.grid;
  const std::size_t G = grid.size();
  if (w.not_run == 0 && G == 0)
    result.warnings.push_back(tables.empty() ? "no case completed: no statistics"
                                             : "the completed cases cover no flexion grid point: no statistics");
  result.flexion_min_deg = G ? grid.front() : kNaN;
  result.flexion_max_deg = G ? grid.back() : kNaN;

  std::vector<QuantityCurves>& curves = w.curves;
  curves.assign(study.quantities.size(), QuantityCurves{});
  if (G > 0) {
    for (std::size_t q = 0; q < study.quantities.size(); ++q) {
      QuantityCurves& qc = curves[q];
      qc.down.assign(std::size_t(n_configurations), CurveMatrix(std::size_t(n_specimens), std::vector<double>(G, kNaN)));
      qc.up = qc.down;
      for (const auto& [i, table] : tables) {
        const std::size_t f = table.FindColumn("flexion_deg"), v = table.FindColumn(study.quantities[q]);
        std::vector<double> flexion, value;
        for (const std::vector<double>& row : table.rows) {
          flexion.push_back(row[f]);
          value.push_back(row[v]);
        }
        const int s = i / n_configurations, c = i % n_configurations;
        ResampledCycle cycle;
        try {
          cycle = CalcResampledCycle(flexion, value, grid);
        } catch (const InputError& e) {
          // A cycle that is not one descent and one ascent (a load file whose flexion
          // turns back twice): this case is left out, and said so, once.
          if (q == 0)
            result.warnings.push_back("specimen " + study.specimens[std::size_t(s)].name + " in configuration " +
                                      study.configurations[std::size_t(c)].name + " (case " +
                                      result.cases[std::size_t(i)].key +
                                      ") is left out of the statistics: its flexion is not one movement down and "
                                      "one up: " + e.what());
          continue;
        }
        qc.down[std::size_t(c)][std::size_t(s)] = cycle.downward;
        qc.up[std::size_t(c)][std::size_t(s)] = cycle.upward;
      }
    }
  }
}

// 3. The statistics of quantity q, written to statistics/QUANTITY/.
void WriteQuantityStatistics(StudyWork& w, std::size_t q) {
  const StudyRequest& request = w.request;
  const StudyDefinition& study = w.study;
  StudyResult& result = w.result;
  const int n_specimens = w.n_specimens, n_configurations = w.n_configurations;
  const int reference = w.reference;
  const std::string& reference_name = w.reference_name;
  const std::vector<double>& grid = w.grid;
  const std::size_t G = grid.size();
  const fs::path statistics_dir = request.output_dir / "statistics";
  auto& summaries = w.summaries;
  const QuantityCurves& qc = w.curves[q];
  const std::string& quantity = study.quantities[q];
  const std::string unit = NameUnit(quantity);
  fs::create_directories(statistics_dir / quantity);

  std::ostringstream means;
  means << "configuration,movement,flexion_deg,n," << Col("mean", unit) << ","
        << Col("standard_deviation", unit) << "," << Col("ci_low", unit) << "," << Col("ci_high", unit) << "\n";
  for (int c = 0; c < n_configurations; ++c) {
    for (const char* movement : {"down", "up"}) {
      const CurveMatrix& m = std::string(movement) == "down" ? qc.down[std::size_t(c)] : qc.up[std::size_t(c)];
      const MeanCurve mean = CalcMeanCurve(m, study.confidence_level);
      for (std::size_t j = 0; j < G; ++j) {
        const PointStatistics& p = mean.points[j];
        means << CsvField(study.configurations[std::size_t(c)].name) << "," << movement << "," << Num(grid[j])
              << "," << p.n << "," << Num(p.mean) << "," << Num(p.standard_deviation) << "," << Num(p.ci_low)
              << "," << Num(p.ci_high) << "\n";
      }
    }
  }
  WriteFileAtomically(statistics_dir / quantity / "mean_curves.csv", means.str());

  std::ostringstream diffs, specimen_diffs, cycle;
  diffs << "configuration,reference,movement,flexion_deg,n," << Col("mean_difference", unit) << ","
        << Col("standard_deviation", unit) << "," << Col("ci_low", unit) << "," << Col("ci_high", unit)
        << ",excludes_zero\n";
  specimen_diffs << "specimen,configuration,reference,n_points," << Col("mean_difference", unit) << ","
                 << Col("peak_difference", unit) << ",peak_movement,peak_flexion_deg\n";
  cycle << "configuration,reference,n_specimens," << Col("mean_difference", unit) << "," << Col("ci_low", unit)
        << "," << Col("ci_high", unit) << "\n";
  summaries[q].assign(std::size_t(n_configurations), std::vector<std::map<std::string, DifferenceSummary>>(
                                                          std::size_t(n_specimens)));
  for (int c = 0; c < n_configurations; ++c) {
    if (c == reference) continue;
    const std::string& name = study.configurations[std::size_t(c)].name;
    const PairedComparison down = CalcPairedComparison(qc.down[std::size_t(c)], qc.down[std::size_t(reference)],
                                                       study.confidence_level);
    const PairedComparison up =
        CalcPairedComparison(qc.up[std::size_t(c)], qc.up[std::size_t(reference)], study.confidence_level);
    for (const auto* comparison : {&down, &up}) {
      const char* movement = comparison == &down ? "down" : "up";
      for (std::size_t j = 0; j < G; ++j) {
        const PointStatistics& p = comparison->mean_difference.points[j];
        diffs << CsvField(name) << "," << CsvField(reference_name) << "," << movement << "," << Num(grid[j]) << ","
              << p.n << "," << Num(p.mean) << "," << Num(p.standard_deviation) << "," << Num(p.ci_low) << ","
              << Num(p.ci_high) << "," << (comparison->excludes_zero[j] ? 1 : 0) << "\n";
      }
    }
    CurveMatrix cycle_means;
    for (int s = 0; s < n_specimens; ++s) {
      auto& per = summaries[q][std::size_t(c)][std::size_t(s)];
      const std::vector<double>& dd = down.differences[std::size_t(s)];
      const std::vector<double>& du = up.differences[std::size_t(s)];
      for (const char* movement : {"cycle", "down", "up"})
        per[movement] = CalcDifferenceSummary(Movement(dd, du, movement));
      const DifferenceSummary& whole = per["cycle"];
      cycle_means.push_back({whole.mean});
      if (whole.n_points == 0) continue;  // not complete in both: warned above
      const bool peak_down = whole.peak_point < int(G);
      specimen_diffs << CsvField(study.specimens[std::size_t(s)].name) << "," << CsvField(name) << ","
                     << CsvField(reference_name) << "," << whole.n_points << "," << Num(whole.mean) << ","
                     << Num(whole.peak) << "," << (peak_down ? "down" : "up") << ","
                     << Num(grid[std::size_t(peak_down ? whole.peak_point : whole.peak_point - int(G))]) << "\n";
    }
    // The mean over specimens of each one's mean difference over the cycle.
    const PointStatistics p = CalcMeanCurve(cycle_means, study.confidence_level).points[0];
    StudyCycleDifference d{name, quantity, p.n, p.mean, p.ci_low, p.ci_high};
    result.cycle_differences.push_back(d);
    cycle << CsvField(name) << "," << CsvField(reference_name) << "," << p.n << "," << Num(p.mean) << ","
          << Num(p.ci_low) << "," << Num(p.ci_high) << "\n";
  }
  WriteFileAtomically(statistics_dir / quantity / "differences.csv", diffs.str());
  WriteFileAtomically(statistics_dir / quantity / "specimen_differences.csv", specimen_diffs.str());
  WriteFileAtomically(statistics_dir / quantity / "cycle_differences.csv", cycle.str());
}

// 4. The regressions of each specimen's difference summary on a specimen parameter.
void CalcStudyRegressions(StudyWork& w) {
  const StudyDefinition& study = w.study;
  StudyResult& result = w.result;
  const int n_specimens = w.n_specimens;
  const std::string& reference_name = w.reference_name;
  const auto& summaries = w.summaries;
  for (const StudyRegression& regression : study.regressions) {
    StudyRegressionResult r;
    r.regression = regression;
    const std::size_t q = std::size_t(
        std::find(study.quantities.begin(), study.quantities.end(), regression.quantity) - study.quantities.begin());
    const int c = int(std::find_if(study.configurations.begin(), study.configurations.end(),
                                   [&](const StudyConfiguration& x) { return x.name == regression.configuration; }) -
                      study.configurations.begin());
    for (int s = 0; s < n_specimens; ++s) {
      const DifferenceSummary& d = summaries[q][std::size_t(c)][std::size_t(s)].at(regression.movement);
      if (d.n_points == 0) continue;
      std::string value;
      for (const auto& [key, v] : study.specimens[std::size_t(s)].parameters.assignments)
        if (key == regression.parameter) value = v;
      r.specimens.push_back(study.specimens[std::size_t(s)].name);
      r.x.push_back(std::stod(value));  // checked numeric by the parameter's parser
      r.y.push_back(regression.summary == "mean" ? d.mean : d.peak);
    }
    try {
      r.fit = CalcLinearRegression(r.x, r.y, study.confidence_level);
      r.computed = true;
    } catch (const InputError& e) {
      r.error = e.what();
      result.warnings.push_back("regression of the " + regression.summary + " " + regression.quantity +
                                " difference (" + regression.configuration + " - " + reference_name + ") on " +
                                regression.parameter + " not computed: " + r.error);
    }
    result.regressions.push_back(std::move(r));
  }
}

void WriteRegressionTables(const StudyWork& w) {
  const StudyResult& result = w.result;
  const std::string& reference_name = w.reference_name;
  const fs::path statistics_dir = w.request.output_dir / "statistics";
  std::ostringstream reg, points;
  reg << "regression,quantity,configuration,reference,summary,movement,parameter,y_unit,x_unit,n,slope,"
         "slope_standard_error,slope_ci_low,slope_ci_high,slope_t,slope_p_value,intercept,"
         "intercept_standard_error,intercept_ci_low,intercept_ci_high,r_squared,f_statistic,f_p_value,"
         "residual_standard_error,error\n";
  points << "regression,specimen,x,y\n";
  for (std::size_t k = 0; k < result.regressions.size(); ++k) {
    const StudyRegressionResult& r = result.regressions[k];
    const LinearRegression& f = r.fit;
    const std::string x_unit = NameUnit(r.regression.parameter);
    reg << k << "," << r.regression.quantity << "," << CsvField(r.regression.configuration) << ","
        << CsvField(reference_name) << "," << r.regression.summary << "," << r.regression.movement << ","
        << r.regression.parameter << "," << NameUnit(r.regression.quantity) << ","
        << x_unit << ","
        << r.x.size();
    if (r.computed) {
      for (double v : {f.slope, f.slope_standard_error, f.slope_ci_low, f.slope_ci_high, f.slope_t, f.slope_p_value,
                       f.intercept, f.intercept_standard_error, f.intercept_ci_low, f.intercept_ci_high,
                       f.r_squared, f.f_statistic, f.f_p_value, f.residual_standard_error})
        reg << "," << Num(v);
      reg << ",\n";
    } else {
      for (int i = 0; i < 14; ++i) reg << ",nan";
      reg << "," << CsvField(r.error) << "\n";
    }
    for (std::size_t i = 0; i < r.x.size(); ++i)
      points << k << "," << CsvField(r.specimens[i]) << "," << Num(r.x[i]) << "," << Num(r.y[i]) << "\n";
  }
  WriteFileAtomically(statistics_dir / "regressions.csv", reg.str());
  WriteFileAtomically(statistics_dir / "regression_points.csv", points.str());
}

// 5. study.json: the cohort, the configurations, every case's status, the results.
void WriteStudyJson(const StudyWork& w) {
  const StudyRequest& request = w.request;
  const StudyDefinition& study = w.study;
  const StudyResult& result = w.result;
  const std::string& reference_name = w.reference_name;
  const std::vector<double>& grid = w.grid;
  nlohmann::json j;
  j["kneesim_study"] = 1;
  j["name"] = study.name;
  j["description"] = study.description;
  j["source"] = study.source.string();
  j["reference"] = reference_name;
  j["confidence_level"] = study.confidence_level;
  j["flexion_step_deg"] = study.flexion_step_deg;
  j["flexion_grid_deg"] = grid;
  j["quantities"] = study.quantities;
  j["statistics_written"] = result.statistics_written;
  j["specimens"] = nlohmann::json::array();
  for (const StudySpecimen& s : study.specimens) {
    nlohmann::json parameters = nlohmann::json::object();
    for (const auto& [key, value] : s.parameters.assignments) parameters[key] = value;
    j["specimens"].push_back({{"name", s.name}, {"parameters", parameters}});
  }
  j["configurations"] = nlohmann::json::array();
  for (const StudyConfiguration& c : study.configurations) {
    nlohmann::json overrides = nlohmann::json::object();
    for (const auto& [key, value] : c.overrides) overrides[key] = value;
    j["configurations"].push_back({{"name", c.name}, {"reference", c.reference}, {"overrides", overrides}});
  }
  j["cases"] = nlohmann::json::array();
  for (std::size_t i = 0; i < result.cases.size(); ++i) {
    const StudyCase& c = result.cases[i];
    j["cases"].push_back({{"case", i},
                          {"specimen", study.specimens[std::size_t(c.specimen)].name},
                          {"configuration", study.configurations[std::size_t(c.configuration)].name},
                          {"key", c.key},
                          {"status", c.status},
                          {"error", c.error}});
  }
  j["cycle_differences"] = nlohmann::json::array();
  for (const StudyCycleDifference& d : result.cycle_differences)
    j["cycle_differences"].push_back({{"configuration", d.configuration},
                                      {"quantity", d.quantity},
                                      {"n_specimens", d.n},
                                      {"mean", NumberOrNull(d.mean)},
                                      {"ci_low", NumberOrNull(d.ci_low)},
                                      {"ci_high", NumberOrNull(d.ci_high)}});
  j["regressions"] = nlohmann::json::array();
  for (const StudyRegressionResult& r : result.regressions) {
    nlohmann::json e = {{"quantity", r.regression.quantity},     {"configuration", r.regression.configuration},
                        {"summary", r.regression.summary},       {"movement", r.regression.movement},
                        {"parameter", r.regression.parameter},   {"computed", r.computed},
                        {"error", r.error},                      {"specimens", r.specimens},
                        {"x", r.x},                              {"y", r.y}};
    if (r.computed) {
      const LinearRegression& f = r.fit;
      e["n"] = f.n;
      e["slope"] = NumberOrNull(f.slope);
      e["slope_ci"] = {NumberOrNull(f.slope_ci_low), NumberOrNull(f.slope_ci_high)};
      e["slope_p_value"] = NumberOrNull(f.slope_p_value);
      e["intercept"] = NumberOrNull(f.intercept);
      e["intercept_ci"] = {NumberOrNull(f.intercept_ci_low), NumberOrNull(f.intercept_ci_high)};
      e["r_squared"] = NumberOrNull(f.r_squared);
      e["f_statistic"] = NumberOrNull(f.f_statistic);
      e["f_p_value"] = NumberOrNull(f.f_p_value);
    }
    j["regressions"].push_back(e);
  }
  j["warnings"] = result.warnings;
  WriteFileAtomically(request.output_dir / "study.json", j.dump(2) + "\n");
}

// 6. report.md: the tables; the figures section is replaced by the plot script.
void WriteStudyReport(const StudyWork& w) {
  const StudyRequest& request = w.request;
  const StudyDefinition& study = w.study;
  const StudyResult& result = w.result;
  const int n_specimens = w.n_specimens, n_configurations = w.n_configurations;
  const std::string& reference_name = w.reference_name;
  const std::vector<double>& grid = w.grid;
  const std::size_t G = grid.size();
  std::ostringstream md;
  md << "# Study: " << study.name << "\n\n";
  if (!study.description.empty()) md << study.description << "\n\n";
  md << "Study file: `" << study.source.string() << "`. " << n_specimens << " specimens x " << n_configurations
     << " configurations = " << result.cases.size() << " cases on " << request.base.activity << " ("
     << request.base.implant.name << "). Reference: **" << reference_name << "**. Confidence level "
     << study.confidence_level << "; flexion grid step " << study.flexion_step_deg << " deg";
  if (G) md << ", " << Markdown(grid.front(), 1) << " ... " << Markdown(grid.back(), 1) << " deg";
  md << ".\n\n## Cohort\n\n| specimen |";
  const std::vector<std::string> keys = study.CohortKeys();
  for (const std::string& k : keys) md << " `" << k << "` |";
  for (const StudyConfiguration& c : study.configurations) md << " " << c.name << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < keys.size() + study.configurations.size(); ++k) md << "---|";
  md << "\n";
  for (int s = 0; s < n_specimens; ++s) {
    md << "| " << study.specimens[std::size_t(s)].name << " |";
    for (const std::string& k : keys) {
      std::string value;
      for (const auto& [key, v] : study.specimens[std::size_t(s)].parameters.assignments)
        if (key == k) value = v;
      md << " " << value << " |";
    }
    for (int c = 0; c < n_configurations; ++c) md << " " << w.CaseOf(s, c).status << " |";
    md << "\n";
  }
  md << "\n## Configurations\n\n| configuration | overrides |\n|---|---|\n";
  for (const StudyConfiguration& c : study.configurations) {
    md << "| " << c.name << (c.reference ? " (reference)" : "") << " |";
    for (const auto& [key, value] : c.overrides) md << " `" << key << "=" << value << "`";
    md << " |\n";
  }
  md << "\n## Mean differences over the cycle\n\nEach specimen's difference to " << reference_name
     << " averaged over the flexion grid, both movements; then the mean over the specimens with its "
     << study.confidence_level * 100 << " % confidence interval (t distribution). Curves: "
     << "`statistics/QUANTITY/differences.csv`.\n\n| configuration | quantity | n | mean | CI low | CI high |\n"
     << "|---|---|---|---|---|---|\n";
  for (const StudyCycleDifference& d : result.cycle_differences)
    md << "| " << d.configuration << " | `" << d.quantity << "` | " << d.n << " | " << Markdown(d.mean) << " | "
       << Markdown(d.ci_low) << " | " << Markdown(d.ci_high) << " |\n";
  if (!result.regressions.empty()) {
    md << "\n## Regressions\n\n| summary | configuration | on | n | slope | slope CI | intercept | R^2 | p (F) |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const StudyRegressionResult& r : result.regressions) {
      md << "| " << r.regression.summary << " `" << r.regression.quantity << "` difference (" << r.regression.movement
         << ") | " << r.regression.configuration << " | `" << r.regression.parameter << "` | " << r.x.size() << " | ";
      if (r.computed)
        md << Markdown(r.fit.slope, 4) << " | " << Markdown(r.fit.slope_ci_low, 4) << " ... "
           << Markdown(r.fit.slope_ci_high, 4) << " | " << Markdown(r.fit.intercept) << " | "
           << Markdown(r.fit.r_squared) << " | " << FormatP(r.fit.f_p_value) << " |\n";
      else
        md << "not computed | | | | |\n";
    }
  }
  if (!result.warnings.empty()) {
    md << "\n## Warnings\n\n";
    for (const std::string& warning : result.warnings) md << "- " << warning << "\n";
  }
  md << "\n## Figures\n\nNot drawn: `kneesim study` draws them with Python and matplotlib "
        "(plot/kneesim_study_plot.py) after the statistics.\n";
  WriteFileAtomically(request.output_dir / "report.md", md.str());
}

}  // namespace

std::vector<SweepCase> MakeStudyCases(const StudyDefinition& study) {
  std::vector<SweepCase> cases;
  for (const StudySpecimen& specimen : study.specimens) {
    for (const StudyConfiguration& configuration : study.configurations) {
      SweepCase c = specimen.parameters;
      for (const auto& o : configuration.overrides) c.assignments.push_back(o);
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

StudyResult RunStudy(const StudyRequest& request) {
  KNEESIM_DEMAND(!request.study.specimens.empty() && request.study.configurations.size() >= 2);
  StudyWork w(request);
  RunStudyCases(w);
  ResampleStudyCurves(w);
  if (!w.grid.empty()) {
    w.summaries.resize(w.study.quantities.size());
    for (std::size_t q = 0; q < w.study.quantities.size(); ++q) WriteQuantityStatistics(w, q);
    CalcStudyRegressions(w);
    WriteRegressionTables(w);
    w.result.statistics_written = true;
  } else if (w.not_run > 0) {
    w.result.warnings.push_back(std::to_string(w.not_run) + " of " + std::to_string(w.result.cases.size()) +
                                " cases have not run yet (other shards): no statistics; run the study again "
                                "without --shard once every shard is done (it skips the completed cases)");
  }
  WriteStudyJson(w);
  WriteStudyReport(w);
  return w.result;
}

}  // namespace kneesim
