#include "prps/io/toml_edit.hpp"

#include <fmt/format.h>

#include "prps/io/toml_reader.hpp"

namespace prps::io {

namespace {

// The table that holds the last part of `parts`, creating missing tables on the way when asked.
toml::table* parent_table(toml::table& doc, const std::vector<std::string>& parts,
                          const std::string& file, bool create) {
  toml::table* t = &doc;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (i ? "." : "") + parts[i];
    toml::node* next = t->get(parts[i]);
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
    node = node->is_table() ? node->as_table()->get(part) : nullptr;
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
    } else {
      out.push_back(path);
    }
  }
}

}  // namespace prps::io
