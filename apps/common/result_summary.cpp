#include "apps/common/result_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/io/hdf5_file.h"

namespace shatter {

namespace {
std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}
}  // namespace

ResultSummary summarise_result(const std::string& path) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ResultSummary r;
  H5File f = H5File::open_read(path);
  for (const std::string& d : list_datasets(f)) {
    const std::string pre = "/series/probes/", post = "/force_x";
    if (d.rfind(pre, 0) != 0 || d.size() < post.size() || d.compare(d.size() - post.size(), post.size(), post) != 0) continue;
    const std::string probe = d.substr(pre.size(), d.size() - pre.size() - post.size());
    const auto fx = f.read_doubles(d), fy = f.read_doubles(pre + probe + "/force_y");
    double peak = 0;
    for (std::size_t i = 0; i < fx.size(); ++i) peak = std::max(peak, std::hypot(fx[i], fy[i]));
    r.values.emplace_back("peak_force_" + probe, peak);
  }
  const std::vector<std::string> bodies = split_names(f.read_attr_string("/mesh", "body_names"));
  double broken = 0;
  if (f.exists("/mesh/joints")) {
    const auto joints = f.read_doubles("/mesh/joints"), law = f.read_doubles("/mesh/joint_law");
    const auto nodes = f.read_doubles("/mesh/nodes"), node_body = f.read_doubles("/mesh/node_body");
    std::vector<double> first = f.exists("/events/first_break_time") ? f.read_doubles("/events/first_break_time")
                                                                     : std::vector<double>{};
    first.resize(bodies.size(), kNaN);
    std::vector<uint8_t> cracks(bodies.size(), 0);
    for (std::size_t j = 0; j < law.size(); ++j)
      if (law[j] == 0) cracks[static_cast<std::size_t>(node_body[static_cast<std::size_t>(joints[4 * j])])] = 1;
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (cracks[b]) r.values.emplace_back("first_break_" + bodies[b], first[b]);
    if (f.exists("/events/joint_breaks/joint"))
      for (double jd : f.read_doubles("/events/joint_breaks/joint")) {
        const auto j = static_cast<std::size_t>(jd);
        const auto a = static_cast<std::size_t>(joints[4 * j]), b = static_cast<std::size_t>(joints[4 * j + 1]);
        broken += std::hypot(nodes[2 * b] - nodes[2 * a], nodes[2 * b + 1] - nodes[2 * a + 1]);
      }
  }
  r.values.emplace_back("broken_length", broken);
  const auto err = f.read_doubles("/series/energy/balance_error");
  const auto work = f.read_doubles("/series/energy/external_work"), kin = f.read_doubles("/series/energy/kinetic");
  double e = 0, scale = 0;
  for (std::size_t i = 0; i < err.size(); ++i) {
    e = std::max(e, std::abs(err[i]));
    scale = std::max(scale, std::abs((kin.empty() ? 0.0 : kin[0]) + work[i]));
  }
  r.values.emplace_back("energy_error", scale > 0 ? e / scale : e);
  if (f.has_attr("/meta", "released_at")) r.values.emplace_back("released_at", f.read_attr_double("/meta", "released_at"));
  return r;
}

}  // namespace shatter
