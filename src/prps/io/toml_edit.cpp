#include "prps/io/toml_edit.hpp"

#include <fmt/format.h>

#include "prps/io/toml_reader.hpp"

namespace prps::io {

namespace {

// The element of an array of tables named by `part`: its `name` ([[canopy]] sections), or, for
// tables without names (the inline tables of a `stages` list), its 0-based index ("stages.1", as
// the events name it: stage1_start). nullptr when none matches (const or not, as the array).
template <class Array>
auto* named_element(Array& arr, const std::string& part) {
  using Table = decltype(arr.front().as_table());
  for (auto& e : arr) {
    auto* t = e.as_table();
    if (t && t->get("name") && t->get("name")->template value<std::string>() == part) return t;
  }
  if (part.empty() || part.size() > 6 ||
      part.find_first_not_of("0123456789") != std::string::npos) {
    return static_cast<Table>(nullptr);
  }
  const std::size_t index = std::stoul(part);
  if (index >= arr.size() || arr[index].as_table()->get("name")) return static_cast<Table>(nullptr);
  return arr[index].as_table();
}

// "main1, main2": the names of an array of tables, for messages.
std::string element_names(const toml::array& arr) {
  std::string out;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const toml::table* t = arr[i].as_table();
    const auto name = t && t->get("name") ? t->get("name")->value<std::string>() : std::nullopt;
    out += fmt::format("{}{}", out.empty() ? "" : ", ", name.value_or(std::to_string(i)));
  }
  return out;
}

// The table that holds the last part of `parts`, creating missing tables on the way when asked.
// An array of tables is entered by the name of one of its elements: "canopy.main2.riser.K".
toml::table* parent_table(toml::table& doc, const std::vector<std::string>& parts,
                          const std::string& file, bool create) {
  toml::table* t = &doc;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (i ? "." : "") + parts[i];
    toml::node* next = t->get(parts[i]);
    if (next && next->is_array_of_tables()) {
      if (i + 2 >= parts.size()) {
        throw ScenarioError(fmt::format(
            "{}: key path '{}': [[{}]] sections are addressed by name (or, without names, by "
            "0-based index): '{}.<name>.<key>'",
            file, walked, parts[i], walked));
      }
      toml::table* element = named_element(*next->as_array(), parts[i + 1]);
      if (!element) {
        throw ScenarioError(
            fmt::format("{}: key path '{}.{}': no [[{}]] named '{}' (there are: {})", file, walked,
                        parts[i + 1], parts[i], parts[i + 1], element_names(*next->as_array())));
      }
      ++i;
      walked += "." + parts[i];
      t = element;
      continue;
    }
    if (!next) {
      if (!create) return nullptr;
      next = &t->insert_or_assign(parts[i], toml::table{}).first->second;
    }
    if (!next->is_table()) {
      throw ScenarioError(fmt::format("{}: key '{}' is a value, not a table", file, walked));
    }
    t = next->as_table();
  }
  return t;
}

}  // namespace

std::vector<std::string> split_key_path(const std::string& path, const std::string& file) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = path.find('.', begin);
    parts.push_back(path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (parts.back().empty()) {
      throw ScenarioError(
          fmt::format("{}: invalid key path '{}': expected names joined by '.'", file, path));
    }
    if (dot == std::string::npos) return parts;
    begin = dot + 1;
  }
}

const toml::node* find_key_path(const toml::table& doc, const std::string& path) {
  const toml::node* node = &doc;
  std::size_t begin = 0;
  while (node) {
    const std::size_t dot = path.find('.', begin);
    const std::string part =
        path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (node->is_array_of_tables()) {
      // An element of [[name]] sections, by its name.
      node = named_element(*node->as_array(), part);  // by name, or by index without names
    } else {
      node = node->is_table() ? node->as_table()->get(part) : nullptr;
    }
    if (dot == std::string::npos) return node;
    begin = dot + 1;
  }
  return nullptr;
}

void apply_edit(toml::table& doc, const std::string& path, const std::optional<ValueHolder>& value,
                const std::string& file) {
  const std::vector<std::string> parts = split_key_path(path, file);
  toml::table* parent = parent_table(doc, parts, file, value.has_value());
  if (value) {
    parent->insert_or_assign(parts.back(), *value->get(0));
  } else if (parent) {
    parent->erase(parts.back());
  }
}

void collect_key_paths(const toml::table& t, const std::string& prefix,
                       std::vector<std::string>& out) {
  for (auto&& [k, node] : t) {
    const std::string path =
        prefix.empty() ? std::string(k.str()) : fmt::format("{}.{}", prefix, k.str());
    if (node.is_table()) {
      collect_key_paths(*node.as_table(), path, out);
    } else if (node.is_array_of_tables()) {
      // [[canopy]] sections by name: "canopy.main2.riser.mass_kg"; tables without names (a
      // `stages` list) by index: "canopy.main2.inflation.stages.1.start_s".
      const toml::array& arr = *node.as_array();
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const toml::table& element = *arr[i].as_table();
        const auto name =
            element.get("name") ? element.get("name")->value<std::string>() : std::nullopt;
        collect_key_paths(element, fmt::format("{}.{}", path, name.value_or(std::to_string(i))),
                          out);
      }
    } else {
      out.push_back(path);
    }
  }
}

}  // namespace prps::io
