#pragma once
// Edits of a parsed TOML document by dotted key path ("parachute.inflation.reef_ratio"): the one
// piece of code behind the Python Scenario's item assignment and the Monte Carlo dispersions, so
// both reach a key the same way and are validated by the same scenario reader afterwards.
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace prps::io {

/// One value for an edit, held as the single element of a TOML array so that values, arrays
/// and tables can all be copied and re-applied alike.
using ValueHolder = toml::array;

/// The parts of a dotted key path; throws ScenarioError naming `file` for an empty part.
std::vector<std::string> split_key_path(const std::string& path, const std::string& file);

/// The node at a dotted key path, or nullptr.
const toml::node* find_key_path(const toml::table& doc, const std::string& path);

/// Sets `path` to the held value (creating missing tables), or erases it when `value` is
/// nullopt. Throws ScenarioError naming `file` when a table on the way is a value.
void apply_edit(toml::table& doc, const std::string& path, const std::optional<ValueHolder>& value,
                const std::string& file);

/// Dotted paths of every value in `t` (tables are descended, arrays are values).
void collect_key_paths(const toml::table& t, const std::string& prefix,
                       std::vector<std::string>& out);

}  // namespace prps::io
