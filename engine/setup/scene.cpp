#include "engine/setup/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "engine/core/subcycling.h"
#include "components/contact.h"
#include "components/sensors.h"
#include "engine/setup/scene_detail.h"

namespace shatter {

const std::vector<std::string>& known_frame_fields() {
  static const std::vector<std::string> fields{"nodes/position",     "nodes/velocity",
                                               "triangles/stress",   "triangles/max_principal_stress",
                                               "triangles/fragment", "joints/damage",
                                               "joints/broken"};
  return fields;
}

namespace {

using detail::pos_of;

// A TOML number as a double. toml++ declines to convert an integer that a double cannot hold
// exactly (beyond 2^53), so integers are converted here (found by the fuzzer).
double to_double(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.value<double>().value_or(std::nan(""));
}

// Reads one TOML table: every key must be listed as allowed, values are checked for type
// and range, and every error names the dotted path of the key.
class Reader {
 public:
  Reader(const toml::table& t, std::string path, const std::string& file, SourcePos fallback)
      : t_(t), path_(std::move(path)), file_(file), fallback_(std::move(fallback)) {}

  // Every key of the table among those of its kind (engine/setup/scene_keys.cpp); load_scene_text
  // checks the whole scene this way before reading, so here it is a guard for the reader.
  void allow(const std::string& pattern) const {
    const std::vector<std::string>* ok = detail::keys_of(pattern, t_);
    if (!ok) return;
    for (auto&& [k, v] : t_)
      if (std::find(ok->begin(), ok->end(), std::string(k.str())) == ok->end())
        throw SceneError(where(v), join(std::string(k.str())), detail::unknown_key_message(std::string(k.str()), *ok));
  }

  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  // Nodes without a source position were inserted by a --set override.
  SourcePos where(const toml::node& n) const {
    SourcePos p = pos_of(n, file_);
    return p.line > 0 ? p : SourcePos{file_ + " (--set)", 0, 0};
  }
  SourcePos here() const {
    SourcePos p = pos_of(t_, file_);
    return p.line > 0 ? p : fallback_;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    const toml::node* n = t_.get(key);
    throw SceneError(n ? where(*n) : here(), join(key), msg);
  }

  bool has(const char* key) const { return t_.get(key) != nullptr; }
  const toml::node* get(const char* key) const { return t_.get(key); }

  double number(const char* key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing required key (a number)");
    return as_number(*n, key);
  }
  double number(const char* key, double fallback) const {
    const toml::node* n = t_.get(key);
    return n ? as_number(*n, key) : fallback;
  }
  double positive(const char* key) const {
    double v = number(key);
    if (!(v > 0)) fail(key, "must be positive, got " + num(v));
    return v;
  }
  // A whole number from 0 to 2^53 (a seed); `note` follows the range in the message.
  uint64_t whole(const char* key, double fallback, const std::string& note = "") const {
    const double v = number(key, fallback);
    if (!(v >= 0 && v < 9007199254740992.0 && v == std::floor(v)))
      fail(key, "must be a whole number from 0 to 2^53" + note + ", got " + num(v));
    return static_cast<uint64_t>(v);
  }
  std::string string(const char* key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing required key (a string)");
    return as_string(*n, key);
  }
  std::string string(const char* key, const std::string& fallback) const {
    const toml::node* n = t_.get(key);
    return n ? as_string(*n, key) : fallback;
  }
  std::string choice(const char* key, std::initializer_list<const char*> options,
                     const std::string& fallback) const {
    std::string v = string(key, fallback);
    std::string list;
    std::vector<std::string> known;
    for (const char* o : options) {
      if (v == o) return v;
      list += (list.empty() ? "" : ", ") + std::string("\"") + o + "\"";
      known.emplace_back(o);
    }
    const std::string near = detail::nearest(v, known);
    fail(key, "\"" + v + "\" is not one of " + list + (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
  }
  Vec2 vec2(const char* key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing required key (an array [x, y])");
    return as_vec2(*n, join(key));
  }
  Vec2 as_vec2(const toml::node& n, const std::string& dotted) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      throw SceneError(where(n), dotted, "expected an array of two numbers [x, y]");
    Vec2 v{to_double((*a)[0]), to_double((*a)[1])};
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]))
      throw SceneError(where(n), dotted, "values must be finite");
    return v;
  }
  const toml::table& subtable(const char* key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing required table");
    if (!n->is_table()) fail(key, "expected a table, got " + type_name(*n));
    return *n->as_table();
  }

  static std::string num(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      default: return "a date or time";
    }
  }

 private:
  double as_number(const toml::node& n, const char* key) const {
    if (!n.is_number()) fail(key, "expected a number, got " + type_name(n));
    double v = to_double(n);
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  }
  std::string as_string(const toml::node& n, const char* key) const {
    if (!n.is_string()) fail(key, "expected a string, got " + type_name(n));
    return n.value<std::string>().value();
  }

  const toml::table& t_;
  std::string path_;
  const std::string& file_;
  SourcePos fallback_;
};

// Items of an array of tables, each checked to be a table.
std::vector<const toml::table*> tables_of(const Reader& parent, const char* key) {
  std::vector<const toml::table*> out;
  const toml::node* n = parent.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) parent.fail(key, "expected an array of tables ([[" + std::string(key) + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& el = (*a)[i];
    if (!el.is_table())
      throw SceneError(parent.where(el), parent.join(key) + "[" + std::to_string(i) + "]",
                       "expected a table");
    out.push_back(el.as_table());
  }
  return out;
}

std::string indexed(const char* key, std::size_t i) { return std::string(key) + "[" + std::to_string(i) + "]"; }

void read_time(const Reader& root, SceneSpec& s) {
  Reader t(root.subtable("time"), "time", s.file, root.here());
  t.allow("time");
  s.end_time = t.positive("end");
  s.safety = t.number("safety", 0.5);
  if (!(s.safety > 0 && s.safety <= 1)) t.fail("safety", "must lie in (0, 1], got " + Reader::num(s.safety));
  s.assembled_step = t.choice("step_bound", {"element", "assembled"}, "element") == "assembled";
  s.viscous_midpoint = t.choice("viscous", {"lagged", "midpoint"}, "lagged") == "midpoint";
  const uint64_t levels = t.whole("subcycling", 0);
  if (levels > static_cast<uint64_t>(kMaxSubcycling))
    t.fail("subcycling", "must be a level from 0 (none) to " + std::to_string(kMaxSubcycling) + " (steps of up to " +
                             std::to_string(1 << kMaxSubcycling) + " dt), got " + std::to_string(levels));
  s.subcycling = static_cast<int>(levels);
  if (const toml::node* n = t.get("dt")) {
    s.dt_pos = t.where(*n);
    if (n->is_string()) {
      if (n->value<std::string>().value() != "auto") t.fail("dt", "expected \"auto\" or a time step in seconds");
    } else if (n->is_number()) {
      s.dt_auto = false;
      s.dt = t.positive("dt");
    } else {
      t.fail("dt", "expected \"auto\" or a number, got " + Reader::type_name(*n));
    }
  }
  if (t.has("mass_scaling")) {
    Reader m(t.subtable("mass_scaling"), t.join("mass_scaling"), s.file, t.here());
    m.allow("time.mass_scaling");
    s.mass_scaling_pos = m.here();
    s.mass_scaling_step = m.positive("stable_step");
    s.mass_scaling_max = m.number("max_added_mass", 0.01);
    if (!(s.mass_scaling_max > 0)) m.fail("max_added_mass", "must be positive (a fraction of the total mass), got " +
                                                               Reader::num(s.mass_scaling_max));
  }
  if (t.has("stop")) {
    Reader r(t.subtable("stop"), t.join("stop"), s.file, t.here());
    r.allow("time.stop");
    s.stop_probe = r.string("probe");
    s.stop_pos = r.where(*r.get("probe"));  // the probe's name, checked once the probes are read
    s.stop_zero_for = r.positive("zero_for");
  }
}

void read_output(const Reader& root, SceneSpec& s) {
  s.output_file = "result.h5";
  s.fields = known_frame_fields();
  if (!root.has("output")) return;
  Reader o(root.subtable("output"), "output", s.file, root.here());
  o.allow("output");
  s.output_file = o.string("file", s.output_file);
  s.series_every = o.number("series_every", 0.0);
  s.frames_every = o.number("frames_every", 0.0);
  if (s.series_every < 0) o.fail("series_every", "must not be negative");
  if (s.frames_every < 0) o.fail("frames_every", "must not be negative");
  if (const toml::node* n = o.get("fields")) {
    const toml::array* a = n->as_array();
    if (!a) o.fail("fields", "expected an array of strings");
    s.fields.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      auto v = (*a)[i].value<std::string>();
      bool known = false;
      for (const auto& f : known_frame_fields()) known = known || (v && *v == f);
      if (!known) {
        std::string list;
        for (const auto& f : known_frame_fields()) list += (list.empty() ? "" : ", ") + f;
        throw SceneError(o.where((*a)[i]), "output.fields[" + std::to_string(i) + "]",
                         "unknown field (known: " + list + ")");
      }
      s.fields.push_back(*v);
    }
  }
}

// materials.NAME.fracture.strength: the drawn tensile strength (engine/setup/strength.h).
void read_strength(const Reader& f, const std::string& file, StrengthSpec& st) {
  Reader r(f.subtable("strength"), f.join("strength"), file, f.here());
  r.allow("materials.*.fracture.strength");
  st.present = true;
  st.pos = r.here();
  st.distribution = r.choice("distribution", {"weibull", "fixed"}, "weibull");
  st.flaws = r.choice("flaws", {"surface", "volume"}, "surface");
  if (st.distribution == "fixed") {
    // Every surface joint keeps tensile_strength: nothing is drawn, so nothing to draw with.
    for (const char* k : {"modulus", "scale", "reference", "seed"})
      if (r.has(k)) r.fail(k, "has no meaning with distribution = \"fixed\" (the surface joints keep tensile_strength)");
    if (st.flaws != "surface")
      r.fail("flaws", "distribution = \"fixed\" marks the joints at the surface; with \"volume\" every joint keeps "
                      "tensile_strength, which is the scene without this table");
  } else {
    st.modulus = r.positive("modulus");
    st.scale = r.positive("scale");
    st.reference = r.positive("reference");
    st.seed = r.whole("seed", 1.0);
  }
  st.interior = r.choice("interior", {"flawed", "flawless"}, "flawed");
  if (st.interior == "flawless" && st.flaws != "surface")
    r.fail("interior", "\"flawless\" needs flaws = \"surface\" (with \"volume\" every joint draws a flaw)");
}

void read_materials(const Reader& root, SceneSpec& s) {
  const toml::table& mats = root.subtable("materials");
  if (mats.empty()) root.fail("materials", "at least one material is needed");
  for (auto&& [k, v] : mats) {
    const std::string name(k.str());
    const std::string path = "materials." + name;
    if (!v.is_table()) throw SceneError(root.where(v), path, "expected a table");
    Reader m(*v.as_table(), path, s.file, root.where(v));
    MaterialSpec ms;
    ms.name = name;
    ms.pos = m.here();
    ms.model = m.choice("model", {"elastic", "mooney_rivlin", "rigid"}, "elastic");
    if (ms.model == "rigid")
      m.fail("model", "model \"rigid\" is part of the scene format but is not built yet in this version");
    ms.density = m.positive("density");
    if (ms.model == "elastic") {
      m.allow("materials.*:elastic");
      ms.young = m.positive("young");
      ms.poisson = m.number("poisson");
      if (!(ms.poisson > -1.0 && ms.poisson < 0.5))
        m.fail("poisson", "Poisson ratio must lie in (-1, 0.5), got " + Reader::num(ms.poisson));
      ms.idealisation = m.choice("idealisation", {"plane_stress", "plane_strain"}, "plane_stress");
    } else {
      // Decoupled Mooney-Rivlin (physics.md section 5); seed constants by default.
      m.allow("materials.*:mooney_rivlin");
      ms.mu1 = m.number("mu1", 5.212e6);
      ms.mu2 = m.number("mu2", -3.264e6);
      ms.k1 = m.has("k1") ? m.positive("k1") : 20e6;
      const double mu = ms.mu1 + ms.mu2;
      if (!(mu > 0)) m.fail(m.has("mu2") ? "mu2" : "mu1", "the small-strain shear modulus mu1 + mu2 must be positive, got " + Reader::num(mu));
      // Small-strain equivalents, used for damping and the time-step estimate.
      ms.young = 9 * ms.k1 * mu / (3 * ms.k1 + mu);
      ms.poisson = (3 * ms.k1 - 2 * mu) / (2 * (3 * ms.k1 + mu));
      ms.idealisation = m.choice("idealisation", {"plane_stress", "plane_strain"}, "plane_strain");
    }
    ms.damping = m.number("damping", 0.0);
    if (ms.damping < 0) m.fail("damping", "must not be negative");
    ms.failure_stress = m.has("failure_stress") ? m.positive("failure_stress") : 0.0;
    if (m.has("fracture")) {
      Reader f(m.subtable("fracture"), m.join("fracture"), s.file, m.here());
      f.allow("materials.*.fracture");
      FractureSpec& fs = ms.fracture;
      fs.present = true;
      fs.pos = f.here();
      f.choice("model", {"discrete_crack"}, "discrete_crack");
      fs.tensile_strength = f.positive("tensile_strength");
      fs.shear_strength = f.has("shear_strength") ? f.positive("shear_strength") : fs.tensile_strength;
      fs.fracture_energy = f.positive("fracture_energy");
      fs.fracture_energy_shear = f.has("fracture_energy_shear") ? f.positive("fracture_energy_shear") : fs.fracture_energy;
      fs.penalty = f.has("penalty") ? f.positive("penalty") : 0.0;  // 0: the law's default (crack::default_penalty)
      if (f.has("softening")) {
        Reader z(f.subtable("softening"), f.join("softening"), s.file, f.here());
        z.allow("materials.*.fracture.softening");
        fs.a = z.number("a", fs.a);
        fs.b = z.number("b", fs.b);
        fs.c = z.number("c", fs.c);
        if (std::abs(fs.a + fs.b) < 1e-12 || std::abs(1 - fs.a - fs.b) < 1e-12)
          z.fail("a", "a + b must differ from 0 and from 1 (the softening function divides by both)");
      }
      fs.softening_form = f.choice("softening_form", {"munjiza", "as_printed"}, "munjiza");
      fs.energy = f.choice("energy", {"exact", "y_geo"}, "exact");
      fs.pre_peak_share = f.number("pre_peak_share", fs.pre_peak_share);
      fs.shear_friction = f.number("shear_friction", 0.0);
      if (!(fs.shear_friction >= 0)) f.fail("shear_friction", "must not be negative, got " + Reader::num(fs.shear_friction));
      if (!(fs.pre_peak_share > 0 && fs.pre_peak_share < 1))
        f.fail("pre_peak_share", "must lie between 0 and 1 (the share of the fracture energy worked before the "
                                 "peak), got " + Reader::num(fs.pre_peak_share));
      if (f.has("strength")) read_strength(f, s.file, fs.strength);
    }
    s.materials.push_back(ms);
  }
}

void read_bodies(const Reader& root, SceneSpec& s, const std::string& scene_dir) {
  auto items = tables_of(root, "bodies");
  if (items.empty()) root.fail("bodies", "at least one [[bodies]] table is needed");
  std::set<std::string> names;
  for (std::size_t i = 0; i < items.size(); ++i) {
    Reader b(*items[i], indexed("bodies", i), s.file, root.here());
    b.allow("bodies[]");
    BodySpec bs;
    bs.pos = b.here();
    bs.name = b.string("name");
    if (!names.insert(bs.name).second) b.fail("name", "duplicate body name \"" + bs.name + "\"");
    const std::string mat = b.string("material");
    bool found = false;
    for (std::size_t m = 0; m < s.materials.size(); ++m)
      if (s.materials[m].name == mat) {
        bs.material = static_cast<uint32_t>(m);
        found = true;
      }
    if (!found) {
      std::vector<std::string> known;
      for (const auto& m : s.materials) known.push_back(m.name);
      b.fail("material", detail::unknown_name_message("material", mat, known) + " in [materials]");
    }
    bs.mesh_size = b.positive("mesh_size");
    bs.mesh_seed = b.whole("mesh_seed", 0.0, " (0: the mesh as Gmsh makes it)");
    bs.mesh_delaunay = b.choice("mesh_jitter", {"moves", "delaunay"}, "moves") == "delaunay";
    bs.mesh_altitude_floor = b.number("mesh_altitude_floor", 0.8);
    if (!(bs.mesh_altitude_floor >= 0 && bs.mesh_altitude_floor <= 1))
      b.fail("mesh_altitude_floor", "must lie in [0, 1] (a fraction of the Gmsh mesh's smallest altitude), got " +
                                        Reader::num(bs.mesh_altitude_floor));
    bs.mesh_jitter_within = b.number("mesh_jitter_within", 2.0);
    if (!(bs.mesh_jitter_within == 0 || bs.mesh_jitter_within >= 1))
      b.fail("mesh_jitter_within", "must be 0 (every node moves) or at least 1 (a multiple of the body's smallest node spacing), got " +
                                       Reader::num(bs.mesh_jitter_within));
    for (const char* key : {"mesh_altitude_floor", "mesh_jitter_within"})
      if (b.has(key) && !bs.mesh_delaunay) b.fail(key, "applies only with mesh_jitter = \"delaunay\"");
    if (b.has("velocity")) bs.velocity = b.vec2("velocity");
    s.velocity_pos.push_back(b.has("velocity") ? b.where(*b.get("velocity")) : b.here());

    Reader sh(b.subtable("shape"), b.join("shape"), s.file, b.here());
    ShapeSpec& shape = bs.shape;
    const std::string type = sh.choice("type", {"rectangle", "impactor", "polygon", "gmsh"}, "");
    if (type == "rectangle") {
      sh.allow("bodies[].shape:rectangle");
      shape.type = ShapeSpec::Type::rectangle;
      shape.min = sh.vec2("min");
      shape.max = sh.vec2("max");
      if (!(shape.max[0] > shape.min[0] && shape.max[1] > shape.min[1]))
        sh.fail("max", "max must exceed min in both x and y");
    } else if (type == "impactor") {
      sh.allow("bodies[].shape:impactor");
      shape.type = ShapeSpec::Type::impactor;
      shape.tip = sh.vec2("tip");
      shape.width = sh.positive("width");
      shape.height = sh.positive("height");
      shape.radius = sh.positive("radius");
      if (shape.width < 2 * shape.radius)
        sh.fail("width", "the width must be at least twice the head radius");
      if (shape.height <= shape.radius)
        sh.fail("height", "the total height must exceed the head radius");
    } else if (type == "polygon") {
      sh.allow("bodies[].shape:polygon");
      shape.type = ShapeSpec::Type::polygon;
      const toml::node* n = sh.get("points");
      if (!n) sh.fail("points", "missing required key (an array of [x, y])");
      const toml::array* a = n->as_array();
      if (!a || a->size() < 3) sh.fail("points", "expected at least three points [[x, y], ...]");
      for (std::size_t p = 0; p < a->size(); ++p)
        shape.points.push_back(sh.as_vec2((*a)[p], sh.join("points") + "[" + std::to_string(p) + "]"));
      double area2 = 0;
      for (std::size_t p = 0; p < shape.points.size(); ++p) {
        const Vec2& u = shape.points[p];
        const Vec2& w = shape.points[(p + 1) % shape.points.size()];
        area2 += u[0] * w[1] - w[0] * u[1];
      }
      if (std::abs(area2) <= 0) sh.fail("points", "the polygon has zero area");
    } else {
      sh.allow("bodies[].shape:gmsh");
      shape.type = ShapeSpec::Type::gmsh;
      std::filesystem::path f = sh.string("file");
      if (f.is_relative()) f = std::filesystem::path(scene_dir) / f;
      if (!std::filesystem::exists(f)) sh.fail("file", "mesh file not found: " + f.string());
      shape.file = f.string();
      shape.group = sh.string("group");
    }

    for (const toml::table* rt : tables_of(b, "refine")) {
      Reader r(*rt, b.join("refine"), s.file, b.here());
      r.allow("bodies[].refine[]");
      RefineSpec rs;
      rs.min = r.vec2("min");
      rs.max = r.vec2("max");
      rs.size = r.positive("size");
      rs.transition = r.has("transition") ? r.positive("transition") : 3.0 * bs.mesh_size;
      if (!(rs.max[0] > rs.min[0] && rs.max[1] > rs.min[1])) r.fail("max", "max must exceed min in both x and y");
      bs.refine.push_back(rs);
    }
    if (b.has("residual_stress")) {
      Reader r(b.subtable("residual_stress"), b.join("residual_stress"), s.file, b.here());
      r.allow("bodies[].residual_stress");
      bs.residual_pos = r.here();
      const bool mid = r.has("mid_plane_tension"), surf = r.has("surface_compression");
      if (mid == surf)
        r.fail(mid ? "surface_compression" : "mid_plane_tension",
               "give exactly one of mid_plane_tension or surface_compression (the surface compression is twice "
               "the mid-plane tension)");
      bs.residual_mid_tension = mid ? r.positive("mid_plane_tension") : 0.5 * r.positive("surface_compression");
      if (shape.type != ShapeSpec::Type::rectangle && shape.type != ShapeSpec::Type::polygon)
        b.fail("residual_stress", "a residual stress field needs a rectangle or polygon body (a ply along x, "
                                  "its thickness the body's extent in y)");
      if (!s.materials[bs.material].fracture.present)
        b.fail("residual_stress", "a residual stress field needs a cracking material ([materials." +
                                      s.materials[bs.material].name + ".fracture])");
      if (bs.residual_mid_tension >= s.materials[bs.material].fracture.tensile_strength)
        r.fail(mid ? "mid_plane_tension" : "surface_compression",
               "the mid-plane tension must stay below the glass strength (" +
                   std::to_string(s.materials[bs.material].fracture.tensile_strength) + " Pa), or the ply breaks at rest");
    }
    s.bodies.push_back(std::move(bs));
  }
}

std::vector<std::string> body_names(const SceneSpec& s) {
  std::vector<std::string> out;
  for (const auto& b : s.bodies) out.push_back(b.name);
  return out;
}

uint32_t body_by_name(const Reader& r, const char* key, const SceneSpec& s) {
  const std::string name = r.string(key);
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies[b].name == name) return static_cast<uint32_t>(b);
  r.fail(key, detail::unknown_name_message("body", name, body_names(s)));
}

void read_supports(const Reader& root, SceneSpec& s) {
  auto items = tables_of(root, "supports");
  for (std::size_t i = 0; i < items.size(); ++i) {
    Reader r(*items[i], indexed("supports", i), s.file, root.here());
    r.allow("supports[]");
    SupportSpec sp;
    sp.pos = r.here();
    sp.body = body_by_name(r, "body", s);
    sp.min = r.vec2("min");
    sp.max = r.vec2("max");
    if (!(sp.max[0] >= sp.min[0] && sp.max[1] >= sp.min[1])) r.fail("max", "max must not be below min");
    if (const toml::node* n = r.get("fix")) {
      const toml::array* a = n->as_array();
      if (!a || a->empty()) r.fail("fix", "expected a non-empty array of \"x\" and \"y\"");
      for (std::size_t c = 0; c < a->size(); ++c) {
        auto v = (*a)[c].value<std::string>();
        if (v && *v == "x") sp.fix_x = true;
        else if (v && *v == "y") sp.fix_y = true;
        else throw SceneError(r.where((*a)[c]), r.join("fix") + "[" + std::to_string(c) + "]", "expected \"x\" or \"y\"");
      }
    }
    if (r.has("velocity")) {
      sp.driven = true;
      sp.velocity = r.vec2("velocity");
      if (const toml::node* n = r.get("directions")) {
        const toml::array* a = n->as_array();
        if (!a || a->empty()) r.fail("directions", "expected a non-empty array of \"x\" and \"y\"");
        sp.drive_x = sp.drive_y = false;
        for (std::size_t c = 0; c < a->size(); ++c) {
          auto v = (*a)[c].value<std::string>();
          if (v && *v == "x") sp.drive_x = true;
          else if (v && *v == "y") sp.drive_y = true;
          else throw SceneError(r.where((*a)[c]), r.join("directions") + "[" + std::to_string(c) + "]", "expected \"x\" or \"y\"");
        }
      }
    } else if (r.has("directions")) {
      r.fail("directions", "directions applies to a prescribed velocity only");
    }
    if (sp.driven == (sp.fix_x || sp.fix_y))
      r.fail(sp.driven ? "velocity" : "fix", "a support needs exactly one of fix or velocity");
    if (r.has("until")) {
      if (!sp.driven) r.fail("until", "until applies to a prescribed velocity only");
      sp.until = r.positive("until");
    }
    s.supports.push_back(sp);
  }
}

void read_sensors(const Reader& root, SceneSpec& s) {
  auto items = tables_of(root, "sensors");
  std::set<std::string> names;
  for (std::size_t i = 0; i < items.size(); ++i) {
    Reader r(*items[i], indexed("sensors", i), s.file, root.here());
    r.allow("sensors[]");
    SensorSpec ss;
    ss.pos = r.here();
    ss.name = r.string("name");
    if (!names.insert(ss.name).second) r.fail("name", "duplicate sensor name \"" + ss.name + "\"");
    if (ss.name.find('/') != std::string::npos) r.fail("name", "a sensor name may not contain '/'");
    ss.point = r.vec2("point");
    ss.pos = r.where(*r.get("point"));
    const toml::node* n = r.get("quantities");
    if (!n) r.fail("quantities", "missing required key (an array of quantity names)");
    const toml::array* a = n->as_array();
    if (!a || a->empty()) r.fail("quantities", "expected a non-empty array of strings");
    for (std::size_t q = 0; q < a->size(); ++q) {
      auto v = (*a)[q].value<std::string>();
      const std::string w = v.value_or("");
      if (w == "stress") ss.quantities |= kStress;
      else if (w == "max_principal_stress") ss.quantities |= kMaxPrincipalStress;
      else if (w == "velocity") ss.quantities |= kVelocity;
      else if (w == "acceleration") ss.quantities |= kAcceleration;
      else
        throw SceneError(r.where((*a)[q]), r.join("quantities") + "[" + std::to_string(q) + "]",
                         "unknown quantity (known: stress, max_principal_stress, velocity, acceleration)");
    }
    s.sensors.push_back(ss);
  }
}

// The two bodies named by a table's `between = ["A", "B"]`.
// between = ["A", "B"]; with any_second, ["A", "*"] too (B = kAnyProbeBody: every other body).
std::pair<uint32_t, uint32_t> body_pair(const Reader& q, const SceneSpec& s, bool any_second = false) {
  const toml::node* n = q.get("between");
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a || a->size() != 2) q.fail("between", "expected two body names [\"A\", \"B\"]");
  uint32_t ids[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const auto name = (*a)[k].value<std::string>();
    if (k == 1 && any_second && name == std::string("*")) {
      ids[1] = kAnyProbeBody;
      break;
    }
    bool found = false;
    for (std::size_t b = 0; b < s.bodies.size(); ++b)
      if (name && s.bodies[b].name == *name) {
        ids[k] = static_cast<uint32_t>(b);
        found = true;
      }
    if (!found)
      throw SceneError(q.where((*a)[k]), q.join("between") + "[" + std::to_string(k) + "]",
                       detail::unknown_name_message("body", name.value_or("?"), body_names(s)));
  }
  return {ids[0], ids[1]};
}

// between = ["A", "B"], or ["A", "*"]: A against every other body.
// time.stop.probe names a contact_force probe of the scene.
void check_stop_probe(const SceneSpec& s) {
  std::vector<std::string> names;
  for (const auto& p : s.probes)
    if (p.kind == ProbeSpec::Kind::contact_force) {
      if (p.name == s.stop_probe) return;
      names.push_back(p.name);
    }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + ("\"" + n + "\"");
  const std::string near = detail::nearest(s.stop_probe, names);
  throw SceneError(s.stop_pos, "time.stop.probe",
                   "\"" + s.stop_probe + "\" is not a contact_force probe of this scene" +
                       (names.empty() ? std::string(" (it has none)") : " (it has " + list + ")") +
                       (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
}

void read_contact_probe(const Reader& q, const SceneSpec& s, ProbeSpec& ps) {
  for (const char* k : {"body", "above", "cutoff"})
    if (q.has(k)) q.fail(k, "belongs to a probe of kind = \"section_force\"; this one measures a contact force");
  if (!s.contact.present) q.fail("between", "a contact_force probe needs a [contact] table");
  std::tie(ps.a, ps.b) = body_pair(q, s, true);
}

void read_section_probe(const Reader& q, const SceneSpec& s, ProbeSpec& ps) {
  if (q.has("between")) q.fail("between", "a section_force probe names its body (body = \"NAME\"), not a pair");
  ps.kind = ProbeSpec::Kind::section_force;
  ps.body = body_by_name(q, "body", s);
  ps.above = q.number("above");
  if (q.has("cutoff")) {
    ps.cutoff = q.positive("cutoff");
    // The filter runs on the series samples: its cutoff must lie below their Nyquist frequency.
    if (s.series_every > 0 && !(ps.cutoff * s.series_every < 0.5))
      q.fail("cutoff", Reader::num(ps.cutoff) + " Hz is not below the series' Nyquist frequency 1 / (2 output.series_every) = " +
                           Reader::num(0.5 / s.series_every) + " Hz");
  }
}

void read_contact(const Reader& root, SceneSpec& s) {
  if (!root.has("contact")) return;
  Reader c(root.subtable("contact"), "contact", s.file, root.here());
  c.allow("contact");
  ContactSpec& cs = s.contact;
  cs.present = true;
  cs.pos = c.here();
  if (c.has("normal_penalty")) cs.normal_penalty = c.positive("normal_penalty");
  if (c.has("tangential_penalty")) cs.tangential_penalty = c.positive("tangential_penalty");
  cs.friction = c.number("friction", 0.0);
  if (cs.friction < 0) c.fail("friction", "must not be negative");
  if (c.has("buffer")) cs.buffer = c.positive("buffer");
  const toml::node* p = c.get("pairs");
  if (!p || (p->is_string() && p->value<std::string>().value() == "all")) return;
  const toml::array* a = p->as_array();
  if (!a) c.fail("pairs", "expected \"all\" or an array of body pairs [[\"A\", \"B\"], ...]");
  cs.all = false;
  auto body = [&](const toml::node& n, const std::string& key) -> uint32_t {
    const auto name = n.value<std::string>();
    for (std::size_t b = 0; b < s.bodies.size(); ++b)
      if (name && s.bodies[b].name == *name) return static_cast<uint32_t>(b);
    throw SceneError(c.where(n), key, detail::unknown_name_message("body", name.value_or("?"), body_names(s)));
  };
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string key = "contact.pairs[" + std::to_string(i) + "]";
    const toml::node& el = (*a)[i];
    ContactPairSpec ps;
    const toml::array* names = el.as_array();
    if (const toml::table* t = el.as_table()) {
      Reader e(*t, key, s.file, c.where(el));
      e.allow("contact.pairs[]");
      if (!e.has("between")) e.fail("between", "missing required key (two body names)");
      names = e.get("between")->as_array();
      if (e.has("normal_penalty")) ps.normal_penalty = e.positive("normal_penalty");
      if (e.has("tangential_penalty")) ps.tangential_penalty = e.positive("tangential_penalty");
      if (e.has("friction")) {
        ps.friction = e.number("friction");
        if (ps.friction < 0) e.fail("friction", "must not be negative");
      }
    }
    if (!names || names->size() != 2) throw SceneError(c.where(el), key, "expected two body names [\"A\", \"B\"]");
    ps.a = body((*names)[0], key);
    ps.b = body((*names)[1], key);
    if (ps.a > ps.b) std::swap(ps.a, ps.b);
    cs.pairs.push_back(ps);
  }
}

}  // namespace

SceneSpec load_scene_text(const std::string& text, const std::string& file,
                          const std::vector<std::string>& overrides) {
  SceneSpec s;
  s.file = file;
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw SceneError(SourcePos{file, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)},
                     "", std::string("TOML syntax: ") + std::string(e.description()));
  }
  for (const auto& o : overrides) detail::apply_override(root, o, file);
  if (overrides.empty()) {
    s.text = text;
  } else {
    std::ostringstream os;
    os << root << '\n';
    s.text = os.str();
  }

  detail::check_unknown_keys(root, file);
  Reader r(root, "", file, SourcePos{file, 1, 1});
  r.allow("");
  const std::string scene_dir = std::filesystem::path(file).parent_path().string();
  read_time(r, s);
  read_output(r, s);
  read_materials(r, s);
  read_bodies(r, s, scene_dir.empty() ? "." : scene_dir);
  read_supports(r, s);
  read_sensors(r, s);
  read_contact(r, s);
  {
    auto items = tables_of(r, "interfaces");
    for (std::size_t i = 0; i < items.size(); ++i) {
      Reader q(*items[i], indexed("interfaces", i), s.file, r.here());
      q.allow("interfaces[]");
      InterfaceSpec is;
      is.pos = q.here();
      q.choice("model", {"xu_needleman"}, "xu_needleman");
      std::tie(is.a, is.b) = body_pair(q, s);
      if (is.a == is.b) q.fail("between", "an interface joins two different bodies");
      for (int k = 0; k < 2; ++k)
        if (s.bodies[k == 0 ? is.a : is.b].shape.type == ShapeSpec::Type::gmsh)
          q.fail("between", "interfaces with Gmsh-imported bodies are not supported (mesh them from shapes)");
      is.normal_strength = q.positive("normal_strength");
      is.shear_strength = q.positive("shear_strength");
      is.g1c = q.positive("g1c");
      is.g2c = q.positive("g2c");
      for (const char* key : {"plastic_limit_normal", "plastic_limit_shear"}) {
        const toml::node* v = q.get(key);
        double& out = std::string(key) == "plastic_limit_normal" ? is.plastic_limit_normal : is.plastic_limit_shear;
        if (!v || (v->is_string() && v->value<std::string>().value() == "auto")) continue;
        if (!v->is_number()) q.fail(key, "expected \"auto\" or a length in metres");
        out = q.positive(key);
      }
      if (q.has("compression_penalty")) is.compression_penalty = q.positive("compression_penalty");
      s.interfaces.push_back(is);
    }
  }
  {
    auto items = tables_of(r, "probes");
    std::set<std::string> names;
    for (std::size_t i = 0; i < items.size(); ++i) {
      Reader q(*items[i], indexed("probes", i), s.file, r.here());
      q.allow("probes[]");
      ProbeSpec ps;
      ps.pos = q.here();
      ps.name = q.string("name");
      if (!names.insert(ps.name).second) q.fail("name", "duplicate probe name \"" + ps.name + "\"");
      if (q.choice("kind", {"contact_force", "section_force"}, "contact_force") == "section_force") {
        read_section_probe(q, s, ps);
      } else {
        read_contact_probe(q, s, ps);
      }
      s.probes.push_back(ps);
    }
  }
  if (!s.stop_probe.empty()) check_stop_probe(s);
  if (r.has("gravity")) {
    Reader g(r.subtable("gravity"), "gravity", s.file, r.here());
    g.allow("gravity");
    s.gravity = g.vec2("acceleration");
  }
  return s;
}

namespace {
std::string show(const toml::node* n) {
  if (!n) return "absent";
  if (n->is_floating_point()) {  // the shortest text that reads back as the same double
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, n->value<double>().value());
    return std::string(buf, r.ptr);
  }
  std::ostringstream os;
  if (n->as_table()) os << "a table";
  else if (const auto* a = n->as_array()) os << *a;
  else n->visit([&](auto&& v) { os << v; });
  return os.str();
}

bool same_leaf(const toml::node& a, const toml::node& b) {
  if (a.is_number() && b.is_number()) return to_double(a) == to_double(b);  // 1 and 1.0 are one value
  if (a.type() != b.type()) return false;
  if (a.is_string()) return a.value<std::string>() == b.value<std::string>();
  if (a.is_boolean()) return a.value<bool>() == b.value<bool>();
  return show(&a) == show(&b);
}

// Where two trees first differ: the dotted path and the two nodes there (null: absent).
struct Difference {
  bool found = false;
  std::string path;
  const toml::node *a = nullptr, *b = nullptr;
};

// The first differing key of two tables (in the order of the first, then keys only in the second).
Difference first_difference(const toml::node* a, const toml::node* b, const std::string& path) {
  static const std::set<std::string> may_change{"time.end", "output.file", "output.series_every", "output.frames_every"};
  if (may_change.count(path)) return {};
  auto key = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  const toml::table* ta = a ? a->as_table() : nullptr;
  const toml::table* tb = b ? b->as_table() : nullptr;
  if (ta && tb) {
    for (auto&& [k, v] : *ta)
      if (Difference d = first_difference(&v, tb->get(k.str()), key(std::string(k.str()))); d.found) return d;
    for (auto&& [k, v] : *tb)
      if (!ta->get(k.str()))
        if (Difference d = first_difference(nullptr, &v, key(std::string(k.str()))); d.found) return d;
    return {};
  }
  const toml::array* aa = a ? a->as_array() : nullptr;
  const toml::array* ab = b ? b->as_array() : nullptr;
  if (aa && ab && aa->size() == ab->size()) {
    for (std::size_t i = 0; i < aa->size(); ++i)
      if (Difference d = first_difference(aa->get(i), ab->get(i), path + "[" + std::to_string(i) + "]"); d.found)
        return d;
    return {};
  }
  if (!a && !b) return {};
  if (a && b && same_leaf(*a, *b)) return {};
  return {true, path.empty() ? "(scene)" : path, a, b};
}
}  // namespace

std::string physics_difference(const std::string& first, const std::string& second, const std::string& first_name,
                               const std::string& second_name) {
  toml::table a, b;
  try {
    a = toml::parse(first);
    b = toml::parse(second);
  } catch (const toml::parse_error&) {
    return "(scene): the text does not parse";
  }
  const Difference d = first_difference(&a, &b, "");
  if (!d.found) return {};
  return d.path + " differs: " + show(d.a) + " in " + first_name + ", " + show(d.b) + " in " + second_name;
}

MemoryEstimate estimate_memory(const SceneSpec& spec) {
  MemoryEstimate e;
  for (const auto& b : spec.bodies) {
    const ShapeSpec& sh = b.shape;
    double area = 0;
    switch (sh.type) {
      case ShapeSpec::Type::rectangle: area = (sh.max[0] - sh.min[0]) * (sh.max[1] - sh.min[1]); break;
      case ShapeSpec::Type::impactor: area = sh.width * (sh.height - sh.radius) + 0.5 * M_PI * sh.radius * sh.radius; break;
      case ShapeSpec::Type::polygon:
        for (std::size_t i = 0; i < sh.points.size(); ++i) {
          const Vec2& u = sh.points[i];
          const Vec2& w = sh.points[(i + 1) % sh.points.size()];
          area += 0.5 * (u[0] * w[1] - w[0] * u[1]);
        }
        area = std::abs(area);
        break;
      case ShapeSpec::Type::gmsh: area = 0; break;  // the file's mesh is what it is
    }
    double tri = area / (0.433 * b.mesh_size * b.mesh_size);
    for (const auto& r : b.refine) {
      const double box = (r.max[0] - r.min[0]) * (r.max[1] - r.min[1]);
      tri += std::min(box, area) / (0.433 * r.size * r.size);
      // The transition layer around the box, at the geometric mean of the two sizes.
      const double layer = 2.0 * ((r.max[0] - r.min[0]) + (r.max[1] - r.min[1])) * r.transition;
      tri += std::min(layer, area) / (0.433 * r.size * b.mesh_size);
    }
    const bool cracks = spec.materials[b.material].fracture.present;
    e.triangles += tri;
    e.bytes += tri * (cracks ? 900.0 : 300.0);
  }
  return e;
}

void check_memory(const SceneSpec& spec, double limit) {
  if (limit <= 0) {
    const double pages = static_cast<double>(sysconf(_SC_PHYS_PAGES)), page = static_cast<double>(sysconf(_SC_PAGE_SIZE));
    limit = 0.8 * pages * page;
  }
  const MemoryEstimate e = estimate_memory(spec);
  if (e.bytes > limit) {
    std::ostringstream os;
    os.precision(3);
    os << "the scene would need about " << e.bytes / 1073741824.0 << " GiB (" << e.triangles
       << " triangles), more than the " << limit / 1073741824.0 << " GiB allowed on this machine; coarsen mesh_size or the refinement boxes";
    throw SceneError(spec.bodies.empty() ? SourcePos{spec.file, 1, 1} : spec.bodies.front().pos, "bodies", os.str());
  }
}

namespace {
void collect_keys(const toml::node& n, const std::string& path, const std::string& name, std::vector<std::string>& out) {
  if (const toml::table* t = n.as_table()) {
    for (auto&& [k, v] : *t) {
      const std::string p = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
      if (k.str() == name && !v.is_table() && !v.is_array()) out.push_back(p);
      collect_keys(v, p, name, out);
    }
  } else if (const toml::array* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) collect_keys(*a->get(i), path + "." + std::to_string(i), name, out);
  }
}
}  // namespace

std::vector<std::string> keys_named(const std::string& text, const std::string& name) {
  std::vector<std::string> out;
  collect_keys(toml::parse(text), "", name, out);
  return out;
}

SceneSpec load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(SourcePos{path, 0, 0}, "", "cannot open the scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_scene_text(ss.str(), path, overrides);
}

}  // namespace shatter
