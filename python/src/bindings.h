#pragma once
// The parts of _kneesim, each bound in its own file, and what they share: where the
// shipped data are, a load series with where it came from, a model (implant and
// parameters), and results rows as NumPy arrays.

#include <filesystem>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "kneesim/implant/implant_description.h"
#include "kneesim/loads/load_series.h"
#include "kneesim/model/knee_parameters.h"
#include "kneesim/workflow/run_inputs.h"
#include "kneesim/workflow/simulation_run.h"

namespace kneesim::python {

/// The folders of shipped data: $KNEESIM_DATA_DIR, else the package's data folder
/// when it holds loads/ (a wheel), else the source tree the module was built from;
/// $KNEESIM_SHARED_DIR, else the build's shared folder (data_folders.cc).
DataFolders Folders();
/// The package's own data folder (kneesim/data), set by kneesim/__init__.py.
void SetPackageDataDir(const std::string& dir);

/// A load series and where it came from.
struct PyLoadSeries {
  LoadSeries series;
  std::string activity;  ///< "knee-bend", ... for a shipped activity, else "file"
  std::string path;      ///< the file read, for the run's inputs (its content is hashed)
};

/// An implant and the parameters (Model in Python).
struct PyModel {
  ImplantDescription implant;
  std::string implant_name;
  KneeParameters parameters;
  std::vector<InputFile> inputs;  ///< implant, meshes, configuration
};

/// A run of `model` on `loads` without an output folder: implant, loads, parameters,
/// activity and every input file, as BuildRunRequest makes it for the command line.
RunRequest BaseRequest(const PyModel& model, const PyLoadSeries& loads);

/// Rows of equal length as a (rows, columns) float64 array.
pybind11::array_t<double> ToArray(const std::vector<std::vector<double>>& rows, std::size_t columns);

/// LoadSeries, read_load_series, shipped_activity, activity_names (load_series_binding.cc).
void BindLoadSeries(pybind11::module_& module);
/// Model and its run, parameters (model_binding.cc).
void BindModel(pybind11::module_& module);
/// read_results_csv, is_run_complete (results_binding.cc).
void BindResults(pybind11::module_& module);
/// sweep (sweep_binding.cc).
void BindSweep(pybind11::module_& module);
/// study (study_binding.cc).
void BindStudy(pybind11::module_& module);
/// convert(values, from_, to, ...): rotation conventions on arrays (convert_binding.cc).
void BindConvert(pybind11::module_& module);

}  // namespace kneesim::python
