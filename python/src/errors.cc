#include "errors.h"

#include <regex>

namespace py = pybind11;

namespace kneesim::python {

InputErrorParts DescribeInputError(const InputError& error) {
  InputErrorParts parts;
  parts.message = error.what();
  parts.file = error.source();
  parts.location = error.location();
  const std::string& where = parts.location;
  std::smatch m;
  // "line 12", "line 12, column 3 'Fz'", "line 12, column 'Fz'", "line 5 (header)"
  if (std::regex_search(where, m, std::regex(R"(^line (\d+))"))) parts.line = std::stoi(m[1]);
  if (std::regex_search(where, m, std::regex(R"(column (?:\d+ )?'([^']*)')"))) parts.column = m[1].str();
  // "key patellar_tendon.stiffness_N_per_mm", or the bare key of an unknown parameter
  if (std::regex_search(where, m, std::regex(R"(^key (\S+)$)")))
    parts.key = m[1].str();
  else if (std::regex_match(where, std::regex(R"([A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)+)")))
    parts.key = where;
  // The library quotes the bad value: "got 'abc'", "unknown patella 'x'"; or "value 5000 out of range".
  // The message without the "source: location: " prefix InputError composes.
  std::string prefix = error.source();
  if (!where.empty()) prefix += (prefix.empty() ? "" : ": ") + where;
  if (!prefix.empty()) prefix += ": ";
  const std::string text = error.what();
  const std::string after = text.substr(std::min(text.size(), prefix.size()));
  if (std::regex_search(after, m, std::regex(R"(got '([^']*)')")) ||
      std::regex_search(after, m, std::regex(R"('([^']*)')")))
    parts.value = m[1].str();
  else if (std::regex_search(after, m, std::regex(R"(value (\S+) out of range)")))
    parts.value = m[1].str();
  return parts;
}

namespace {

py::object Optional(const std::optional<std::string>& v) { return v ? py::object(py::str(*v)) : py::object(py::none()); }

void RaiseInputError(PyObject* type, const InputErrorParts& p) {
  py::object error = py::reinterpret_borrow<py::object>(type)(p.message);
  error.attr("file") = p.file;
  error.attr("location") = p.location;
  error.attr("line") = p.line ? py::object(py::int_(*p.line)) : py::object(py::none());
  error.attr("column") = Optional(p.column);
  error.attr("key") = Optional(p.key);
  error.attr("value") = Optional(p.value);
  PyErr_SetObject(type, error.ptr());
}

}  // namespace

void RegisterErrors(py::module_& module) {
  // Leaked on purpose: the classes live as long as the interpreter.
  static PyObject* input_error =
      PyErr_NewExceptionWithDoc("kneesim._kneesim.InputError",
                                "Bad input: a file, a parameter key or an argument. Attributes: file (path or "
                                "argument name), location, line (int or None), column, key, value (the bad "
                                "value as text, or None).",
                                PyExc_ValueError, nullptr);
  static PyObject* numerical_error = PyErr_NewExceptionWithDoc(
      "kneesim._kneesim.NumericalError", "A numerical failure (no convergence, a non-finite result).",
      PyExc_RuntimeError, nullptr);
  module.attr("InputError") = py::handle(input_error);
  module.attr("NumericalError") = py::handle(numerical_error);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const BindingInputError& e) {
      RaiseInputError(input_error, e.parts);
    } catch (const InputError& e) {
      RaiseInputError(input_error, DescribeInputError(e));
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error, e.what());
    }
  });
}

}  // namespace kneesim::python
