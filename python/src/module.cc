// _kneesim: the kneesim library as a Python extension (pybind11). Binds the library's
// entry points; the pure-Python package python/kneesim/ adds docstrings, typing and
// the pandas conversion. No model logic here: inputs are resolved by
// workflow/run_inputs.h as for the command line, runs and sweeps are RunSimulation and
// RunSweep, conventions are math/rotation_conventions.h.
//
// Units: every number that crosses into Python carries its unit in its name (as
// results.csv's columns do); angles in degrees unless a name says rad.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "errors.h"
#include "kneesim/common/units.h"
#include "kneesim/config/configuration.h"
#include "kneesim/config/parameter_registry.h"
#include "kneesim/loads/activity_reconstruction.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/output/results_csv_reader.h"
#include "kneesim/output/results_table.h"
#include "kneesim/workflow/parameter_sweep.h"
#include "kneesim/workflow/run_inputs.h"
#include "kneesim/workflow/simulation_run.h"

namespace py = pybind11;

namespace kneesim::python {
namespace {

namespace fs = std::filesystem;

// $KNEESIM_DATA_DIR, else the data folder installed beside the package (a wheel),
// else the source tree this module was built from; the shared folder likewise.
DataFolders Folders(const std::string& package_data_dir) {
  DataFolders folders;
  if (const char* dir = std::getenv("KNEESIM_DATA_DIR"); dir && *dir)
    folders.data_dir = dir;
  else if (!package_data_dir.empty() && fs::is_directory(fs::path(package_data_dir) / "loads"))
    folders.data_dir = package_data_dir;
  else
    folders.data_dir = KNEESIM_SOURCE_DIR;
  if (const char* dir = std::getenv("KNEESIM_SHARED_DIR"); dir && *dir)
    folders.shared_dir = dir;
  else
    folders.shared_dir = KNEESIM_DEFAULT_SHARED_DIR;
  return folders;
}

std::string g_package_data_dir;  // set by kneesim/__init__.py (set_package_data_dir)

// ---- load series -----------------------------------------------------------------

struct PyLoadSeries {
  LoadSeries series;
  std::string activity;  // "knee-bend", ... for a shipped activity, else "file"
  std::string path;      // the file read ("" for a series cut from another: not a file)
};

PyLoadSeries ReadLoads(const std::string& path, const std::string& side, const std::string& force_on,
                       double body_weight_N) {
  LoadReadOptions options;
  options.side = ParseKneeSide(side, "side");
  options.force_acts_on = ParseForceActsOn(force_on, "force_on");
  options.body_weight_N = body_weight_N;
  return {ReadLoadSeries(path, options), "file", path};
}

PyLoadSeries ShippedActivity(const std::string& name) {
  const Activity activity = ParseActivity(name, "activity");
  const fs::path path = ShippedLoadsPath(activity, Folders(g_package_data_dir));
  return {ReadLoadSeries(path, LoadReadOptions{}), ToString(activity), path.string()};
}

py::array_t<double> Column(const LoadSeries& s, double (*get)(const LoadSample&)) {
  py::array_t<double> a(static_cast<py::ssize_t>(s.samples.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.samples.size(); ++i) v(py::ssize_t(i)) = get(s.samples[i]);
  return a;
}

py::array_t<double> Vectors(const LoadSeries& s, bool moments, double unit) {
  py::array_t<double> a({static_cast<py::ssize_t>(s.samples.size()), py::ssize_t(3)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.samples.size(); ++i)
    for (int k = 0; k < 3; ++k)
      v(py::ssize_t(i), k) = (moments ? s.samples[i].m_B_T[k] : s.samples[i].f_B_T[k]) / unit;
  return a;
}

// ---- results as arrays -------------------------------------------------------------

py::array_t<double> ToArray(const std::vector<std::vector<double>>& rows, std::size_t columns) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t c = 0; c < columns; ++c) v(py::ssize_t(i), py::ssize_t(c)) = rows[i][c];
  return a;
}

py::dict ReadResultsTable(const std::string& path) {
  ResultsTable table = ReadResultsCsv(path);
  py::dict out;
  out["columns"] = table.columns;
  out["data"] = ToArray(table.rows, table.columns.size());
  out["line_numbers"] = table.line_numbers;
  return out;
}

// ---- model and run -----------------------------------------------------------------

// A parameter value from Python as the text the registry parses: str as is, bool as
// true/false, int as decimal, float as the shortest text that reads back the same.
std::string ParameterText(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  InputErrorParts p;
  p.file = "parameters";
  p.location = "key " + key;
  p.key = key;
  p.value = py::repr(value).cast<std::string>();
  p.message = "parameters: key " + key + ": expected a number or a string, got " + *p.value;
  throw BindingInputError{p};
}

struct PyModel {
  ImplantDescription implant;
  std::string implant_name;
  KneeParameters parameters;
  std::vector<InputFile> inputs;  // implant, meshes, configuration
};

PyModel MakeModel(const std::string& implant, const py::dict& parameters, const std::optional<std::string>& config) {
  PyModel model;
  model.implant_name = implant;
  model.implant = ResolveImplant(implant, Folders(g_package_data_dir), &model.inputs, "implant");
  if (config) {
    ApplyConfigurationFile(*config, &model.parameters);
    model.inputs.push_back({"configuration", *config});
  }
  for (const auto& [key_object, value] : parameters) {
    const std::string key = py::str(key_object).cast<std::string>();
    const std::string text = ParameterText(key, value);
    try {
      SetParameter(&model.parameters, key, text, "parameters");
    } catch (const InputError& e) {
      // The key and the value as given, whatever the message quotes.
      InputErrorParts p = DescribeInputError(e);
      p.key = key;
      p.value = text;
      throw BindingInputError{p};
    }
  }
  return model;
}

py::dict ModelParameters(const PyModel& model) {
  py::dict out;
  for (const ParameterInfo& info : ListParameters()) out[py::str(info.key)] = GetParameter(model.parameters, info.key);
  return out;
}

RunRequest BaseRequest(const PyModel& model, const PyLoadSeries& loads) {
  RunRequest request;
  request.implant = model.implant;
  request.loads = loads.series;
  request.parameters = model.parameters;
  request.activity = loads.activity;
  if (!loads.path.empty()) request.inputs.push_back({"loads", loads.path});
  request.inputs.insert(request.inputs.end(), model.inputs.begin(), model.inputs.end());
  return request;
}

py::dict RunModel(const PyModel& model, const PyLoadSeries& loads, const std::string& out, bool progress,
                  bool resume, bool force, int vtk_every, bool strict, bool check_placement,
                  double checkpoint_every_s) {
  RunRequest request = BaseRequest(model, loads);
  request.output_dir = out;
  request.resume = resume;
  request.force_output = force;
  request.vtk_every_samples = vtk_every;
  request.strict_plausibility = strict;
  request.check_placement = check_placement;
  if (!(checkpoint_every_s >= 0))
    throw InputError("checkpoint_every_s", std::to_string(checkpoint_every_s), "must be >= 0");
  request.checkpoint_interval_s = checkpoint_every_s;
  // The rows as solved, in results.csv's units (CalcResultRow), kept in memory.
  std::vector<std::vector<double>> rows;
  request.on_progress = [&rows, progress](const SampleResult& r, int done, int total) {
    rows.push_back(CalcResultRow(r));
    if (progress) {
      std::fprintf(stderr, "\r  sample %d/%d  flexion %6.1f deg  PF %7.1f N   ", done, total,
                   r.flexion / units::kDegree, r.forces.patellofemoral.f_on_B_W.norm());
      if (done == total) std::fprintf(stderr, "\n");
    }
  };
  RunOutcome outcome;
  {
    // The solve holds no Python object: other Python threads run meanwhile.
    py::gil_scoped_release release;
    outcome = RunSimulation(request);
  }
  py::dict result;
  result["columns"] = ListResultColumns(request.loads.has_moments);
  result["data"] = ToArray(rows, ListResultColumns(request.loads.has_moments).size());
  result["complete"] = outcome.complete;
  result["error"] = outcome.error;
  result["samples_solved"] = outcome.samples_solved;
  result["first_sample_solved"] = outcome.first_sample_solved;
  result["wall_time_s"] = outcome.wall_time_s;
  result["implausible"] = outcome.implausible;
  result["run_key"] = CalcRunKey(request);
  return result;
}

// ---- sweeps ----------------------------------------------------------------------

py::list RunPySweep(const PyModel& model, const PyLoadSeries& loads, const std::vector<std::string>& grid,
                    const std::vector<std::vector<std::pair<std::string, std::string>>>& cases,
                    const std::string& cases_file, const std::string& out, int workers, bool force, bool strict,
                    bool check_placement, int shard_index, int shard_count) {
  SweepRequest request;
  request.base = BaseRequest(model, loads);
  request.base.strict_plausibility = strict;
  request.base.check_placement = check_placement;
  request.output_dir = out;
  if (!(workers >= 0)) throw InputError("workers", std::to_string(workers), "must be >= 1, or 0 for every core");
  request.workers = workers;
  request.force_output = force;
  if (!(shard_count >= 1 && shard_index >= 0 && shard_index < shard_count))
    throw InputError("shard", std::to_string(shard_index) + "/" + std::to_string(shard_count),
                     "expected I/N with 0 <= I < N");
  request.shard_index = shard_index;
  request.shard_count = shard_count;
  const int sources = int(!grid.empty()) + int(!cases.empty()) + int(!cases_file.empty());
  if (sources != 1) throw InputError("sweep", "", "give exactly one of grid, cases (a list or a CSV file)");
  if (!grid.empty()) {
    std::vector<SweepAxis> axes;
    for (const std::string& g : grid) axes.push_back(ParseSweepAxis(g, "grid"));
    request.cases = MakeGridCases(axes);
  } else if (!cases_file.empty()) {
    request.cases = ReadSweepCases(cases_file);
  } else {
    for (const auto& assignments : cases) request.cases.push_back({assignments});
  }
  std::vector<SweepCaseResult> results;
  {
    // Cases run on worker threads (RunSweep); none touches Python.
    py::gil_scoped_release release;
    results = RunSweep(request);
  }
  py::list out_rows;
  for (const SweepCaseResult& r : results) {
    py::dict row;
    row["case"] = r.index;
    row["key"] = r.key;
    py::dict assignments;
    for (const auto& [k, v] : r.sweep_case.assignments) assignments[py::str(k)] = v;
    row["assignments"] = assignments;
    row["status"] = r.status;
    row["error"] = r.error;
    row["wall_time_s"] = r.wall_time_s;
    row["summary_json"] = r.summary.is_null() ? std::string("{}") : r.summary.dump();
    out_rows.append(row);
  }
  return out_rows;
}

// ---- parameters --------------------------------------------------------------------

// The unit a key's name carries (style: units in names): its last _UNIT part.
std::string UnitOfKey(const std::string& key) {
  static const char* const kUnits[][2] = {
      {"_N_per_mm3", "N/mm^3"}, {"_N_per_mm", "N/mm"}, {"_kg_m2", "kg m^2"}, {"_Nm", "N m"},
      {"_MPa", "MPa"},          {"_mm", "mm"},         {"_deg", "deg"},      {"_kg", "kg"},
      {"_N", "N"},              {"_s", "s"}};
  for (const auto& [suffix, unit] : kUnits) {
    const std::string s = suffix;
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "";
}

py::list ListParameterInfo() {
  const KneeParameters defaults;
  py::list out;
  for (const ParameterInfo& info : ListParameters()) {
    py::dict d;
    d["key"] = info.key;
    d["type"] = info.type == ParameterType::kReal ? "real" : info.type == ParameterType::kInteger ? "integer" : "text";
    d["unit"] = UnitOfKey(info.key);
    d["default"] = GetParameter(defaults, info.key);
    d["meaning"] = info.documentation;
    out.append(d);
  }
  return out;
}

}  // namespace
}  // namespace kneesim::python

PYBIND11_MODULE(_kneesim, m) {
  using namespace kneesim;
  using namespace kneesim::python;
  m.doc() = "kneesim's C++ library (use the package kneesim, not this module)";
  m.attr("__version__") = GetKneesimVersion();
  RegisterErrors(m);

  m.def("set_package_data_dir", [](const std::string& dir) { g_package_data_dir = dir; });
  m.def("data_folders", [] {
    const DataFolders f = Folders(g_package_data_dir);
    return py::make_tuple(f.data_dir.string(), f.shared_dir.string());
  });

  py::class_<PyLoadSeries>(m, "LoadSeries")
      .def_property_readonly("source", [](const PyLoadSeries& s) { return s.series.source; })
      .def_property_readonly("path", [](const PyLoadSeries& s) { return s.path; })
      .def_property_readonly("activity", [](const PyLoadSeries& s) { return s.activity; })
      .def_property_readonly("description", [](const PyLoadSeries& s) { return s.series.description; })
      .def_property_readonly("has_moments", [](const PyLoadSeries& s) { return s.series.has_moments; })
      .def_property_readonly("ignored_columns", [](const PyLoadSeries& s) { return s.series.ignored_columns; })
      .def("__len__", [](const PyLoadSeries& s) { return s.series.samples.size(); })
      .def_property_readonly("time_s", [](const PyLoadSeries& s) {
        return Column(s.series, [](const LoadSample& x) { return x.time; });
      })
      .def_property_readonly("flexion_deg", [](const PyLoadSeries& s) {
        return Column(s.series, [](const LoadSample& x) { return x.flexion / units::kDegree; });
      })
      .def_property_readonly("F_B_T_N", [](const PyLoadSeries& s) { return Vectors(s.series, false, 1.0); })
      .def_property_readonly("M_B_T_Nm", [](const PyLoadSeries& s) { return Vectors(s.series, true, 1.0); })
      .def("head", [](const PyLoadSeries& s, int n) {
        if (!(n >= 2)) throw InputError("head", std::to_string(n), "a load series needs at least 2 samples");
        PyLoadSeries cut = s;
        if (std::size_t(n) < cut.series.samples.size()) cut.series.samples.resize(std::size_t(n));
        cut.series.source = s.series.source + " (first " + std::to_string(cut.series.samples.size()) + " samples)";
        return cut;
      });

  m.def("read_load_series", &ReadLoads, py::arg("path"), py::arg("side"), py::arg("force_on"),
        py::arg("body_weight_N"));
  m.def("shipped_activity", &ShippedActivity, py::arg("name"));
  m.def("activity_names", [] {
    std::vector<std::string> names;
    for (Activity a : AllActivities()) names.push_back(ToString(a));
    return names;
  });

  py::class_<PyModel>(m, "Model")
      .def(py::init(&MakeModel), py::arg("implant"), py::arg("parameters"), py::arg("config"))
      .def_property_readonly("implant", [](const PyModel& x) { return x.implant_name; })
      .def_property_readonly("implant_source", [](const PyModel& x) { return x.implant.source; })
      .def_property_readonly("parameters", &ModelParameters)
      .def_property_readonly("configuration_toml", [](const PyModel& x) { return FormatConfiguration(x.parameters); })
      .def_property_readonly("inputs", [](const PyModel& x) {
        std::vector<std::pair<std::string, std::string>> v;
        for (const InputFile& f : x.inputs) v.emplace_back(f.role, f.path);
        return v;
      })
      .def("run", &RunModel, py::arg("loads"), py::arg("out"), py::arg("progress"), py::arg("resume"),
           py::arg("force"), py::arg("vtk_every"), py::arg("strict"), py::arg("check_placement"),
           py::arg("checkpoint_every_s"));

  m.def("sweep", &RunPySweep, py::arg("model"), py::arg("loads"), py::arg("grid"), py::arg("cases"),
        py::arg("cases_file"), py::arg("out"), py::arg("workers"), py::arg("force"), py::arg("strict"),
        py::arg("check_placement"), py::arg("shard_index"), py::arg("shard_count"));
  m.def("read_results_csv", &ReadResultsTable, py::arg("path"));
  m.def("is_run_complete", [](const std::string& dir) { return IsRunComplete(dir); }, py::arg("dir"));
  m.def("parameters", &ListParameterInfo);
  m.def("default_configuration_toml", [] { return FormatConfiguration(KneeParameters{}); });
  BindConvert(m);
}
