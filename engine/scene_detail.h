#pragma once
// Helpers shared by scene parsing and --set overrides (internal to engine/).
#include <toml++/toml.h>

#include <string>

#include "engine/scene.h"

namespace shatter::detail {

inline SourcePos pos_of(const toml::node& n, const std::string& file) {
  const auto& s = n.source();
  return SourcePos{file, static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
}

// Apply one "dotted.key=VALUE" override to `root`. Arrays of tables are addressed by
// index (bodies.0.mesh_size) or by the `name` of an element (bodies.glass.mesh_size).
void apply_override(toml::table& root, const std::string& assignment, const std::string& file);

}  // namespace shatter::detail
