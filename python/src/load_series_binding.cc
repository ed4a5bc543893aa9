// Load series: read from a file or shipped, and their columns as arrays in named units.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "errors.h"
#include "kneesim/common/units.h"
#include "kneesim/loads/activity_reconstruction.h"
#include "kneesim/loads/load_series_reader.h"

namespace py = pybind11;

namespace kneesim::python {
namespace {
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
  const std::filesystem::path path = ShippedLoadsPath(activity, Folders());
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

}  // namespace

void BindLoadSeries(py::module_& m) {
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
        if (std::size_t(n) < cut.series.samples.size()) {
          cut.series.samples.resize(std::size_t(n));
          // Part of a cycle is not the shipped activity: no validation table against
          // the published whole-cycle values.
          cut.activity = "file";
        }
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
}

}  // namespace kneesim::python
