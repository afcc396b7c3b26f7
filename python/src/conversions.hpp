#pragma once
// Conversions at the Python boundary: Python values <-> TOML nodes (scenario edits) and JSON
// documents (summary, eom report) -> Python objects.
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "editable_scenario.hpp"

namespace prps::python {

/// A Python value as a TOML value: bool, int (or anything with __index__), float (or anything
/// with __float__), str, a sequence (list, tuple, ndarray) or a dict with str keys. Throws
/// py::type_error naming `path` for anything else.
ValueHolder to_toml_value(pybind11::handle value, const std::string& path);

/// A TOML node as plain Python: dict, list, int, float, bool, str.
pybind11::object to_python(const toml::node& node);

/// A JSON document as plain Python (what json.load gives). With `numeric_arrays_as_numpy`, every
/// non-empty array of numbers becomes a 1-D NumPy array and every array of equally long such
/// arrays a 2-D one.
pybind11::object to_python(const nlohmann::json& j, bool numeric_arrays_as_numpy = false);

}  // namespace prps::python
