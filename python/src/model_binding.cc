// Model (an implant and the parameters) and its run (RunSimulation), the parameter list.
#include <cstdio>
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
#include "kneesim/output/results_table.h"

namespace py = pybind11;

namespace kneesim::python {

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

namespace {

// A parameter value from Python as the text the registry parses: str as is, bool as
// true/false, int as decimal, float as the shortest text that reads back the same.
std::string ParameterText(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  // Other numbers (NumPy scalars): integers as integers, the rest as Python floats.
  if (PyIndex_Check(value.ptr())) return py::str(py::int_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  if (PyNumber_Check(value.ptr()) && PyObject_HasAttrString(value.ptr(), "__float__"))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  InputErrorParts p;
  p.file = "parameters";
  p.location = "key " + key;
  p.key = key;
  p.value = py::repr(value).cast<std::string>();
  p.message = "parameters: key " + key + ": expected a number or a string, got " + *p.value;
  throw BindingInputError{p};
}


PyModel MakeModel(const std::string& implant, const py::dict& parameters, const std::optional<std::string>& config) {
  PyModel model;
  model.implant_name = implant;
  model.implant = ResolveImplant(implant, Folders(), &model.inputs, "implant");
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

void BindModel(py::module_& m) {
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
  m.def("parameters", &ListParameterInfo);
  m.def("default_configuration_toml", [] { return FormatConfiguration(KneeParameters{}); });
}

}  // namespace kneesim::python
