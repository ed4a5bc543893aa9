// Results folders: results.csv as an array (ReadResultsCsv), whether a run completed.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "errors.h"
#include "kneesim/output/results_csv_reader.h"

namespace py = pybind11;

namespace kneesim::python {

py::array_t<double> ToArray(const std::vector<std::vector<double>>& rows, std::size_t columns) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t c = 0; c < columns; ++c) v(py::ssize_t(i), py::ssize_t(c)) = rows[i][c];
  return a;
}

namespace {

py::dict ReadResultsTable(const std::string& path) {
  ResultsTable table = ReadResultsCsv(path);
  py::dict out;
  out["columns"] = table.columns;
  out["data"] = ToArray(table.rows, table.columns.size());
  out["line_numbers"] = table.line_numbers;
  return out;
}

}  // namespace

void BindResults(py::module_& m) {
  m.def("read_results_csv", &ReadResultsTable, py::arg("path"));
  m.def("is_run_complete", [](const std::string& dir) { return IsRunComplete(dir); }, py::arg("dir"));
}

}  // namespace kneesim::python
