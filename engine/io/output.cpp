#include "engine/io/output.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "gitinfo.h"
#include "systems/fracture_update/fracture_update.h"
#include "systems/lanes/kernels.h"

namespace shatter {

namespace {
bool has_field(const std::vector<std::string>& f, const char* name) {
  return std::find(f.begin(), f.end(), name) != f.end();
}
std::string frame_group(std::size_t i) { return fmt::format("/frames/{:06d}", i); }
}  // namespace

std::string ResultWriter::xdmf_path(const std::string& h5_path) {
  std::filesystem::path p(h5_path);
  p.replace_extension(".xdmf");
  return p.string();
}

ResultWriter::ResultWriter(const World& w, const std::string& path, const RunMeta& meta)
    : path_(path), file_(H5File::create(path)), fields_(w.settings.output.fields) {
  const Model& model = w.model;
  const MassScalingReport& ms = w.report.mass_scaling;
  const auto& N = model.nodes;
  const auto& T = model.triangles;
  n_nodes_ = N.size();
  n_tri_ = T.size();

  file_.group("/meta");
  file_.attr("/meta", "shatter_version", std::string(SHATTER_VERSION));
  file_.attr("/meta", "git_revision", std::string(SHATTER_GIT_REVISION));
  file_.attr("/meta", "git_dirty", static_cast<int64_t>(SHATTER_GIT_DIRTY ? 1 : 0));
  file_.attr("/meta", "build_type", std::string(SHATTER_BUILD_TYPE));
  file_.attr("/meta", "threads", static_cast<int64_t>(meta.threads));
  file_.attr("/meta", "lanes", static_cast<int64_t>(lane_width(Lanes::widest)));  // systems/lanes/kernels.h
  file_.attr("/meta", "dt", model.dt);
  file_.attr("/meta", "dt_stable", model.dt_stable);
  if (ms.stable_step > 0) {  // engine/setup/mass_scaling.h
    file_.attr("/meta", "mass_scaling_stable_step", ms.stable_step);
    file_.attr("/meta", "mass_scaling_added_mass", ms.added_mass);
    file_.attr("/meta", "mass_scaling_total_mass", ms.total_mass);
    file_.attr("/meta", "mass_scaling_triangles", static_cast<int64_t>(ms.triangles));
  }
  file_.attr("/meta", "start_time", meta.start_time);
  file_.attr("/meta", "command_line", meta.command_line);
  file_.attr("/meta", "scene_file", w.settings.scene_file);
  file_.write_string("/meta/scene", w.settings.scene_text, "text");

  std::vector<double> xy(2 * n_nodes_);
  for (std::size_t k = 0; k < n_nodes_; ++k) {
    xy[2 * k] = N.x0[k];
    xy[2 * k + 1] = N.y0[k];
  }
  file_.write("/mesh/nodes", xy, {n_nodes_, 2}, "m");
  std::vector<uint32_t> tri(3 * n_tri_);
  for (std::size_t t = 0; t < n_tri_; ++t) {
    tri[3 * t] = T.n0[t];
    tri[3 * t + 1] = T.n1[t];
    tri[3 * t + 2] = T.n2[t];
  }
  file_.write("/mesh/triangles", tri, {n_tri_, 3}, "1");
  file_.write("/mesh/triangle_material", T.material, {n_tri_}, "1");
  file_.write("/mesh/triangle_body", T.body, {n_tri_}, "1");
  file_.write("/mesh/node_body", N.body, {n_nodes_}, "1");
  if (!T.mass_scale.empty()) file_.write("/mesh/triangle_mass_scale", T.mass_scale, {n_tri_}, "1");
  std::string bodies, materials;
  for (const auto& b : model.bodies.name) bodies += (bodies.empty() ? "" : ",") + b;
  for (const auto& m : model.materials.name) materials += (materials.empty() ? "" : ",") + m;
  file_.attr("/mesh", "body_names", bodies);
  file_.attr("/mesh", "material_names", materials);
  n_joints_ = model.joints.size();
  if (n_joints_) {
    std::vector<uint32_t> jn(4 * n_joints_);
    for (std::size_t j = 0; j < n_joints_; ++j) {
      jn[4 * j] = model.joints.i0[j];
      jn[4 * j + 1] = model.joints.i1[j];
      jn[4 * j + 2] = model.joints.j0[j];
      jn[4 * j + 3] = model.joints.j1[j];
    }
    file_.write("/mesh/joints", jn, {n_joints_, 4}, "1");
    file_.write("/mesh/joint_material", model.joints.material, {n_joints_}, "1");
    std::vector<uint32_t> law(n_joints_, 0);  // 0 = discrete_crack, 1 = xu_needleman
    for (uint32_t j = model.xn_begin; j < model.xn_end; ++j) law[j] = 1;
    file_.write("/mesh/joint_law", law, {n_joints_}, "1");
    file_.attr("/mesh/joint_law", "names", std::string("0=discrete_crack,1=xu_needleman"));
    if (!model.joints.flaw_share.empty()) {  // a material draws its strength (engine/setup/strength.h)
      file_.write("/mesh/joint_tensile_strength", model.joints.f_t, {n_joints_}, "Pa");
      file_.write("/mesh/joint_shear_strength", model.joints.f_s, {n_joints_}, "Pa");
      file_.write("/mesh/joint_flaw_share", model.joints.flaw_share, {n_joints_}, "m or m^2");
    }
  }
  file_.group("/events");
  file_.group("/frames");
  if (n_joints_) {
    for (const char* c : {"time", "x", "y"}) file_.create_series(std::string("/events/joint_breaks/") + c, *c == 't' ? "s" : "m", 256);
    for (const char* c : {"joint", "body"}) file_.create_series(std::string("/events/joint_breaks/") + c, "1", 256, true);
  }

  set_columns(model);
  if (has_tearing_) {
    for (const char* c : {"time", "x", "y"}) file_.create_series(std::string("/events/tears/") + c, *c == 't' ? "s" : "m", 256);
    for (const char* c : {"triangle", "body"}) file_.create_series(std::string("/events/tears/") + c, "1", 256, true);
  }
  for (const auto& c : columns_) file_.create_series("/series/" + c.path, c.units, 256);
  pending_.resize(columns_.size());
  file_.flush();
}

void ResultWriter::set_columns(const Model& model) {
  columns_ = {{"time", "s"},
              {"dt", "s"},
              {"energy/kinetic", "J/m"},
              {"energy/strain", "J/m"},
              {"energy/dissipated_damping", "J/m"},
              {"energy/external_work", "J/m"},
              {"energy/balance_error", "J/m"}};
  if (n_joints_) {
    columns_.push_back({"energy/joint_stored", "J/m"});
    columns_.push_back({"energy/dissipated_fracture", "J/m"});
    columns_.push_back({"counts/broken_joints", "1"});
  }
  has_tearing_ = model.any_tearing;
  has_mr_ = model.mr_end > model.mr_begin;
  if (has_tearing_) columns_.push_back({"counts/dead_elements", "1"});
  if (has_mr_) columns_.push_back({"counts/unstable_elements", "1"});
  has_contact_ = model.contact.any;
  has_gravity_ = model.gravity_x != 0 || model.gravity_y != 0;
  if (has_contact_) {
    columns_.push_back({"energy/contact", "J/m"});
    columns_.push_back({"energy/dissipated_friction", "J/m"});
    columns_.push_back({"counts/contact_pairs", "1"});
    columns_.push_back({"counts/touching_pairs", "1"});
    for (const auto& p : model.contact.probe_name) {
      columns_.push_back({"probes/" + p + "/force_x", "N/m"});
      columns_.push_back({"probes/" + p + "/force_y", "N/m"});
      columns_.push_back({"probes/" + p + "/peak", "N/m"});  // max |F| over the steps since the last sample
    }
  }
  if (has_gravity_) columns_.push_back({"energy/gravity_work", "J/m"});
  for (std::size_t i = 0; i < model.interfaces.size(); ++i) {
    const std::string base = "interfaces/" + model.bodies.name[model.interfaces.body_a[i]] + "-" +
                             model.bodies.name[model.interfaces.body_b[i]] + "/";
    for (const char* c : {"damaged_length", "broken_length", "broken_mode_I_length", "broken_mode_II_length"})
      columns_.push_back({base + c, "m"});
  }
  for (const auto& c : sensor_columns(model.sensors)) columns_.push_back(c);
}

ResultWriter::ResultWriter(const World& w, const std::string& path, uint64_t series_samples, uint64_t frames)
    : path_(path), file_(H5File::open_rw(path)), fields_(w.settings.output.fields) {
  const Model& model = w.model;
  const State& state = w.state;
  n_nodes_ = model.nodes.size();
  n_tri_ = model.triangles.size();
  n_joints_ = model.joints.size();
  set_columns(model);
  pending_.resize(columns_.size());
  for (const auto& c : columns_) {
    const std::string p = "/series/" + c.path;
    if (file_.exists(p)) {
      file_.truncate(p, series_samples);
      continue;
    }
    // A column added after the result was begun (the probes' peaks, 2026-12-25): NaN for the
    // samples written before, which it did not record.
    file_.create_series(p, c.units, 256);
    const std::vector<double> unknown(series_samples, std::numeric_limits<double>::quiet_NaN());
    if (series_samples) file_.append(p, unknown.data(), series_samples);
  }
  samples_written_ = series_samples;
  for (std::size_t i = 0;; ++i) {
    const std::string g = frame_group(i);
    if (!file_.exists(g)) break;
    if (i >= frames) {
      file_.remove(g);
      continue;
    }
    H5Handle a(H5Aopen_by_name(file_.id(), g.c_str(), "time", H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    double t = 0;
    H5Aread(a.get(), H5T_NATIVE_DOUBLE, &t);
    frame_times_.push_back(t);
  }
  events_written_ = state.events.time.size();
  tears_written_ = state.events.tear_time.size();
  if (n_joints_)
    for (const char* c : {"time", "x", "y", "joint", "body"})
      file_.truncate(std::string("/events/joint_breaks/") + c, events_written_);
  if (has_tearing_)
    for (const char* c : {"time", "x", "y", "triangle", "body"}) file_.truncate(std::string("/events/tears/") + c, tears_written_);
  if (file_.exists("/events/first_break_time")) file_.remove("/events/first_break_time");
  file_.flush();
}

void ResultWriter::sample(const Model& model, const State& state, const StepInfo& step) {
  const EnergyTotals& e = state.energy;
  const double balance = (state.kinetic0 + state.energy0 + e.external_work + e.gravity_work) -
                         (e.kinetic + e.strain + e.dissipated_damping + e.joint_stored + e.dissipated_fracture +
                          e.contact + e.dissipated_friction);
  std::size_t c = 0;
  for (double v : {step.t, step.dt, e.kinetic, e.strain, e.dissipated_damping, e.external_work, balance}) pending_[c++].push_back(v);
  if (n_joints_)
    for (double v : {e.joint_stored, e.dissipated_fracture, static_cast<double>(state.events.broken)})
      pending_[c++].push_back(v);
  if (has_tearing_) pending_[c++].push_back(static_cast<double>(state.events.dead));
  if (has_mr_) pending_[c++].push_back(static_cast<double>(e.unstable_elements));
  if (has_contact_) {
    std::size_t touching = 0;
    for (uint8_t t : state.contact.touching) touching += t;
    for (double v : {e.contact, e.dissipated_friction, static_cast<double>(state.contact.a.size()),
                     static_cast<double>(touching)})
      pending_[c++].push_back(v);
    for (std::size_t p = 0; p < state.contact.probe_fx.size(); ++p) {
      pending_[c++].push_back(state.contact.probe_fx[p]);
      pending_[c++].push_back(state.contact.probe_fy[p]);
      pending_[c++].push_back(state.contact.probe_peak[p]);
    }
  }
  if (has_gravity_) pending_[c++].push_back(e.gravity_work);
  if (model.interfaces.size()) {
    // Per interface: damaged, broken, and broken Mode I / Mode II dominant length (seed Eq 31).
    std::vector<double> len(4 * model.interfaces.size(), 0.0);
    const auto& J = model.joints;
    for (uint32_t j = model.xn_begin; j < model.xn_end; ++j) {
      const uint32_t k = j - model.xn_begin, i = J.material[j];
      double* l = &len[4 * i];
      if (state.joints.broken[j]) {
        l[1] += J.h0[j];
        (state.iface.mode_ratio[k] > 1 ? l[2] : l[3]) += J.h0[j];
      } else {
        // Damaged: some point past the peak of either envelope (softening has begun).
        bool past = false;
        for (int q = 0; q < 3; ++q)
          past = past || state.iface.kn[q][k] > model.interfaces.delta_n[i] || state.iface.kt[q][k] > model.interfaces.delta_s[i];
        if (past) l[0] += J.h0[j];
      }
    }
    for (double v : len) pending_[c++].push_back(v);
  }
  for (double v : state.sensor_values) pending_[c++].push_back(v);
}

void ResultWriter::frame(const Model& model, const State& state, double t) {
  const std::string g = frame_group(frame_times_.size());
  file_.group(g);
  file_.attr(g, "time", t);
  const auto& P = state.sample;
  if (has_field(fields_, "nodes/position")) {
    std::vector<double> xy(2 * n_nodes_);
    for (std::size_t k = 0; k < n_nodes_; ++k) {
      xy[2 * k] = P.x[k];
      xy[2 * k + 1] = P.y[k];
    }
    file_.write(g + "/nodes/position", xy, {n_nodes_, 2}, "m");
  }
  if (has_field(fields_, "nodes/velocity")) {
    std::vector<double> v(2 * n_nodes_);
    for (std::size_t k = 0; k < n_nodes_; ++k) {
      v[2 * k] = P.vx[k];
      v[2 * k + 1] = P.vy[k];
    }
    file_.write(g + "/nodes/velocity", v, {n_nodes_, 2}, "m/s");
  }
  const auto& T = state.triangles;
  if (has_field(fields_, "triangles/stress")) {
    std::vector<double> s(3 * n_tri_);
    for (std::size_t t2 = 0; t2 < n_tri_; ++t2) {
      s[3 * t2] = T.sxx[t2];
      s[3 * t2 + 1] = T.syy[t2];
      s[3 * t2 + 2] = T.sxy[t2];
    }
    file_.write(g + "/triangles/stress", s, {n_tri_, 3}, "Pa");
  }
  if (has_field(fields_, "triangles/max_principal_stress")) {
    std::vector<double> s(n_tri_);
    for (std::size_t t2 = 0; t2 < n_tri_; ++t2) s[t2] = max_principal(T.sxx[t2], T.syy[t2], T.sxy[t2]);
    file_.write(g + "/triangles/max_principal_stress", s, {n_tri_}, "Pa");
  }
  if (has_field(fields_, "triangles/fragment")) file_.write(g + "/triangles/fragment", fragments(model, state), {n_tri_}, "1");
  if (n_joints_ && has_field(fields_, "joints/damage")) {
    std::vector<double> d(n_joints_);
    const auto& J = state.joints;
    for (std::size_t j = 0; j < n_joints_; ++j) d[j] = std::max({J.dmax0[j], J.dmax1[j], J.dmax2[j]});
    // Interface joints: the failure measure sqrt((k_n/o_t)^2 + (k_t/s_t)^2), largest point.
    const auto& I = state.iface;
    const auto& L = model.interfaces;
    for (uint32_t j = model.xn_begin; j < model.xn_end; ++j) {
      const uint32_t k = j - model.xn_begin, i = model.joints.material[j];
      double m = 0;
      for (int q = 0; q < 3; ++q) m = std::max(m, std::hypot(I.kn[q][k] / L.o_t[i], I.kt[q][k] / L.s_t[i]));
      d[j] = std::min(m, 1.0);
    }
    file_.write(g + "/joints/damage", d, {n_joints_}, "1");
    if (model.xn_end > model.xn_begin) {
      std::vector<double> pn(n_joints_, 0.0), pt(n_joints_, 0.0), mr(n_joints_, std::nan(""));
      for (uint32_t j = model.xn_begin; j < model.xn_end; ++j) {
        const uint32_t k = j - model.xn_begin;
        pn[j] = (I.pn[0][k] + I.pn[1][k] + 4 * I.pn[2][k]) / 6;
        pt[j] = (I.pt[0][k] + I.pt[1][k] + 4 * I.pt[2][k]) / 6;
        mr[j] = I.mode_ratio[k];
      }
      file_.write(g + "/joints/plastic_normal", pn, {n_joints_}, "m");
      file_.write(g + "/joints/plastic_shear", pt, {n_joints_}, "m");
      file_.write(g + "/joints/mode_ratio", mr, {n_joints_}, "1");
    }
  }
  if (n_joints_ && has_field(fields_, "joints/broken")) {
    std::vector<double> b(state.joints.broken.begin(), state.joints.broken.end());
    file_.write(g + "/joints/broken", b, {n_joints_}, "1");
  }
  frame_times_.push_back(t);
}

void ResultWriter::flush(const State& state) {
  if (!pending_.empty()) samples_written_ += pending_[0].size();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    file_.append("/series/" + columns_[c].path, pending_[c].data(), pending_[c].size());
    pending_[c].clear();
  }
  const FractureEvents& E = state.events;
  // Events not yet in the file: time, x, y, entity, body, appended from `written` on.
  auto append_events = [&](const std::string& g, const char* entity, const std::vector<double>& t,
                           const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<uint32_t>& id, const std::vector<uint32_t>& body, std::size_t& written) {
    if (t.size() <= written) return;
    const std::size_t k = written, n = t.size() - k;
    file_.append(g + "time", t.data() + k, n);
    file_.append(g + "x", x.data() + k, n);
    file_.append(g + "y", y.data() + k, n);
    file_.append(g + entity, id.data() + k, n);
    file_.append(g + "body", body.data() + k, n);
    written = t.size();
  };
  if (n_joints_) append_events("/events/joint_breaks/", "joint", E.time, E.x, E.y, E.joint, E.body, events_written_);
  if (has_tearing_)
    append_events("/events/tears/", "triangle", E.tear_time, E.tear_x, E.tear_y, E.tear_triangle, E.tear_body,
                  tears_written_);
  file_.flush();
  write_xdmf();
}

void ResultWriter::close(const State& state, uint64_t steps, double wall_seconds, double released_at) {
  flush(state);
  if (n_joints_) {
    if (file_.exists("/events/first_break_time")) file_.remove("/events/first_break_time");
    file_.write("/events/first_break_time", state.events.first_break, {state.events.first_break.size()}, "s");
  }
  file_.attr("/meta", "steps", static_cast<int64_t>(steps));
  file_.attr("/meta", "wall_seconds", wall_seconds);
  if (!std::isnan(released_at)) file_.attr("/meta", "released_at", released_at);
  file_.flush();
}

void ResultWriter::write_xdmf() const {
  const std::string h5 = std::filesystem::path(path_).filename().string();
  const std::string tmp = xdmf_path(path_) + ".tmp";
  std::ofstream x(tmp);
  auto item = [&](std::size_t rows, int cols, const char* type, int precision, const std::string& ds) {
    return fmt::format("<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}</DataItem>",
                       rows, cols > 1 ? " " + std::to_string(cols) : "", type, precision, h5, ds);
  };
  auto attribute = [&](const char* name, const char* type, const char* centre, std::size_t rows, int cols,
                       const std::string& ds) {
    x << fmt::format("    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n     ", name, type, centre)
      << item(rows, cols, "Float", 8, ds) << "\n    </Attribute>\n";
  };
  auto geometry = [&](const std::string& g) {
    x << "    <Geometry GeometryType=\"XY\">\n     "
      << item(n_nodes_, 2, "Float", 8, has_field(fields_, "nodes/position") ? g + "/nodes/position" : "/mesh/nodes")
      << "\n    </Geometry>\n";
  };
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n <Domain>\n";
  // Triangles: one temporal collection.
  x << "  <Grid Name=\"triangles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < frame_times_.size(); ++i) {
    const std::string g = frame_group(i);
    x << fmt::format("   <Grid Name=\"frame_{:06d}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n", i, frame_times_[i])
      << fmt::format("    <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n     ", n_tri_)
      << item(n_tri_, 3, "UInt", 4, "/mesh/triangles") << "\n    </Topology>\n";
    geometry(g);
    if (has_field(fields_, "nodes/velocity")) attribute("velocity", "Vector", "Node", n_nodes_, 2, g + "/nodes/velocity");
    if (has_field(fields_, "triangles/stress")) attribute("stress", "Vector", "Cell", n_tri_, 3, g + "/triangles/stress");
    if (has_field(fields_, "triangles/max_principal_stress"))
      attribute("max_principal_stress", "Scalar", "Cell", n_tri_, 1, g + "/triangles/max_principal_stress");
    if (has_field(fields_, "triangles/fragment")) {
      x << "    <Attribute Name=\"fragment\" AttributeType=\"Scalar\" Center=\"Cell\">\n     "
        << item(n_tri_, 1, "UInt", 4, g + "/triangles/fragment") << "\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n";
  // Joints: a second temporal collection of line segments on side A (i0, i1), coloured by
  // damage and broken flag.
  if (n_joints_ && has_field(fields_, "joints/damage")) {
    x << "  <Grid Name=\"joints\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < frame_times_.size(); ++i) {
      const std::string g = frame_group(i);
      x << fmt::format("   <Grid Name=\"joints_{:06d}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n", i, frame_times_[i])
        << fmt::format("    <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"{}\">\n", n_joints_)
        << fmt::format("     <DataItem ItemType=\"HyperSlab\" Dimensions=\"{} 2\" Type=\"HyperSlab\">\n", n_joints_)
        << fmt::format("      <DataItem Dimensions=\"3 2\" Format=\"XML\">0 0 1 1 {} 2</DataItem>\n      ", n_joints_)
        << item(n_joints_, 4, "UInt", 4, "/mesh/joints") << "\n     </DataItem>\n    </Topology>\n";
      geometry(g);
      attribute("damage", "Scalar", "Cell", n_joints_, 1, g + "/joints/damage");
      if (has_field(fields_, "joints/broken")) attribute("broken", "Scalar", "Cell", n_joints_, 1, g + "/joints/broken");
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n";
  }
  x << " </Domain>\n</Xdmf>\n";
  x.close();
  std::filesystem::rename(tmp, xdmf_path(path_));
}

}  // namespace shatter
