// Studies: a study file (workflow/study_file.h) run as RunStudy runs it for `kneesim
// study`: the base run from its [base] table (BuildStudyRunRequest), every specimen in
// every configuration, then the statistics, study.json and report.md.
#include <string>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "errors.h"
#include "kneesim/workflow/run_inputs.h"
#include "kneesim/workflow/study.h"

namespace py = pybind11;

namespace kneesim::python {
namespace {

py::dict RunPyStudy(const std::string& file, const std::string& out, int workers, bool force, int shard_index,
                    int shard_count) {
  StudyRequest request;
  request.study = ReadStudyFile(file);
  request.base = BuildStudyRunRequest(request.study, Folders());
  request.output_dir = out;
  if (!(workers >= 0)) throw InputError("workers", std::to_string(workers), "must be >= 1, or 0 for every core");
  request.workers = workers;
  request.force_output = force;
  if (!(shard_count >= 1 && shard_index >= 0 && shard_index < shard_count))
    throw InputError("shard", std::to_string(shard_index) + "/" + std::to_string(shard_count),
                     "expected I/N with 0 <= I < N");
  request.shard_index = shard_index;
  request.shard_count = shard_count;
  StudyResult result;
  {
    // The cases run on worker threads (RunSweep), the statistics after; none touches Python.
    py::gil_scoped_release release;
    result = RunStudy(request);
  }
  py::list cases;
  for (const StudyCase& c : result.cases) {
    py::dict d;
    d["specimen"] = request.study.specimens[std::size_t(c.specimen)].name;
    d["configuration"] = request.study.configurations[std::size_t(c.configuration)].name;
    d["key"] = c.key;
    d["status"] = c.status;
    d["error"] = c.error;
    cases.append(d);
  }
  py::dict out_dict;
  out_dict["name"] = request.study.name;
  out_dict["cases"] = cases;
  out_dict["statistics_written"] = result.statistics_written;
  out_dict["warnings"] = result.warnings;
  return out_dict;
}

}  // namespace

void BindStudy(py::module_& m) {
  m.def("study", &RunPyStudy, py::arg("file"), py::arg("out"), py::arg("workers"), py::arg("force"),
        py::arg("shard_index"), py::arg("shard_count"));
}

}  // namespace kneesim::python
