#include "editable_scenario.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "prps/io/toml_reader.hpp"

namespace prps::python {

namespace {

std::vector<std::string> split_path(const std::string& path, const std::string& file) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = path.find('.', begin);
    parts.push_back(path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (parts.back().empty()) {
      throw io::ScenarioError(
          fmt::format("{}: invalid key path '{}': expected names joined by '.'", file, path));
    }
    if (dot == std::string::npos) return parts;
    begin = dot + 1;
  }
}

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
      throw io::ScenarioError(fmt::format("{}: key '{}' is a value, not a table", file, walked));
    }
    t = next->as_table();
  }
  return t;
}

void apply(toml::table& doc, const std::string& path, const std::optional<ValueHolder>& value,
           const std::string& file) {
  const std::vector<std::string> parts = split_path(path, file);
  toml::table* parent = parent_table(doc, parts, file, value.has_value());
  if (value) {
    parent->insert_or_assign(parts.back(), *value->get(0));
  } else if (parent) {
    parent->erase(parts.back());
  }
}

void collect_keys(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (auto&& [k, node] : t) {
    const std::string path =
        prefix.empty() ? std::string(k.str()) : fmt::format("{}.{}", prefix, k.str());
    if (node.is_table()) {
      collect_keys(*node.as_table(), path, out);
    } else {
      out.push_back(path);
    }
  }
}

}  // namespace

EditableScenario::EditableScenario(std::string text, std::string name)
    : text_(std::move(text)), name_(std::move(name)) {}

EditableScenario EditableScenario::load(const std::string& path) {
  // The CLI's reader first, so a missing file or a syntax error reads exactly as in `prps run`.
  (void)io::parse_toml_file(path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  EditableScenario sc(text.str(), path);
  sc.rebuild({});
  return sc;
}

EditableScenario EditableScenario::from_toml(std::string text, std::string name) {
  EditableScenario sc(std::move(text), std::move(name));
  sc.rebuild({});
  return sc;
}

const toml::node* EditableScenario::find(const std::string& path) const {
  const toml::node* node = &doc_;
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

std::vector<EditableScenario::Edit> EditableScenario::with_edit(std::vector<Edit> edits,
                                                                Edit edit) const {
  std::erase_if(edits, [&edit](const Edit& e) {
    return e.path == edit.path || e.path.starts_with(edit.path + ".");
  });
  edits.push_back(std::move(edit));
  return edits;
}

void EditableScenario::set(std::vector<std::pair<std::string, ValueHolder>> values) {
  std::vector<Edit> edits = edits_;
  for (auto& [path, value] : values) edits = with_edit(std::move(edits), {path, std::move(value)});
  rebuild(std::move(edits));
}

void EditableScenario::erase(const std::string& path) {
  rebuild(with_edit(edits_, {path, std::nullopt}));
}

void EditableScenario::rebuild(std::vector<Edit> edits) {
  toml::table doc = io::parse_toml_text(text_, name_);
  for (const Edit& e : edits) apply(doc, e.path, e.value, name_);
  io::Scenario spec = io::scenario_from_table(doc, name_);
  doc_ = std::move(doc);
  spec_ = std::move(spec);
  edits_ = std::move(edits);
}

std::vector<std::string> EditableScenario::keys() const {
  std::vector<std::string> out;
  collect_keys(doc_, "", out);
  return out;
}

std::string EditableScenario::to_toml() const {
  std::ostringstream out;
  out << toml::toml_formatter{doc_} << "\n";
  return out.str();
}

}  // namespace prps::python
