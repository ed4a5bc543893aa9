#pragma once
// The parts of _kneesim defined in their own files.

#include <pybind11/pybind11.h>

namespace kneesim::python {

/// convert(values, from_, to, ...): rotation conventions on arrays (convert.cc).
void BindConvert(pybind11::module_& module);

}  // namespace kneesim::python
