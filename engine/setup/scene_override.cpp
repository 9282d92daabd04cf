#include <algorithm>
#include <charconv>
#include <sstream>
#include <vector>

#include "engine/setup/scene_detail.h"

namespace shatter::detail {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  parts.push_back(cur);
  return parts;
}

bool parse_index(const std::string& s, std::size_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

// An element of an array of tables by index or by its `name`; the error lists the names.
toml::node* element(toml::array& a, const std::string& p, const SourcePos& cli, const std::string& key) {
  std::size_t idx = 0;
  if (parse_index(p, idx)) {
    if (toml::node* n = a.get(idx)) return n;
    throw SceneError(cli, key, "no element " + p + " in this array (it has " + std::to_string(a.size()) + ")");
  }
  std::vector<std::string> names;
  for (auto& el : a)
    if (auto* et = el.as_table())
      if (auto n = (*et)["name"].value<std::string>()) {
        if (*n == p) return &el;
        names.push_back(*n);
      }
  throw SceneError(cli, key, unknown_name_message("element", p, names) + " in this array (or give its index)");
}

}  // namespace

void apply_override(toml::table& root, const std::string& assignment, const std::string& file) {
  const SourcePos cli{file + " (--set " + assignment + ")", 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(cli, assignment, "an override must read KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  const auto parts = split_path(key);
  for (const auto& p : parts)
    if (p.empty()) throw SceneError(cli, key, "empty component in the dotted key");

  // The value: TOML if it parses as one (numbers, booleans, arrays, quoted strings),
  // otherwise the raw text as a string (so --set output.file=a.h5 works unquoted).
  toml::table holder;
  try {
    holder = toml::parse("v = " + value_text);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", value_text);
  }
  toml::node* value = holder.get("v");

  // Each key along the path is checked against the scene's keys (engine/setup/scene_keys.cpp) as
  // the path descends, so that a misspelt key is named here rather than added.
  toml::node* cur = &root;
  std::string pattern;
  auto check_key = [&](const toml::table& t, const std::string& k) {
    const std::vector<std::string>* ok = keys_of(pattern, t);
    if (ok && std::find(ok->begin(), ok->end(), k) == ok->end())
      throw SceneError(cli, key, (k == parts.back() ? "" : "'" + k + "': ") + unknown_key_message(k, *ok));
  };
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (auto* t = cur->as_table()) {
      check_key(*t, p);
      toml::node* next = t->get(p);
      if (!next) {
        t->insert(p, toml::table{});
        next = t->get(p);
      }
      cur = next;
      pattern = child_pattern(pattern, p);
    } else if (auto* a = cur->as_array()) {
      cur = element(*a, p, cli, key);
      pattern += "[]";
    } else {
      throw SceneError(cli, key, "'" + p + "' is not a table or an array");
    }
  }
  const std::string& last = parts.back();
  if (auto* t = cur->as_table()) {
    check_key(*t, last);
    t->insert_or_assign(last, *value);
  } else if (auto* a = cur->as_array()) {
    std::size_t idx = 0;
    if (!parse_index(last, idx) || idx >= a->size())
      throw SceneError(cli, key, "array index '" + last + "' out of range");
    a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(idx), *value);
  } else {
    throw SceneError(cli, key, "cannot set a key inside a value");
  }
}

}  // namespace shatter::detail
