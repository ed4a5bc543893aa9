#pragma once
// kneesim's exceptions as Python exceptions: InputError (a ValueError) with the file,
// line, column, key and value of the bad input as attributes; NumericalError (a
// RuntimeError). Every other C++ exception reaches Python as pybind11 translates it,
// so no library error ends the interpreter.

#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "kneesim/common/error.h"

namespace kneesim::python {

/// The parts of an InputError that Python sees as attributes. Parsed from the
/// library's location text ("line 12, column 3 'Fz'", "key patellar_tendon...",
/// a bare key) and message (the first '...'-quoted text is the bad value), unless
/// the binding knows them itself (a parameter given as a keyword).
struct InputErrorParts {
  std::string message;  ///< the whole text, as the command line prints it
  std::string file;     ///< InputError::source(): a path, an option or argument name
  std::string location;
  std::optional<int> line;
  std::optional<std::string> column, key, value;
};

InputErrorParts DescribeInputError(const InputError& error);

/// Thrown by the binding when it knows the key and value of bad input better than the
/// library's text says (parameters passed as a dict).
struct BindingInputError {
  InputErrorParts parts;
};

/// Adds InputError and NumericalError to `module` and translates the C++ exceptions.
void RegisterErrors(pybind11::module_& module);

}  // namespace kneesim::python
