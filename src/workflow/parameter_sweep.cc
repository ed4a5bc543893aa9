#include "kneesim/workflow/parameter_sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "kneesim/common/atomic_file.h"
#include "kneesim/common/error.h"
#include "kneesim/common/hash.h"
#include "kneesim/common/input_file.h"
#include "kneesim/config/configuration.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/workflow/output_folder.h"

namespace kneesim {
namespace {

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

double ParseNumber(const std::string& text, const std::string& source, const std::string& whole) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value))
    throw InputError(source, whole, "'" + text + "' is not a number");
  return value;
}

// The key of "KEY=..." checked against the registry; the rest in *value.
std::string SplitAssignment(const std::string& text, const std::string& source, std::string* value) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(source, text, "expected KEY=VALUES, e.g. patellar_tendon.stiffness_N_per_mm=300,500,1000");
  const std::string key = text.substr(0, eq);
  if (FindParameter(key) == nullptr) throw InputError(source, text, "unknown parameter '" + key + "' (kneesim parameters lists them)");
  *value = text.substr(eq + 1);
  return key;
}

// Shortest text that reads back to the same double.
std::string FormatValue(double value) {
  std::ostringstream s;
  s << std::setprecision(15) << value;
  return s.str();
}

// SplitMix64 (Steele et al. 2014): a specified generator, the same everywhere.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double Uniform() { return double(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// Fills status, error, wall time and summary from a case's finished summary.json;
// false if there is none (never run, or killed before the end), or if it stopped on a
// plausibility warning (--strict) and this sweep is not strict (it goes on from its
// checkpoint). In a strict sweep a case that completed with plausibility warnings
// (run before without --strict) is "implausible", with the first warning as its error.
bool ReadFinishedCase(const std::filesystem::path& summary_path, bool strict, SweepCaseResult* r) {
  if (!std::filesystem::is_regular_file(summary_path)) return false;
  std::ifstream in(summary_path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("results") || !j.contains("wall_time_s")) return false;
  const bool implausible = j.value("implausible", false);
  if (implausible && !strict) return false;
  r->summary = j;
  r->status = j.value("complete", false) ? "complete" : implausible ? "implausible" : "incomplete";
  r->error = j.value("error", std::string());
  const nlohmann::json warnings = j.value("plausibility", nlohmann::json::array());
  if (strict && r->status == "complete" && warnings.is_array() && !warnings.empty() && warnings[0].is_object()) {
    r->status = "implausible";
    r->error = "plausibility warning (--strict; the case completed without it): sample " +
               std::to_string(warnings[0].value("sample", 0)) + ": check " + warnings[0].value("check", "") + ": " +
               warnings[0].value("message", "");
  }
  r->wall_time_s = j.value("wall_time_s", 0.0);
  return true;
}

}  // namespace

SweepAxis ParseSweepAxis(const std::string& text, const std::string& source) {
  SweepAxis axis;
  std::string values;
  axis.key = SplitAssignment(text, source, &values);
  const std::vector<std::string> range = Split(values, ':');
  if (range.size() == 3) {
    const double start = ParseNumber(range[0], source, text), step = ParseNumber(range[1], source, text),
                 stop = ParseNumber(range[2], source, text);
    if (step == 0 || (stop - start) / step < 0)
      throw InputError(source, text, "the step must be non-zero and go from start towards stop");
    const long count = long(std::floor((stop - start) / step + 1e-9)) + 1;
    if (count > 100000) throw InputError(source, text, "more than 100000 values");
    for (long k = 0; k < count; ++k) axis.values.push_back(FormatValue(start + double(k) * step));
  } else if (range.size() == 1) {
    for (const std::string& v : Split(values, ',')) {
      if (v.empty()) throw InputError(source, text, "empty value in the list");
      axis.values.push_back(v);
    }
  } else {
    throw InputError(source, text, "expected a list v1,v2,... or a range start:step:stop");
  }
  if (axis.values.empty()) throw InputError(source, text, "no values");
  return axis;
}

std::vector<SweepCase> MakeGridCases(const std::vector<SweepAxis>& axes) {
  std::vector<SweepCase> cases(1);
  for (const SweepAxis& axis : axes) {
    std::vector<SweepCase> next;
    for (const SweepCase& c : cases) {
      for (const std::string& v : axis.values) {
        SweepCase n = c;
        n.assignments.emplace_back(axis.key, v);
        next.push_back(std::move(n));
      }
    }
    cases = std::move(next);
  }
  return cases;
}

SweepDistribution ParseSweepDistribution(const std::string& text, const std::string& source) {
  SweepDistribution d;
  std::string spec;
  d.key = SplitAssignment(text, source, &spec);
  const std::vector<std::string> p = Split(spec, ':');
  if (p.size() == 3 && p[0] == "uniform") {
    d.a = d.low = ParseNumber(p[1], source, text);
    d.b = d.high = ParseNumber(p[2], source, text);
  } else if (p.size() == 5 && p[0] == "normal") {
    d.normal = true;
    d.a = ParseNumber(p[1], source, text);
    d.b = ParseNumber(p[2], source, text);
    d.low = ParseNumber(p[3], source, text);
    d.high = ParseNumber(p[4], source, text);
    if (!(d.b > 0)) throw InputError(source, text, "the standard deviation must be > 0");
  } else {
    throw InputError(source, text, "expected KEY=uniform:LOW:HIGH or KEY=normal:MEAN:SD:LOW:HIGH");
  }
  if (!(d.low < d.high)) throw InputError(source, text, "LOW must be below HIGH");
  return d;
}

std::vector<SweepCase> MakeRandomCases(const std::vector<SweepDistribution>& distributions, int count,
                                       std::uint64_t seed) {
  SplitMix64 random{seed};
  std::vector<SweepCase> cases(std::max(0, count));
  for (SweepCase& c : cases) {
    for (const SweepDistribution& d : distributions) {
      double value = 0.0;
      if (!d.normal) {
        value = d.low + (d.high - d.low) * random.Uniform();
      } else {
        do {  // Box-Muller, redrawn until inside the bounds
          const double u1 = 1.0 - random.Uniform(), u2 = random.Uniform();
          value = d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
        } while (value < d.low || value > d.high);
      }
      c.assignments.emplace_back(d.key, FormatValue(value));
    }
  }
  return cases;
}

std::vector<SweepCase> ReadSweepCases(const std::filesystem::path& path, const std::string& name_column,
                                      std::vector<std::string>* names) {
  CheckInputFile(path, kMaxCaseTableBytes, "case table");
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot open the case table");
  std::string line;
  std::vector<std::string> keys;
  std::vector<SweepCase> cases;
  int line_number = 0;
  int name_index = -1;  // the column of case names, if any
  if (names) names->clear();
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = Split(line, ',');
    const std::string where = "line " + std::to_string(line_number);
    if (keys.empty()) {
      for (const std::string& key : cells) {
        if (!name_column.empty() && key == name_column && name_index < 0) {
          name_index = int(keys.size());
          keys.push_back(key);
          continue;
        }
        std::string ignored;
        SplitAssignment(key + "=", path.string() + ": " + where, &ignored);
        keys.push_back(key);
      }
      continue;
    }
    if (cells.size() != keys.size())
      throw InputError(path.string(), where,
                       std::to_string(cells.size()) + " cells, the header has " + std::to_string(keys.size()));
    SweepCase c;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (cells[k].empty())
        throw InputError(path.string(), where + ", column " + std::to_string(k + 1) + " (" + keys[k] + ")",
                         "empty cell");
      if (int(k) == name_index) continue;
      c.assignments.emplace_back(keys[k], cells[k]);
    }
    if (names) names->push_back(name_index >= 0 ? cells[std::size_t(name_index)] : std::string());
    cases.push_back(std::move(c));
  }
  if (keys.empty()) throw InputError(path.string(), "", "no header line of parameter keys");
  if (cases.empty()) throw InputError(path.string(), "", "no cases below the header");
  return cases;
}

bool ReadFinishedSweepCase(const std::filesystem::path& case_folder, bool strict, SweepCaseResult* result) {
  return ReadFinishedCase(case_folder / "summary.json", strict, result);
}

std::string CalcSweepCaseKey(const RunRequest& base, const SweepCase& sweep_case) {
  RunRequest run = base;
  for (const auto& [key, value] : sweep_case.assignments)
    ApplyOverride(key + "=" + value, "sweep case", &run.parameters);
  return CalcRunKey(run);
}

std::vector<SweepCaseResult> RunSweep(const SweepRequest& request) {
  KNEESIM_DEMAND(request.shard_count >= 1 && request.shard_index >= 0 && request.shard_index < request.shard_count);
  std::vector<SweepCaseResult> results;
  for (std::size_t i = 0; i < request.cases.size(); ++i) {
    if (int(i % request.shard_count) != request.shard_index) continue;
    SweepCaseResult r;
    r.index = int(i);
    r.sweep_case = request.cases[i];
    r.key = CalcSweepCaseKey(request.base, r.sweep_case);  // also checks every assignment
    results.push_back(std::move(r));
  }
  ClaimSweepFolder(request.output_dir, request.force_output);
  std::filesystem::create_directories(request.output_dir / "cases");

  const int workers = request.workers > 0 ? request.workers : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex progress_mutex;
  const auto start = std::chrono::steady_clock::now();
  auto work = [&] {
    for (std::size_t k = next++; k < results.size(); k = next++) {
      SweepCaseResult& r = results[k];
      const std::filesystem::path folder = request.output_dir / "cases" / r.key;
      // A case done before (complete, or failed on a sample) has a finished summary:
      // reuse it. Otherwise run it; either way the row comes from that summary.
      if (!ReadFinishedCase(folder / "summary.json", request.base.strict_plausibility, &r)) {
        RunRequest run = request.base;
        run.output_dir = folder;
        run.on_progress = nullptr;
        // A case killed partway goes on from its checkpoint.
        run.resume = std::filesystem::is_regular_file(folder / "checkpoint.bin");
        try {
          for (const auto& [key, value] : r.sweep_case.assignments)
            ApplyOverride(key + "=" + value, "sweep case " + std::to_string(r.index), &run.parameters);
          RunSimulation(run);
          if (!ReadFinishedCase(folder / "summary.json", request.base.strict_plausibility, &r))
            throw InputError((folder / "summary.json").string(), "", "the run left no finished summary");
        } catch (const std::exception& e) {
          r.status = "error";
          r.error = e.what();
        }
      }
      const int done = ++finished;
      if (request.on_progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        request.on_progress(done, int(results.size()),
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < std::min<int>(workers, int(results.size())); ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();

  std::vector<std::string> keys;
  for (const SweepCaseResult& r : results)
    for (const auto& [key, value] : r.sweep_case.assignments)
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  WriteSweepSummary(request.output_dir / "summary.csv", keys, results);
  return results;
}

namespace {

// Peaks of summary.json, in the columns the issue names first; each has its value
// and the flexion it occurs at.
const std::pair<const char*, const char*> kSummaryPeaks[] = {
    {"peak_patella_flexion_deg", "down_patella_flexion_deg"}, {"peak_patella_spin_deg", "down_patella_spin_deg"},
    {"peak_patella_tilt_deg", "down_patella_tilt_deg"},       {"peak_patella_shift_mm", "down_patella_shift_mm"},
    {"peak_pf_force_N", "pf_force_N"},                        {"peak_femoral_ap_mm", "femoral_ap_mm"},
    {"peak_tibial_rotation_deg", "tibial_rotation_deg"},      {"peak_total_tibial_force_N", "total_tibial_force_N"}};
// Peaks with their value only, after the medial share: contact pressures and the
// permanent set (elastoplastic law).
const std::pair<const char*, const char*> kSummaryContactPeaks[] = {
    {"peak_tibial_pressure_MPa", "tibial_peak_pressure_MPa"},
    {"peak_pf_pressure_MPa", "pf_peak_pressure_MPa"},
    {"peak_insert_permanent_set_mm", "insert_permanent_set_mm"},
    {"peak_button_permanent_set_mm", "button_permanent_set_mm"}};
const char* const kMomentAxes[] = {"x", "y", "z"};

}  // namespace

std::vector<std::string> ListSweepSummaryOutputs() {
  std::vector<std::string> columns;
  for (const auto& [column, name] : kSummaryPeaks) {
    columns.push_back(column);
    columns.push_back(std::string(column) + "_at_flexion_deg");
  }
  columns.push_back("medial_share_at_peak_total_force");
  for (const auto& [column, name] : kSummaryContactPeaks) columns.push_back(column);
  columns.push_back("max_mismatch_N");
  columns.push_back("mean_newton_iterations");
  for (const char* axis : kMomentAxes) columns.push_back(std::string("moment_rmse_") + axis + "_Nm");
  return columns;
}

void WriteSweepSummary(const std::filesystem::path& path, const std::vector<std::string>& keys,
                       const std::vector<SweepCaseResult>& results) {
  std::ostringstream out;
  out << "case,key";
  for (const std::string& key : keys) out << "," << key;
  out << ",status,wall_time_s";
  for (const std::string& column : ListSweepSummaryOutputs()) out << "," << column;
  out << ",samples_solved,error\n";
  out << std::setprecision(10);
  for (const SweepCaseResult& r : results) {
    out << r.index << "," << r.key;
    for (const std::string& key : keys) {
      std::string value;
      for (const auto& [k, v] : r.sweep_case.assignments)
        if (k == key) value = v;
      out << "," << CsvField(value);
    }
    out << "," << r.status << "," << r.wall_time_s;
    const bool have = r.summary.is_object() && r.summary.contains("results");
    const nlohmann::json results_json = have ? r.summary["results"] : nlohmann::json::object();
    const nlohmann::json peaks = results_json.value("peaks", nlohmann::json::object());
    for (const auto& [column, name] : kSummaryPeaks) {
      if (peaks.contains(name) && peaks[name].is_object())
        out << "," << peaks[name].value("value", 0.0) << "," << peaks[name].value("flexion_deg", 0.0);
      else
        out << ",,";
    }
    if (peaks.contains("medial_share_at_peak_total_force"))
      out << "," << peaks["medial_share_at_peak_total_force"].get<double>();
    else
      out << ",";
    for (const auto& [column, name] : kSummaryContactPeaks) {
      if (peaks.contains(name) && peaks[name].is_object())
        out << "," << peaks[name].value("value", 0.0);
      else
        out << ",";
    }
    const nlohmann::json mismatch = results_json.value("mismatch", nlohmann::json::object());
    if (mismatch.contains("max_N")) out << "," << mismatch["max_N"].get<double>(); else out << ",";
    if (results_json.contains("mean_newton_iterations"))
      out << "," << results_json["mean_newton_iterations"].get<double>();
    else
      out << ",";
    // Empty unless the load series carried measured moments.
    const nlohmann::json moments = results_json.value("measured_moments", nlohmann::json::object());
    for (const char* axis : kMomentAxes) {
      const std::string name = std::string("M_") + axis;
      if (moments.contains(name)) out << "," << moments[name].value("rmse_Nm", 0.0); else out << ",";
    }
    out << "," << results_json.value("samples_solved", 0) << "," << CsvField(r.error) << "\n";
  }
  WriteFileAtomically(path, out.str());
}

int MergeSweepSummaries(const std::vector<std::filesystem::path>& shard_dirs,
                        const std::filesystem::path& output_dir, bool force_output) {
  std::string header;
  std::map<long, std::string> rows;
  for (const std::filesystem::path& dir : shard_dirs) {
    const std::filesystem::path path = dir / "summary.csv";
    CheckInputFile(path, kMaxResultsFileBytes, "shard summary");
    std::ifstream in(path);
    if (!in) throw InputError(path.string(), "", "cannot open the shard's summary");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (number == 1) {
        if (!header.empty() && line != header)
          throw InputError(path.string(), "line 1", "its columns differ from the first shard's");
        header = line;
        continue;
      }
      const std::string first = line.substr(0, line.find(','));
      long index = -1;
      try {
        index = std::stol(first);
      } catch (const std::exception&) {
        throw InputError(path.string(), "line " + std::to_string(number), "'" + first + "' is not a case number");
      }
      if (!rows.emplace(index, line).second)
        throw InputError(path.string(), "line " + std::to_string(number),
                         "case " + std::to_string(index) + " appears in two shards");
    }
  }
  if (header.empty()) throw InputError(output_dir.string(), "", "no shard summaries to merge");
  std::ostringstream out;
  out << header << "\n";
  for (const auto& [index, line] : rows) out << line << "\n";
  ClaimSweepFolder(output_dir, force_output);
  WriteFileAtomically(output_dir / "summary.csv", out.str());
  return int(rows.size());
}

}  // namespace kneesim
