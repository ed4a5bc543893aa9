// _kneesim: the kneesim library as a Python extension (pybind11). Binds the library's
// entry points; the pure-Python package python/kneesim/ adds docstrings, typing and
// the pandas conversion. No model logic here: inputs are resolved by
// workflow/run_inputs.h as for the command line, runs and sweeps are RunSimulation and
// RunSweep, conventions are math/rotation_conventions.h.
//
// Units: every number that crosses into Python carries its unit in its name (as
// results.csv's columns do); angles in degrees unless a name says rad.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "errors.h"
#include "kneesim/workflow/simulation_run.h"

namespace py = pybind11;

PYBIND11_MODULE(_kneesim, m) {
  using namespace kneesim::python;
  m.doc() = "kneesim's C++ library (use the package kneesim, not this module)";
  m.attr("__version__") = kneesim::GetKneesimVersion();
  RegisterErrors(m);
  m.def("set_package_data_dir", &SetPackageDataDir, py::arg("dir"));
  m.def("data_folders", [] {
    const kneesim::DataFolders f = Folders();
    return py::make_tuple(f.data_dir.string(), f.shared_dir.string());
  });
  BindLoadSeries(m);
  BindModel(m);
  BindResults(m);
  BindSweep(m);
  BindStudy(m);
  BindConvert(m);
}
