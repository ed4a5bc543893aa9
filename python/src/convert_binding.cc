// convert: a series of rotations from one convention into another, as `kneesim
// convert` does for a CSV file (apps/convert_command.cc): each row is made a rotation
// (the nearest solution to the previous row's for projected angles), the series is
// converted with ConvertRotationSeries, and a row at gimbal lock (or a degenerate
// projection) is an InputError naming the row, unless gimbal_lock="mark", which
// leaves it NaN (the command line's empty row).

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "bindings.h"
#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/math/rotation_conventions.h"

namespace py = pybind11;

namespace kneesim::python {
namespace {

// Which values are angles (degrees at this boundary when `degrees`).
bool IsAngleValue(const Convention& c, int index) {
  return c.IsAngleTriple() || (c.kind == ConventionKind::kHelical && index == 0);
}

py::array_t<double> Convert(const py::array_t<double, py::array::c_style | py::array::forcecast>& values,
                            const std::string& from_name, const std::string& to_name, bool degrees, bool unwrap,
                            const std::string& gimbal_lock, double gimbal_tolerance,
                            double orthonormality_tolerance) {
  const Convention from = ParseConvention(from_name, "from_");
  const Convention to = ParseConvention(to_name, "to");
  if (gimbal_lock != "error" && gimbal_lock != "mark")
    throw InputError("gimbal_lock", "", "expected 'error' or 'mark', got '" + gimbal_lock + "'");
  if (values.ndim() != 2 || values.shape(1) != from.ValueCount())
    throw InputError("values", "", "expected an array of shape (N, " + std::to_string(from.ValueCount()) +
                                       ") for " + from.Name() + ", got " + std::to_string(values.ndim()) +
                                       " dimensions");
  const py::ssize_t n = values.shape(0);
  auto in = values.unchecked<2>();
  const double angle_unit = degrees ? units::kDegree : 1.0;
  ConversionOptions options;
  options.gimbal_tolerance = gimbal_tolerance;
  options.orthonormality_tolerance = orthonormality_tolerance;
  options.unwrap = unwrap;
  std::vector<RotationMatrix> rotations;
  rotations.reserve(std::size_t(n));
  RotationMatrix previous = RotationMatrix::Identity();
  for (py::ssize_t row = 0; row < n; ++row) {
    Eigen::VectorXd v(from.ValueCount());
    for (int k = 0; k < from.ValueCount(); ++k) v[k] = in(row, k) * (IsAngleValue(from, k) ? angle_unit : 1.0);
    const std::string location = "row " + std::to_string(row);
    try {
      previous = MakeRotationFromConventionValues(from, v, previous, "values", location, options).R;
    } catch (const NumericalError& e) {
      throw InputError("values", location, e.what());
    }
    rotations.push_back(previous);
  }
  std::vector<ConvertedSample> converted = ConvertRotationSeries(to, rotations, options);
  py::array_t<double> out({n, py::ssize_t(to.ValueCount())});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t row = 0; row < n; ++row) {
    const ConvertedSample& s = converted[std::size_t(row)];
    if (s.values.size() == 0 && gimbal_lock == "error")
      throw InputError("values", "row " + std::to_string(row),
                       s.problem + " (use another `to` convention, or gimbal_lock=\"mark\" to leave such rows NaN)");
    for (int k = 0; k < to.ValueCount(); ++k)
      o(row, k) = s.values.size() == 0 ? std::numeric_limits<double>::quiet_NaN()
                                       : s.values[k] / (IsAngleValue(to, k) ? angle_unit : 1.0);
  }
  return out;
}

}  // namespace

void BindConvert(py::module_& m) {
  m.def("convert", &Convert, py::arg("values"), py::arg("from_"), py::arg("to"), py::arg("degrees"),
        py::arg("unwrap"), py::arg("gimbal_lock"), py::arg("gimbal_tolerance"), py::arg("orthonormality_tolerance"));
  m.def("convention_value_count", [](const std::string& name) { return ParseConvention(name, "convention").ValueCount(); });
  m.def("convention_name", [](const std::string& name) { return ParseConvention(name, "convention").Name(); });
  m.attr("DEFAULT_GIMBAL_LOCK_TOLERANCE") = kDefaultGimbalLockTolerance;
  m.attr("DEFAULT_ORTHONORMALITY_TOLERANCE") = kDefaultOrthonormalityTolerance;
}

}  // namespace kneesim::python
