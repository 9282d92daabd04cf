#include "engine/output.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "gitinfo.h"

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

ResultWriter::ResultWriter(const Model& model, const State&, const std::string& path, const RunMeta& meta)
    : path_(path), file_(H5File::create(path)), fields_(model.output.fields) {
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
  file_.attr("/meta", "dt", model.dt);
  file_.attr("/meta", "dt_stable", model.dt_stable);
  file_.attr("/meta", "start_time", meta.start_time);
  file_.attr("/meta", "command_line", meta.command_line);
  file_.attr("/meta", "scene_file", model.scene_file);
  file_.write_string("/meta/scene", model.scene_text, "text");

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
  std::string bodies, materials;
  for (const auto& b : model.bodies.name) bodies += (bodies.empty() ? "" : ",") + b;
  for (const auto& m : model.materials.name) materials += (materials.empty() ? "" : ",") + m;
  file_.attr("/mesh", "body_names", bodies);
  file_.attr("/mesh", "material_names", materials);
  file_.group("/events");
  file_.group("/frames");

  columns_ = {{"time", "s"},
              {"energy/kinetic", "J/m"},
              {"energy/strain", "J/m"},
              {"energy/dissipated_damping", "J/m"},
              {"energy/external_work", "J/m"},
              {"energy/balance_error", "J/m"}};
  for (const auto& c : sensor_columns(model.sensors)) columns_.push_back(c);
  for (const auto& c : columns_) file_.create_series("/series/" + c.path, c.units, 256);
  pending_.resize(columns_.size());
  file_.flush();
}

void ResultWriter::sample(const Model&, const State& state, const StepInfo& step) {
  const EnergyTotals& e = state.energy;
  const double balance = (state.kinetic0 + e.external_work) - (e.kinetic + e.strain + e.dissipated_damping);
  std::size_t c = 0;
  for (double v : {step.t, e.kinetic, e.strain, e.dissipated_damping, e.external_work, balance}) pending_[c++].push_back(v);
  for (double v : state.sensor_values) pending_[c++].push_back(v);
}

void ResultWriter::frame(const Model&, const State& state, double t) {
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
  frame_times_.push_back(t);
}

void ResultWriter::flush() {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    file_.append("/series/" + columns_[c].path, pending_[c].data(), pending_[c].size());
    pending_[c].clear();
  }
  file_.flush();
  write_xdmf();
}

void ResultWriter::close(uint64_t steps, double wall_seconds) {
  flush();
  file_.attr("/meta", "steps", static_cast<int64_t>(steps));
  file_.attr("/meta", "wall_seconds", wall_seconds);
  file_.flush();
}

void ResultWriter::write_xdmf() const {
  const std::string h5 = std::filesystem::path(path_).filename().string();
  const std::string tmp = xdmf_path(path_) + ".tmp";
  {
    std::ofstream x(tmp);
    x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n <Domain>\n"
      << "  <Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < frame_times_.size(); ++i) {
      const std::string g = frame_group(i);
      x << fmt::format("   <Grid Name=\"frame_{:06d}\" GridType=\"Uniform\">\n", i)
        << fmt::format("    <Time Value=\"{:.17g}\"/>\n", frame_times_[i])
        << fmt::format("    <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n", n_tri_)
        << fmt::format("     <DataItem Dimensions=\"{} 3\" NumberType=\"UInt\" Precision=\"4\" Format=\"HDF\">{}:/mesh/triangles</DataItem>\n",
                       n_tri_, h5)
        << "    </Topology>\n    <Geometry GeometryType=\"XY\">\n"
        << fmt::format("     <DataItem Dimensions=\"{} 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>\n",
                       n_nodes_, h5, has_field(fields_, "nodes/position") ? g + "/nodes/position" : "/mesh/nodes")
        << "    </Geometry>\n";
      auto attribute = [&](const char* name, const char* type, const char* centre, std::size_t rows, int comps,
                           const std::string& ds) {
        x << fmt::format("    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n", name, type, centre)
          << fmt::format("     <DataItem Dimensions=\"{}{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>\n",
                         rows, comps > 1 ? " " + std::to_string(comps) : "", h5, ds)
          << "    </Attribute>\n";
      };
      if (has_field(fields_, "nodes/velocity")) attribute("velocity", "Vector", "Node", n_nodes_, 2, g + "/nodes/velocity");
      if (has_field(fields_, "triangles/stress")) attribute("stress", "Vector", "Cell", n_tri_, 3, g + "/triangles/stress");
      if (has_field(fields_, "triangles/max_principal_stress"))
        attribute("max_principal_stress", "Scalar", "Cell", n_tri_, 1, g + "/triangles/max_principal_stress");
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  }
  std::filesystem::rename(tmp, xdmf_path(path_));
}

}  // namespace shatter
