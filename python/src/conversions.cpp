#include "conversions.hpp"

#include <cstdint>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>

namespace py = pybind11;

namespace prps::python {

namespace {

void append_value(toml::array& out, py::handle v, const std::string& path) {
  // bool before int: Python's bool is an int subclass, and TOML keeps them apart.
  if (PyBool_Check(v.ptr())) {
    out.push_back(v.cast<bool>());
  } else if (PyLong_Check(v.ptr())) {
    out.push_back(v.cast<std::int64_t>());
  } else if (PyFloat_Check(v.ptr())) {
    out.push_back(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    out.push_back(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    toml::table t;
    for (auto [key, item] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) {
        throw py::type_error(fmt::format("key '{}': table keys must be str", path));
      }
      const std::string name = key.cast<std::string>();
      toml::array holder;
      append_value(holder, item, fmt::format("{}.{}", path, name));
      t.insert_or_assign(name, *holder.get(0));
    }
    out.push_back(std::move(t));
  } else if (PySequence_Check(v.ptr()) && !py::isinstance<py::bytes>(v)) {
    toml::array a;
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
    for (std::size_t i = 0; i < seq.size(); ++i) append_value(a, seq[i], path);
    out.push_back(std::move(a));
  } else if (PyIndex_Check(v.ptr())) {
    // Integer-like scalars (np.int64) after sequences: an ndarray has __index__ too.
    out.push_back(py::int_(py::reinterpret_borrow<py::object>(v)).cast<std::int64_t>());
  } else if (py::hasattr(v, "__float__")) {
    // Likewise float-like scalars (np.float32).
    out.push_back(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
  } else {
    throw py::type_error(fmt::format(
        "key '{}': cannot store a {} in a scenario (expected a number, bool, str, list or dict)",
        path, py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>()));
  }
}

// The shape of a rectangular array of numbers up to two levels deep, or nullopt.
std::optional<std::vector<py::ssize_t>> numeric_shape(const nlohmann::json& j) {
  if (!j.is_array() || j.empty()) return std::nullopt;
  if (j.front().is_number()) {
    for (const auto& e : j) {
      if (!e.is_number()) return std::nullopt;
    }
    return std::vector<py::ssize_t>{static_cast<py::ssize_t>(j.size())};
  }
  const auto inner = numeric_shape(j.front());
  if (!inner || inner->size() != 1) return std::nullopt;
  for (const auto& e : j) {
    if (numeric_shape(e) != inner) return std::nullopt;
  }
  return std::vector<py::ssize_t>{static_cast<py::ssize_t>(j.size()), inner->front()};
}

}  // namespace

ValueHolder to_toml_value(py::handle value, const std::string& path) {
  ValueHolder holder;
  append_value(holder, value, path);
  return holder;
}

py::object to_python(const toml::node& node) {
  if (const auto* t = node.as_table()) {
    py::dict d;
    for (auto&& [k, v] : *t) d[py::str(std::string(k.str()))] = to_python(v);
    return d;
  }
  if (const auto* a = node.as_array()) {
    py::list l;
    for (const auto& v : *a) l.append(to_python(v));
    return l;
  }
  if (const auto* s = node.as_string()) return py::str(s->get());
  if (const auto* i = node.as_integer()) return py::int_(i->get());
  if (const auto* f = node.as_floating_point()) return py::float_(f->get());
  if (const auto* b = node.as_boolean()) return py::bool_(b->get());
  // Dates and times are not used by scenarios; their TOML text is the least surprising form.
  std::ostringstream text;
  text << toml::toml_formatter{node};
  return py::str(text.str());
}

py::object to_python(const nlohmann::json& j, bool numeric_arrays_as_numpy) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      if (numeric_arrays_as_numpy) {
        if (const auto shape = numeric_shape(j)) {
          py::array_t<double> a(*shape);
          double* out = a.mutable_data();
          if (shape->size() == 1) {
            for (const auto& e : j) *out++ = e.get<double>();
          } else {
            for (const auto& row : j) {
              for (const auto& e : row) *out++ = e.get<double>();
            }
          }
          return a;
        }
      }
      py::list l;
      for (const auto& e : j) l.append(to_python(e, numeric_arrays_as_numpy));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v, numeric_arrays_as_numpy);
      return d;
    }
    case nlohmann::json::value_t::binary:
    case nlohmann::json::value_t::discarded:
      break;
  }
  return py::none();
}

}  // namespace prps::python
