// Sweeps: RunSweep over a grid, a list of cases or a CSV table of cases.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "errors.h"
#include "kneesim/workflow/parameter_sweep.h"

namespace py = pybind11;

namespace kneesim::python {
namespace {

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

}  // namespace

void BindSweep(py::module_& m) {
  m.def("sweep", &RunPySweep, py::arg("model"), py::arg("loads"), py::arg("grid"), py::arg("cases"),
        py::arg("cases_file"), py::arg("out"), py::arg("workers"), py::arg("force"), py::arg("strict"),
        py::arg("check_placement"), py::arg("shard_index"), py::arg("shard_count"));
}

}  // namespace kneesim::python
