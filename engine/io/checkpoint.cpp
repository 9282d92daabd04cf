#include "engine/io/checkpoint.h"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "engine/core/fnv1a.h"
#include "engine/io/hdf5_file.h"
#include "engine/core/errors.h"
#include "engine/core/state_columns.h"

namespace shatter {

namespace {

template <class T>
hid_t mem_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, uint8_t>) return H5T_NATIVE_UINT8;
  if constexpr (std::is_same_v<T, uint32_t>) return H5T_NATIVE_UINT32;
  if constexpr (std::is_same_v<T, uint64_t>) return H5T_NATIVE_UINT64;
  if constexpr (std::is_same_v<T, bool>) return H5T_NATIVE_UINT8;
}

void write_raw(hid_t file, const std::string& path, hid_t type, const void* data, hsize_t n) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t ds = H5Dcreate2(file, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = ds >= 0 && n > 0 ? H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  H5Pclose(lcpl);
  if (ds < 0 || rc < 0) throw std::runtime_error("checkpoint: cannot write " + path);
}

hsize_t read_size(hid_t file, const std::string& path) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("checkpoint: missing " + path);
  hid_t space = H5Dget_space(ds);
  const hsize_t n = static_cast<hsize_t>(H5Sget_simple_extent_npoints(space));
  H5Sclose(space);
  H5Dclose(ds);
  return n;
}

void read_into(hid_t file, const std::string& path, hid_t type, void* out) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("checkpoint: missing " + path);
  const herr_t rc = H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
  H5Dclose(ds);
  if (rc < 0) throw std::runtime_error("checkpoint: cannot read " + path);
}

struct Writer {
  hid_t file;
  template <class T>
  void operator()(const std::string& name, std::vector<T>& v) const {
    write_raw(file, "/state/" + name, mem_type<T>(), v.data(), v.size());
  }
  template <class T>
  void operator()(const std::string& name, T& x) const {
    if constexpr (std::is_same_v<T, bool>) {
      const uint8_t b = x;
      write_raw(file, "/state/" + name, H5T_NATIVE_UINT8, &b, 1);
    } else {
      write_raw(file, "/state/" + name, mem_type<T>(), &x, 1);
    }
  }
};

struct Reader {
  hid_t file;
  template <class T>
  void operator()(const std::string& name, std::vector<T>& v, Shape shape) const {
    // A column this world does not have (allocated empty, as a flawless interior's where no
    // material has one) may be missing from a checkpoint written before the column existed, and
    // so may a column added later (Shape::added_later), which keeps its start.
    if ((v.empty() || shape.added_later) && H5Lexists(file, ("/state/" + name).c_str(), H5P_DEFAULT) <= 0) return;
    v.resize(read_size(file, "/state/" + name));
    if (!v.empty()) read_into(file, "/state/" + name, mem_type<T>(), v.data());
  }
  template <class T>
  void operator()(const std::string& name, T& x, Shape) const {
    if constexpr (std::is_same_v<T, bool>) {
      uint8_t b = 0;
      read_into(file, "/state/" + name, H5T_NATIVE_UINT8, &b);
      x = b != 0;
    } else {
      read_into(file, "/state/" + name, mem_type<T>(), &x);
    }
  }
};

// The mesh the state belongs to, as this build numbers it: FNV-1a 64 of the bytes of the nodes'
// reference positions and the triangles' node ids, in hex. Equal counts are not enough: another
// mesher's version, or a build that numbers the same nodes in another order, gives the same
// counts, and the state would be read onto the wrong nodes.
std::string mesh_fingerprint(const Model& m) {
  uint64_t h = kFnv1aStart;
  auto add = [&h](const auto& column) { h = fnv1a(h, column.data(), column.size() * sizeof(column[0])); };
  add(m.nodes.x0);
  add(m.nodes.y0);
  add(m.triangles.n0);
  add(m.triangles.n1);
  add(m.triangles.n2);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace

void write_checkpoint(const std::string& path, const World& w, const CheckpointInfo& info) {
  const Model& model = w.model;
  const std::string tmp = path + ".tmp";
  {
    H5File f = H5File::create(tmp);
    f.write_string("/scene", w.settings.scene_text, "text");
    f.group("/state");
    f.attr("/state", "series_samples", static_cast<int64_t>(info.series_samples));
    f.attr("/state", "frames", static_cast<int64_t>(info.frames));
    f.attr("/state", "end_sample", static_cast<int64_t>(info.end_sample));
    f.attr("/state", "end_frame", static_cast<int64_t>(info.end_frame));
    f.attr("/state", "result_file", info.result_file);
    f.attr("/state", "scene_file", w.settings.scene_file);
    f.attr("/state", "checkpoint_every", info.checkpoint_every);
    f.attr("/state", "nodes", static_cast<int64_t>(model.nodes.size()));
    f.attr("/state", "triangles", static_cast<int64_t>(model.triangles.size()));
    f.attr("/state", "joints", static_cast<int64_t>(model.joints.size()));
    f.attr("/state", "dt", model.dt);
    f.attr("/state", "mesh_fnv1a", mesh_fingerprint(model));
    State& s = const_cast<State&>(w.state);  // the visitor only reads here
    visit_state(s, Writer{f.id()});
    f.flush();
  }
  std::filesystem::rename(tmp, path);
}

CheckpointSource read_checkpoint_source(const std::string& path) {
  H5File f = H5File::open_read(path);
  CheckpointSource s;
  s.scene_text = f.read_string("/scene");
  s.scene_file = f.read_attr_string("/state", "scene_file");
  s.result_file = f.read_attr_string("/state", "result_file");
  s.checkpoint_every = f.read_attr_double("/state", "checkpoint_every");
  // A relative result path is relative to where the first run started; failing that, the
  // result is looked for beside the checkpoint (where the default checkpoint path puts it).
  namespace fs = std::filesystem;
  if (!fs::exists(s.result_file)) {
    const fs::path beside = fs::path(path).parent_path() / fs::path(s.result_file).filename();
    if (fs::exists(beside)) s.result_file = beside.string();
  }
  return s;
}

CheckpointInfo read_checkpoint(const std::string& path, const Model& model, State& state) {
  H5File f = H5File::open_read(path);
  const SourcePos where{path, 0, 0};
  int64_t nodes = 0, tris = 0, joints = 0, samples = 0, frames = 0;
  double dt = 0;
  auto read_i64 = [&](const char* name, int64_t& v) {
    hid_t a = H5Aopen_by_name(f.id(), "/state", name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0) throw std::runtime_error("checkpoint: missing attribute " + std::string(name));
    H5Aread(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
  };
  read_i64("nodes", nodes);
  read_i64("triangles", tris);
  read_i64("joints", joints);
  read_i64("series_samples", samples);
  read_i64("frames", frames);
  int64_t end_sample = 0, end_frame = 0;
  read_i64("end_sample", end_sample);
  read_i64("end_frame", end_frame);
  dt = f.read_attr_double("/state", "dt");
  if (static_cast<std::size_t>(nodes) != model.nodes.size() || static_cast<std::size_t>(tris) != model.triangles.size() ||
      static_cast<std::size_t>(joints) != model.joints.size() || dt != model.dt)
    throw SceneError(where, "--resume", "the checkpoint's mesh or time step differs from this build of the scene");
  // A checkpoint from before 2026-12-24 has no fingerprint; those builds number nodes as this one.
  const bool fingerprinted = H5Aexists_by_name(f.id(), "/state", "mesh_fnv1a", H5P_DEFAULT) > 0;
  if (fingerprinted && f.read_attr_string("/state", "mesh_fnv1a") != mesh_fingerprint(model))
    throw SceneError(where, "--resume", "the checkpoint's mesh (its nodes' places or numbering) differs from this "
                                        "build of the scene");
  visit_state_shaped(state, Reader{f.id()});
  // time.stop's watch in its first form: the probe's first and last force, without the end.
  if (state.release.size() == 2) state.release.push_back(std::numeric_limits<double>::quiet_NaN());
  state.contact.quiet.assign(state.contact.a.size(), 0);  // derived: each pair evaluates once
  CheckpointInfo info;
  info.series_samples = static_cast<uint64_t>(samples - end_sample);
  info.frames = static_cast<uint64_t>(frames - end_frame);
  info.result_file = f.read_attr_string("/state", "result_file");
  info.checkpoint_every = f.read_attr_double("/state", "checkpoint_every");
  return info;
}

}  // namespace shatter
