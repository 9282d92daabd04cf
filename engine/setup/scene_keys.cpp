// The scene's keys, one list per kind of table, and the checks built on them: unknown keys
// first, with the nearest known key, for the file and for --set paths alike.
#include <algorithm>
#include <map>

#include "engine/setup/scene_detail.h"

namespace shatter::detail {

// Kinds of table: a dotted pattern where `*` stands for a name (materials.NAME) and `[]` for
// the elements of an array of tables; `:V` a variant chosen by the table's model or type.
const std::map<std::string, std::vector<std::string>>& table_keys() {
  static const std::map<std::string, std::vector<std::string>> keys{
      {"", {"time", "output", "materials", "bodies", "interfaces", "contact", "supports", "sensors", "probes", "gravity"}},
      {"time", {"end", "dt", "safety", "step_bound", "viscous", "subcycling", "mass_scaling", "stop"}},
      {"time.stop", {"probe", "zero_for"}},
      {"time.mass_scaling", {"stable_step", "max_added_mass"}},
      {"output", {"file", "series_every", "frames_every", "fields"}},
      {"materials.*:elastic",
       {"model", "density", "young", "poisson", "idealisation", "damping", "failure_stress", "fracture"}},
      {"materials.*:mooney_rivlin", {"model", "density", "mu1", "mu2", "k1", "idealisation", "damping", "failure_stress"}},
      {"materials.*.fracture",
       {"model", "tensile_strength", "shear_strength", "fracture_energy", "fracture_energy_shear", "penalty", "softening",
        "softening_form", "energy", "pre_peak_share", "shear_friction", "strength"}},
      {"materials.*.fracture.strength", {"distribution", "modulus", "scale", "flaws", "reference", "seed", "interior"}},
      {"materials.*.fracture.softening", {"a", "b", "c"}},
      {"bodies[]", {"name", "material", "mesh_size", "mesh_seed", "mesh_jitter", "mesh_altitude_floor", "mesh_jitter_within", "velocity", "shape", "refine", "residual_stress"}},
      {"bodies[].shape:rectangle", {"type", "min", "max"}},
      {"bodies[].shape:impactor", {"type", "tip", "width", "height", "radius"}},
      {"bodies[].shape:polygon", {"type", "points"}},
      {"bodies[].shape:gmsh", {"type", "file", "group"}},
      {"bodies[].refine[]", {"min", "max", "size", "transition"}},
      {"bodies[].residual_stress", {"mid_plane_tension", "surface_compression"}},
      {"supports[]", {"body", "min", "max", "fix", "velocity", "directions", "until"}},
      {"sensors[]", {"name", "point", "quantities"}},
      {"contact", {"normal_penalty", "tangential_penalty", "friction", "buffer", "pairs"}},
      {"contact.pairs[]", {"between", "normal_penalty", "tangential_penalty", "friction"}},
      {"interfaces[]",
       {"between", "model", "normal_strength", "shear_strength", "g1c", "g2c", "plastic_limit_normal",
        "plastic_limit_shear", "compression_penalty"}},
      {"probes[]", {"name", "kind", "between", "body", "above", "cutoff"}},
      {"gravity", {"acceleration"}},
  };
  return keys;
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string list(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// The variant a table's own model or type selects (materials default to elastic).
std::string variant(const std::string& pattern, const toml::table& t) {
  for (const char* k : {"model", "type"})
    if (auto v = t[k].value<std::string>()) return pattern + ":" + *v;
  return pattern == "materials.*" ? pattern + ":elastic" : pattern;
}

void check_table(const toml::table& t, const std::string& pattern, const std::string& path, const std::string& file) {
  const std::vector<std::string>* keys = keys_of(pattern, t);
  for (auto&& [k, v] : t) {
    const std::string key(k.str()), dotted = path.empty() ? key : path + "." + key;
    if (keys && std::find(keys->begin(), keys->end(), key) == keys->end()) {
      SourcePos p = pos_of(v, file);
      if (k.source().begin.line > 0) p = {file, static_cast<int>(k.source().begin.line), static_cast<int>(k.source().begin.column)};
      if (p.line == 0) p = SourcePos{file + " (--set)", 0, 0};
      throw SceneError(p, dotted, unknown_key_message(key, *keys));
    }
    const std::string child = child_pattern(pattern, key);
    if (const toml::table* sub = v.as_table()) check_table(*sub, child, dotted, file);
    if (const toml::array* a = v.as_array())
      for (std::size_t i = 0; i < a->size(); ++i)
        if (const toml::table* el = (*a)[i].as_table())
          check_table(*el, child + "[]", dotted + "[" + std::to_string(i) + "]", file);
  }
}
}  // namespace

const std::vector<std::string>* keys_of(const std::string& pattern) {
  const auto& all = table_keys();
  const auto it = all.find(pattern);
  return it == all.end() ? nullptr : &it->second;
}

const std::vector<std::string>* keys_of(const std::string& pattern, const toml::table& t) {
  if (const auto* k = keys_of(pattern)) return k;
  return keys_of(variant(pattern, t));
}

std::string child_pattern(const std::string& pattern, const std::string& key) {
  if (pattern == "materials") return "materials.*";
  return pattern.empty() ? key : pattern + "." + key;
}

std::string nearest(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& k : known)
    if (const std::size_t d = edit_distance(word, k); d < best_d) {
      best = k;
      best_d = d;
    }
  return best;
}

std::string unknown_key_message(const std::string& key, const std::vector<std::string>& allowed) {
  const std::string near = nearest(key, allowed);
  return "unknown key" + (near.empty() ? std::string() : "; did you mean " + near + "?") + " (allowed here: " +
         list(allowed) + ")";
}

std::string unknown_name_message(const std::string& what, const std::string& name,
                                 const std::vector<std::string>& known) {
  const std::string near = nearest(name, known);
  return "no " + what + " named \"" + name + "\"" + (near.empty() ? std::string() : "; did you mean \"" + near + "\"?") +
         " (known: " + (known.empty() ? std::string("none") : list(known)) + ")";
}

void check_unknown_keys(const toml::table& root, const std::string& file) { check_table(root, "", "", file); }

}  // namespace shatter::detail
