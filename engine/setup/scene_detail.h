#pragma once
// Helpers shared by scene parsing and --set overrides (internal to engine/).
#include <toml++/toml.h>

#include <map>
#include <string>
#include <vector>

#include "engine/setup/scene.h"

namespace shatter::detail {

inline SourcePos pos_of(const toml::node& n, const std::string& file) {
  const auto& s = n.source();
  return SourcePos{file, static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
}

// Apply one "dotted.key=VALUE" override to `root`. Arrays of tables are addressed by
// index (bodies.0.mesh_size) or by the `name` of an element (bodies.glass.mesh_size).
void apply_override(toml::table& root, const std::string& assignment, const std::string& file);

// The scene's keys (engine/setup/scene_keys.cpp): the keys allowed in one kind of table, by its
// pattern ("time", "materials.*:elastic", "bodies[].refine[]", ...; null: any key, as in the
// table of material names), with the variant the table's model or type selects.
const std::vector<std::string>* keys_of(const std::string& pattern);
const std::vector<std::string>* keys_of(const std::string& pattern, const toml::table& t);
// Every kind of table and its keys (for the reference test, docs/reference.md).
const std::map<std::string, std::vector<std::string>>& table_keys();
// The pattern of table `key` inside a table of `pattern` (array elements add "[]").
std::string child_pattern(const std::string& pattern, const std::string& key);

// The known word nearest to `word` within a few edits, or "".
std::string nearest(const std::string& word, const std::vector<std::string>& known);
// "unknown key; did you mean K? (allowed here: ...)"
std::string unknown_key_message(const std::string& key, const std::vector<std::string>& allowed);
// "no WHAT named "NAME"; did you mean "N"? (known: ...)"
std::string unknown_name_message(const std::string& what, const std::string& name, const std::vector<std::string>& known);

// Every key of the scene against the lists, before any value is read: the first unknown key
// in document order, at its own line and column (SceneError).
void check_unknown_keys(const toml::table& root, const std::string& file);

}  // namespace shatter::detail
