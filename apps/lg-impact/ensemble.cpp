#include "apps/lg-impact/ensemble.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "apps/common/ensemble.h"
#include "apps/lg-impact/analysis.h"
#include "engine/setup/scene.h"

namespace shatter::lg {

namespace fs = std::filesystem;

namespace {

struct MemberBeam {
  int index = 0;
  uint64_t seed = 0;
  std::string status;
  double top = kNaN, bottom = kNaN;     // first break of each ply, s
  std::string first = "none";           // "top", "bottom", "none"
  double episode = kNaN, duration = kNaN, peak = kNaN, t_peak = kNaN;
  double largest = kNaN;                // the largest force over every step (NaN: a result before the column)
  double fragments_top = kNaN, fragments_bottom = kNaN;
};

// The row's values by name, for the member's kept row (DIR/member-KKKK.beam: one "name value"
// line each, the value to 17 digits or "nan"; apps/common/ensemble.h, member_kept_path).
std::vector<std::pair<const char*, double*>> kept_values(MemberBeam& b) {
  return {{"first_break_top", &b.top},      {"first_break_bottom", &b.bottom}, {"first_episode", &b.episode},
          {"contact", &b.duration},         {"peak_force", &b.peak},           {"peak_time", &b.t_peak},
          {"fragments_top", &b.fragments_top}, {"fragments_bottom", &b.fragments_bottom},
          {"largest_force", &b.largest}};  // a row kept before 2026-12-25 lacks it: NaN
}

void write_kept_row(const std::string& path, MemberBeam b) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "first_ply " << b.first << "\n";
    for (const auto& [k, v] : kept_values(b)) out << k << " " << (std::isfinite(*v) ? fmt::format("{:.17g}", *v) : "nan") << "\n";
  }
  fs::rename(tmp, path);
}

void read_kept_row(const std::string& path, MemberBeam& b) {
  std::ifstream in(path);
  auto fields = kept_values(b);
  for (std::string k, v; in >> k >> v;) {
    if (k == "first_ply") b.first = v;
    for (auto& [name, x] : fields)
      if (k == name) *x = v == "nan" ? kNaN : std::stod(v);
  }
}

MemberBeam analyse_member(const EnsembleMember& m, const std::string& makeup, const std::vector<PointSpec>& points) {
  MemberBeam b;
  b.index = m.index;
  b.seed = m.seed;
  b.status = member_status(m);
  if (b.status.empty()) b.status = "not run";
  if (b.status != "done") return b;
  const std::string kept = member_kept_path(m, "beam");
  if (!fs::exists(m.result) && fs::exists(kept)) {
    read_kept_row(kept, b);
    return b;
  }
  const BeamReport r = analyse(m.result, makeup, points);
  for (std::size_t i = 0; i < r.bodies.size(); ++i) {
    if (r.bodies[i] == "top") b.top = r.first_break[i];
    if (r.bodies[i] == "bottom") b.bottom = r.first_break[i];
  }
  if (std::isfinite(b.top) || std::isfinite(b.bottom))
    b.first = !std::isfinite(b.bottom) || (std::isfinite(b.top) && b.top <= b.bottom) ? "top" : "bottom";
  b.episode = r.contact.first_episode;
  b.duration = r.contact.duration;
  b.peak = r.contact.peak;
  b.t_peak = r.contact.t_peak;
  if (r.contact.largest > 0) b.largest = r.contact.largest;
  for (const auto& f : r.fragments) {
    if (f.body == "top") b.fragments_top = static_cast<double>(f.count);
    if (f.body == "bottom") b.fragments_bottom = static_cast<double>(f.count);
  }
  write_kept_row(kept, b);
  return b;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "null"; }

// n, mean, sd, 95 % t interval of the mean, quartiles of the finite values.
std::string stats(const std::string& name, const std::vector<double>& values) {
  const Sample x = describe(values);
  const std::size_t n = x.n();
  if (n == 0) return fmt::format("\"{}\": {{\"n\": 0}}", name);
  auto q = [&](double f) { return x.sorted[static_cast<std::size_t>(std::lround(f * static_cast<double>(n - 1)))]; };
  return fmt::format("\"{}\": {{\"n\": {}, \"mean\": {}, \"sd\": {}, \"ci95\": [{}, {}], \"quartiles\": [{}, {}, {}]}}", name,
                     n, num(x.mean), num(x.sd), num(x.ci95.lo), num(x.ci95.hi), num(q(0.25)), num(q(0.5)), num(q(0.75)));
}

void write_beam_files(const BeamEnsemble& e, const std::vector<MemberBeam>& rows) {
  std::ofstream csv(fs::path(e.ensemble.out_dir) / "beam.csv");
  csv << "member,seed,status,first_ply,first_break_top_ms,first_break_bottom_ms,first_episode_ms,contact_ms,"
         "peak_force_kN_per_m,peak_time_ms,fragments_top,fragments_bottom,largest_force_kN_per_m\n";
  auto ms = [](double s) { return std::isfinite(s) ? fmt::format("{:.6g}", s * 1e3) : std::string(); };
  auto plain = [](double s) { return std::isfinite(s) ? fmt::format("{:.6g}", s) : std::string(); };
  std::size_t done = 0, bottom_first = 0, top_first = 0;
  std::map<std::string, std::vector<double>> q;
  for (const auto& r : rows) {
    csv << r.index << "," << r.seed << "," << r.status << "," << (r.status == "done" ? r.first : "") << "," << ms(r.top)
        << "," << ms(r.bottom) << "," << ms(r.episode) << "," << ms(r.duration) << "," << plain(r.peak * 1e-3) << ","
        << ms(r.t_peak) << "," << plain(r.fragments_top) << "," << plain(r.fragments_bottom) << ","
        << plain(r.largest * 1e-3) << "\n";
    if (r.status != "done") continue;
    ++done;
    bottom_first += r.first == "bottom";
    top_first += r.first == "top";
    q["first_break_top_ms"].push_back(r.top * 1e3);
    q["first_break_bottom_ms"].push_back(r.bottom * 1e3);
    q["first_episode_ms"].push_back(r.episode * 1e3);
    q["contact_ms"].push_back(r.duration * 1e3);
    q["peak_force_kN_per_m"].push_back(r.peak * 1e-3);
    q["largest_force_kN_per_m"].push_back(r.largest * 1e-3);
    q["fragments_top"].push_back(r.fragments_top);
    q["fragments_bottom"].push_back(r.fragments_bottom);
  }
  const Interval ci = wilson95(bottom_first, done);
  std::string js = fmt::format(
      "{{\n  \"makeup\": \"{}\",\n  \"scene\": \"{}\",\n  \"members\": {},\n  \"done\": {},\n  \"top_first\": {},\n"
      "  \"bottom_first\": {},\n  \"p_bottom_first\": {},\n  \"p_bottom_first_ci95\": [{}, {}],\n  \"quantities\": {{",
      e.makeup, e.ensemble.scene, rows.size(), done, top_first, bottom_first,
      done ? num(static_cast<double>(bottom_first) / static_cast<double>(done)) : "null", num(ci.lo), num(ci.hi));
  std::size_t k = 0;
  for (const auto& [name, v] : q) js += (k++ ? ",\n    " : "\n    ") + stats(name, v);
  js += "}\n}\n";
  std::ofstream(fs::path(e.ensemble.out_dir) / "beam.json") << js;
}

}  // namespace

int run_beam_ensemble(const BeamEnsemble& e) {
  const EnsembleOptions& o = e.ensemble;
  const int status = e.analyse_only ? 0 : run_ensemble(o);
  if (status == 130) return status;
  const SceneSpec spec = load_scene_file(o.scene, o.sets);
  std::vector<PointSpec> points;
  for (const auto& s : spec.sensors) points.push_back({s.name, s.point[0], s.point[1]});
  std::vector<MemberBeam> rows;
  for (const auto& m : plan_ensemble(o)) rows.push_back(analyse_member(m, e.makeup, points));
  write_beam_files(e, rows);
  std::size_t done = 0, bottom = 0;
  for (const auto& r : rows) done += r.status == "done", bottom += r.status == "done" && r.first == "bottom";
  const Interval ci = wilson95(bottom, done);
  const std::string share = done ? fmt::format("bottom ply first in {} (p = {:.2f}, 95 % interval {:.2f}-{:.2f})", bottom,
                                               double(bottom) / double(done), ci.lo, ci.hi)
                                 : std::string("no order yet");
  std::fprintf(stderr, "lg-impact %s: %zu of %zu members done; %s; %s\n", e.makeup.c_str(), done, rows.size(),
               share.c_str(), (fs::path(o.out_dir) / "beam.json").c_str());
  return status;
}

}  // namespace shatter::lg
