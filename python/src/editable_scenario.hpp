#pragma once
// A scenario as the Python API edits it: the TOML document, a list of edits by dotted key path,
// and the validated spec. Every edit re-runs the same validation as `prps run`, so a Python user
// gets exactly the CLI's checks and messages, and the spec is valid at all times.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "prps/io/scenario.hpp"
#include "prps/io/toml_edit.hpp"

namespace prps::python {

/// One value for an edit (io/toml_edit.hpp: a one-element TOML array).
using ValueHolder = io::ValueHolder;

class EditableScenario {
 public:
  /// Reads and validates a file as `prps run` does (same messages, the path as given names it).
  static EditableScenario load(const std::string& path);
  /// Parses and validates TOML text; `name` stands for the file in messages.
  static EditableScenario from_toml(std::string text, std::string name);

  const io::Scenario& spec() const { return spec_; }
  const toml::table& document() const { return doc_; }
  const std::string& source() const { return name_; }

  /// The node at a dotted key path, or nullptr.
  const toml::node* find(const std::string& path) const;
  /// Sets each path to its value (creating missing tables) and validates once. Throws
  /// io::ScenarioError with the validation's message and leaves the scenario unchanged.
  void set(std::vector<std::pair<std::string, ValueHolder>> values);
  /// Removes a key (its default applies again); validates like set.
  void erase(const std::string& path);

  /// Dotted paths of every value in the document (tables are descended, arrays are values).
  std::vector<std::string> keys() const;
  /// The current document as TOML text.
  std::string to_toml() const;

 private:
  struct Edit {
    std::string path;
    std::optional<ValueHolder> value;  // nullopt: erase
  };

  EditableScenario(std::string text, std::string name);
  /// Re-parses the original text (so untouched keys keep their line numbers in messages),
  /// applies `edits` in order and validates; commits only when all of that succeeds.
  void rebuild(std::vector<Edit> edits);
  /// Appends `edit`, dropping earlier edits it overrides (the same path or a path below it).
  std::vector<Edit> with_edit(std::vector<Edit> edits, Edit edit) const;

  std::string text_;
  std::string name_;
  std::vector<Edit> edits_;
  toml::table doc_;
  io::Scenario spec_;
};

}  // namespace prps::python
