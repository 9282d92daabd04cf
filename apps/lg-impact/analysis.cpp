#include "apps/lg-impact/analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engine/io/hdf5_file.h"

namespace shatter::lg {

double first_crossing(const std::vector<double>& t, const std::vector<double>& v, double threshold, double t_from) {
  if (t.empty() || v.size() != t.size() || !(threshold > 0)) return kNaN;
  const double v0 = v[0];
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] < t_from) continue;
    const double d = std::abs(v[i] - v0);
    if (d < threshold) continue;
    const double dp = std::abs(v[i - 1] - v0);
    if (t[i - 1] < t_from || dp >= threshold) return t[i];
    return t[i - 1] + (t[i] - t[i - 1]) * (threshold - dp) / (d - dp);
  }
  return kNaN;
}

double arrival_from(const std::vector<double>& t, const std::vector<double>& v, double threshold, double t_from) {
  if (t.empty() || v.size() != t.size()) return kNaN;
  const auto first = std::lower_bound(t.begin(), t.end(), t_from);
  if (first == t.end()) return kNaN;
  if (std::abs(v[static_cast<std::size_t>(first - t.begin())] - v[0]) >= threshold) return kNaN;
  return first_crossing(t, v, threshold, t_from);
}

double arrival_time(const std::vector<double>& t, const std::vector<double>& v, double fraction, double t_from,
                    double t_window) {
  if (t.empty() || v.size() != t.size()) return kNaN;
  double peak = 0;
  for (std::size_t i = 0; i < t.size() && t[i] <= t_window; ++i)
    if (t[i] >= t_from) peak = std::max(peak, std::abs(v[i] - v[0]));
  if (!(peak > 0)) return kNaN;
  return arrival_from(t, v, fraction * peak, t_from);
}

namespace {

// from, 10 from, 100 from, ... up to `to` (a small slack keeps `to` itself in reach after
// the products).
std::vector<double> decades(double from, double to) {
  std::vector<double> v;
  for (double l = from; l <= to * (1 + 1e-9); l *= 10) v.push_back(l);
  return v;
}

}  // namespace

FrontPick pick_front(const std::vector<double>& t, const std::vector<std::vector<double>>& accel, double peak,
                     double t_from, double level, double max_level) {
  FrontPick p;
  p.arrival.assign(accel.size(), kNaN);
  if (!(peak > 0)) return p;
  double before = 0;
  for (const auto& a : accel)
    for (std::size_t i = 0; i < a.size() && i < t.size() && t[i] <= t_from; ++i) before = std::max(before, std::abs(a[i] - a[0]));
  p.before = before / peak;
  for (const double l : decades(level, max_level)) {
    if (l < 10 * p.before) continue;
    std::vector<double> arr(accel.size(), kNaN);
    bool ok = true;
    double last = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < accel.size(); ++k) {
      if (accel[k].empty()) continue;
      arr[k] = arrival_from(t, accel[k], l * peak, t_from);
      ok = ok && arr[k] > last;  // false for NaN too
      if (ok) last = arr[k];
    }
    if (ok) {
      p.arrival = arr;
      p.level = l;
      break;
    }
  }
  return p;
}

double first_clear_extremum(const std::vector<double>& t, const std::vector<double>& v, double fraction,
                            double t_from, double t_window) {
  double peak = 0;
  for (std::size_t i = 0; i < t.size() && t[i] <= t_window; ++i)
    if (t[i] >= t_from) peak = std::max(peak, std::abs(v[i]));
  if (!(peak > 0)) return kNaN;
  for (std::size_t i = 1; i + 1 < t.size() && t[i] <= t_window; ++i) {
    if (t[i] < t_from) continue;
    const double a = std::abs(v[i]);
    if (a >= fraction * peak && a >= std::abs(v[i - 1]) && a > std::abs(v[i + 1])) return t[i];
  }
  return kNaN;
}

void largest_force(const std::vector<double>& t, const std::vector<double>& peak, ContactSummary& c) {
  for (std::size_t i = 0; i < peak.size() && i < t.size(); ++i) {
    if (std::isnan(peak[i]) || peak[i] <= c.largest) continue;  // NaN: a sample before the column
    c.largest = peak[i];
    c.t_largest = t[i];
  }
}

ContactSummary contact_summary(const std::vector<double>& t, const std::vector<double>& f, double fraction,
                               double gap) {
  ContactSummary c;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (f[i] > c.peak) {
      c.peak = f[i];
      c.t_peak = t[i];
    }
    if (std::isnan(c.first) && f[i] > 0) c.first = t[i];
  }
  if (!(c.peak > 0)) return c;
  for (std::size_t i = t.size(); i-- > 0;)
    if (f[i] > fraction * c.peak) {
      c.last = t[i];
      c.at_end = (i + 1 == t.size());
      break;
    }
  c.duration = c.last - c.first;
  // Episodes: runs above the fraction separated by at least `gap` below it.
  double last_above = kNaN;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(f[i] > fraction * c.peak)) continue;
    if (std::isnan(last_above) || t[i] - last_above >= gap) {
      if (c.episodes == 1) c.first_episode_end = last_above;
      ++c.episodes;
    }
    last_above = t[i];
  }
  if (c.episodes == 1) c.first_episode_end = last_above;
  c.first_episode = c.first_episode_end - c.first;
  return c;
}

std::vector<double> moving_average(const std::vector<double>& t, const std::vector<double>& v, double window) {
  std::vector<double> out(v.size());
  if (v.size() < 2) return v;
  const auto h = static_cast<std::size_t>(std::max(1.0, std::round(0.5 * window / (t[1] - t[0]))));
  std::vector<double> sum(v.size() + 1, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) sum[i + 1] = sum[i] + v[i];
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t a = i > h ? i - h : 0, b = std::min(v.size(), i + h + 1);
    out[i] = (sum[b] - sum[a]) / static_cast<double>(b - a);
  }
  return out;
}

SeedForce seed_force(const std::vector<double>& t, const std::vector<double>& f, double window) {
  SeedForce s;
  std::size_t first = f.size(), last = f.size();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] > 0) {
      if (first == f.size()) first = i;
      last = i;
    }
  if (first == f.size()) return s;
  s.first = t[first];
  s.zero_for_good = t[last];
  s.duration = s.zero_for_good - s.first;
  const auto m = moving_average(t, f, window);
  std::size_t ip = first;
  for (std::size_t i = first; i <= last; ++i)
    if (m[i] > m[ip]) ip = i;
  s.full_peak = m[ip];
  s.t_full_peak = t[ip];
  std::vector<double> after;
  for (std::size_t i = ip + 1; i <= last; ++i)
    if (f[i] > 0) after.push_back(m[i]);
  if (after.empty() || !(s.full_peak > 0)) return s;
  std::nth_element(after.begin(), after.begin() + after.size() / 2, after.end());
  s.plateau = after[after.size() / 2];
  s.plateau_fraction = s.plateau / s.full_peak;
  return s;
}

Extreme max_of(const std::vector<double>& t, const std::vector<double>& v) {
  Extreme e;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::isnan(e.value) || v[i] > e.value) e = {v[i], t[i]};
  return e;
}

Extreme max_abs_of(const std::vector<double>& t, const std::vector<double>& v) {
  Extreme e;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::isnan(e.value) || std::abs(v[i]) > e.value) e = {std::abs(v[i]), t[i]};
  return e;
}

PlyFragments ply_fragments(const std::vector<double>& area_mm2, const std::vector<double>& fragment,
                           const std::vector<double>& body, uint32_t which, const std::string& name) {
  PlyFragments p;
  p.body = name;
  std::vector<std::pair<double, double>> acc;  // (fragment id, area), then summed per id
  for (std::size_t t = 0; t < body.size(); ++t)
    if (body[t] == which) acc.push_back({fragment[t], area_mm2[t]});
  std::sort(acc.begin(), acc.end());
  std::vector<double> sizes;
  for (std::size_t i = 0; i < acc.size();) {
    double a = 0;
    std::size_t k = i;
    for (; k < acc.size() && acc[k].first == acc[i].first; ++k) a += acc[k].second;
    sizes.push_back(std::sqrt(a));
    i = k;
  }
  std::sort(sizes.begin(), sizes.end());
  p.count = sizes.size();
  if (sizes.empty()) return p;
  p.largest = sizes.back();
  p.median = sizes[sizes.size() / 2];
  for (double s : sizes) {
    int b = s < 0.5 ? 0 : std::min(PlyFragments::kBins - 1, 1 + static_cast<int>(std::floor(std::log2(s / 0.5))));
    ++p.histogram[b];
  }
  return p;
}

namespace {

std::vector<double> magnitude(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> m(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) m[i] = std::hypot(x[i], y[i]);
  return m;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  return out;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "null"; }

}  // namespace

BeamReport analyse(const std::string& result, const std::string& makeup, const std::vector<PointSpec>& points,
                   double accel_fraction, double stress_fraction, double window) {
  const H5File f = H5File::open_read(result);
  BeamReport r;
  r.makeup = makeup;
  r.result = result;
  const auto t = f.read_doubles("/series/time");
  r.samples = t.size();
  r.end_time = t.empty() ? 0 : t.back();
  if (f.has_attr("/meta", "released_at")) r.released_at = f.read_attr_double("/meta", "released_at");
  for (const auto& d : list_datasets(f))
    if (d.rfind("/series/", 0) == 0) r.finite = r.finite && all_finite(f.read_doubles(d));
  if (f.exists("/mesh/triangle_mass_scale")) {
    r.mass_scaling_step = f.read_attr_double("/meta", "mass_scaling_stable_step");
    r.mass_scaling_added = f.read_attr_double("/meta", "mass_scaling_added_mass");
    r.mass_scaling_total = f.read_attr_double("/meta", "mass_scaling_total_mass");
    r.mass_scaling_triangles = static_cast<std::size_t>(f.read_attr_double("/meta", "mass_scaling_triangles"));
  }

  if (f.exists("/series/probes/impact/force_x")) {
    const auto force = magnitude(f.read_doubles("/series/probes/impact/force_x"),
                                 f.read_doubles("/series/probes/impact/force_y"));
    r.contact = contact_summary(t, force, 0.01);
    if (f.exists("/series/probes/impact/peak")) largest_force(t, f.read_doubles("/series/probes/impact/peak"), r.contact);
    // The impactor against everything it touches where the scene has that probe.
    const std::string p = f.exists("/series/probes/impactor_total/force_y") ? "impactor_total" : "impact";
    r.seed = seed_force(t, magnitude(f.read_doubles("/series/probes/" + p + "/force_x"),
                                     f.read_doubles("/series/probes/" + p + "/force_y")));
  }
  // Arrivals are picked from the first contact on (before it, nothing has been excited).
  const double t0 = std::isnan(r.contact.first) ? 0.0 : r.contact.first;
  std::vector<std::vector<double>> accel(points.size());
  double accel_peak = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    ReferencePoint rp;
    rp.name = p.name;
    rp.x = p.x;
    rp.y = p.y;
    const std::string g = "/series/sensors/" + p.name + "/";
    if (f.exists(g + "max_principal_stress")) {
      const auto s = f.read_doubles(g + "max_principal_stress");
      rp.max_principal_stress = max_of(t, s);
      rp.arrival_stress = arrival_time(t, s, stress_fraction, t0, window);
    }
    if (f.exists(g + "acceleration_x")) {
      const auto ay = f.read_doubles(g + "acceleration_y");
      rp.response_acceleration = first_clear_extremum(t, ay, 0.2, t0, window);
      accel[k] = magnitude(f.read_doubles(g + "acceleration_x"), ay);
      rp.acceleration = max_of(t, accel[k]);
      for (std::size_t i = 0; i < t.size() && t[i] <= window; ++i) accel_peak = std::max(accel_peak, accel[k][i]);
    }
    r.points.push_back(rp);
  }
  const FrontPick front = pick_front(t, accel, accel_peak, t0, accel_fraction);
  r.front_level = front.level;
  r.front_before = front.before;
  for (std::size_t k = 0; k < points.size(); ++k) r.points[k].arrival_acceleration = front.arrival[k];
  auto distance = [&](std::size_t i) { return std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y); };
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    const auto& a = r.points[i - 1];
    const auto& b = r.points[i];
    r.speed_names.push_back(a.name + "-" + b.name);
    r.speed_acceleration.push_back(distance(i) / (b.arrival_acceleration - a.arrival_acceleration));
    r.speed_stress.push_back(distance(i) / (b.arrival_stress - a.arrival_stress));
    r.speed_response.push_back(distance(i) / (b.response_acceleration - a.response_acceleration));
  }
  for (const double l : decades(accel_fraction, 1e-3)) {
    const FrontPick at = pick_front(t, accel, accel_peak, t0, l, l);
    std::vector<double> v;
    for (std::size_t i = 1; i < points.size(); ++i) v.push_back(distance(i) / (at.arrival[i] - at.arrival[i - 1]));
    r.level.push_back(l);
    r.level_speed.push_back(v);
  }
  r.bodies = split(f.read_attr_string("/mesh", "body_names"), ',');
  if (f.exists("/events/first_break_time")) r.first_break = f.read_doubles("/events/first_break_time");
  r.first_break.resize(r.bodies.size(), kNaN);

  // Fragments at the last frame, per glass ply.
  {
    std::size_t last = 0;
    bool any = false;
    for (std::size_t k = 0;; ++k) {
      char g[64];
      std::snprintf(g, sizeof g, "/frames/%06zu/triangles/fragment", k);
      if (!f.exists(g)) break;
      last = k;
      any = true;
    }
    if (any) {
      char g[64];
      std::snprintf(g, sizeof g, "/frames/%06zu/triangles/fragment", last);
      const auto frag = f.read_doubles(g);
      const auto tri = f.read_doubles("/mesh/triangles");
      const auto xy = f.read_doubles("/mesh/nodes");
      const auto tb = f.read_doubles("/mesh/triangle_body");
      std::vector<double> area(tb.size());
      for (std::size_t k = 0; k < tb.size(); ++k) {
        const auto a = static_cast<std::size_t>(tri[3 * k]), b = static_cast<std::size_t>(tri[3 * k + 1]),
                   c = static_cast<std::size_t>(tri[3 * k + 2]);
        area[k] = 0.5e6 * std::abs((xy[2 * b] - xy[2 * a]) * (xy[2 * c + 1] - xy[2 * a + 1]) -
                                   (xy[2 * c] - xy[2 * a]) * (xy[2 * b + 1] - xy[2 * a + 1]));
      }
      for (std::size_t b = 0; b < r.bodies.size(); ++b)
        if (r.bodies[b] == "top" || r.bodies[b] == "bottom")
          r.fragments.push_back(ply_fragments(area, frag, tb, static_cast<uint32_t>(b), r.bodies[b]));
    }
  }
  if (!t.empty()) {
    const auto kin = f.read_doubles("/series/energy/kinetic");
    const auto work = f.read_doubles("/series/energy/external_work");
    const auto err = f.read_doubles("/series/energy/balance_error");
    double wmax = 0, emax = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      wmax = std::max(wmax, std::abs(work[i]));
      emax = std::max(emax, std::abs(err[i]));
    }
    r.input_energy = kin[0] + wmax;
    r.balance_error_max = r.input_energy > 0 ? emax / r.input_energy : 0.0;
    r.broken_joints = static_cast<std::size_t>(f.read_doubles("/series/counts/broken_joints").back());
    if (f.exists("/series/counts/dead_elements"))
      r.dead_elements = static_cast<std::size_t>(f.read_doubles("/series/counts/dead_elements").back());
  }
  return r;
}

std::string to_json(const BeamReport& r) {
  std::string s = "{\n";
  s += fmt::format("  \"makeup\": \"{}\",\n  \"result\": \"{}\",\n  \"samples\": {},\n  \"end_time\": {},\n", r.makeup,
                   r.result, r.samples, num(r.end_time));
  s += fmt::format("  \"released_at\": {},\n", num(r.released_at));
  const auto& c = r.contact;
  s += fmt::format(
      "  \"contact\": {{\"peak_force\": {}, \"time_of_peak\": {}, \"first\": {}, \"last\": {}, \"duration\": {}, "
      "\"at_end\": {}, \"episodes\": {}, \"first_episode_end\": {}, \"first_episode\": {}, "
      "\"largest_force\": {}, \"time_of_largest\": {}}},\n",
      num(c.peak), num(c.t_peak), num(c.first), num(c.last), num(c.duration), c.at_end ? "true" : "false", c.episodes,
      num(c.first_episode_end), num(c.first_episode), num(c.largest), num(c.t_largest));
  const auto& e = r.seed;
  s += fmt::format(
      "  \"seed_force\": {{\"first\": {}, \"zero_for_good\": {}, \"duration\": {}, \"full_peak\": {}, "
      "\"time_of_full_peak\": {}, \"plateau\": {}, \"plateau_fraction\": {}}},\n",
      num(e.first), num(e.zero_for_good), num(e.duration), num(e.full_peak), num(e.t_full_peak), num(e.plateau),
      num(e.plateau_fraction));
  s += "  \"points\": [\n";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const auto& p = r.points[i];
    s += fmt::format(
        "    {{\"name\": \"{}\", \"x\": {}, \"y\": {}, \"max_principal_stress\": {}, \"time_of_max_stress\": {}, "
        "\"max_acceleration\": {}, \"time_of_max_acceleration\": {}, \"arrival_acceleration\": {}, "
        "\"arrival_stress\": {}}}{}\n",
        p.name, num(p.x), num(p.y), num(p.max_principal_stress.value), num(p.max_principal_stress.time),
        num(p.acceleration.value), num(p.acceleration.time), num(p.arrival_acceleration), num(p.arrival_stress),
        i + 1 < r.points.size() ? "," : "");
  }
  s += "  ],\n  \"wave_speeds\": [\n";
  for (std::size_t i = 0; i < r.speed_names.size(); ++i)
    s += fmt::format(
        "    {{\"between\": \"{}\", \"from_acceleration\": {}, \"from_stress\": {}, \"from_first_response\": {}}}{}\n",
        r.speed_names[i], num(r.speed_acceleration[i]), num(r.speed_stress[i]), num(r.speed_response[i]),
        i + 1 < r.speed_names.size() ? "," : "");
  s += "  ],\n";
  if (!r.speed_undamped.empty()) {
    s += fmt::format("  \"wave_speeds_undamped\": {{\"fine_size\": {}, \"end_time\": {}, \"speeds\": [",
                     num(r.undamped_fine), num(r.undamped_end));
    for (std::size_t i = 0; i < r.speed_undamped.size(); ++i)
      s += fmt::format("{}{{\"between\": \"{}\", \"from_acceleration\": {}}}", i ? ", " : "", r.speed_names[i],
                       num(r.speed_undamped[i]));
    s += "]},\n";
  }
  s += fmt::format("  \"front_pick\": {{\"level\": {}, \"motion_before_contact\": {}, \"speeds_by_level\": [",
                   num(r.front_level), num(r.front_before));
  for (std::size_t k = 0; k < r.level.size(); ++k) {
    std::string v;
    for (std::size_t i = 0; i < r.level_speed[k].size(); ++i) v += fmt::format("{}{}", i ? ", " : "", num(r.level_speed[k][i]));
    s += fmt::format("{}{{\"level\": {}, \"speeds\": [{}]}}", k ? ", " : "", num(r.level[k]), v);
  }
  s += "]},\n";
  s += "  \"first_break\": {";
  for (std::size_t b = 0; b < r.bodies.size(); ++b)
    s += fmt::format("{}\"{}\": {}", b ? ", " : "", r.bodies[b], num(r.first_break[b]));
  s += "},\n  \"fragments\": [";
  for (std::size_t k = 0; k < r.fragments.size(); ++k) {
    const auto& p = r.fragments[k];
    std::string h;
    for (int b = 0; b < PlyFragments::kBins; ++b) h += fmt::format("{}{}", b ? ", " : "", p.histogram[b]);
    s += fmt::format("{}\n    {{\"body\": \"{}\", \"count\": {}, \"largest_mm\": {}, \"median_mm\": {}, "
                     "\"size_bins_mm\": [0, 0.5, 1, 2, 4, 8, 16, 32], \"histogram\": [{}]}}",
                     k ? "," : "", p.body, p.count, num(p.largest), num(p.median), h);
  }
  s += "\n  ],\n";
  s += fmt::format(
      "  \"input_energy\": {},\n  \"balance_error_max\": {},\n  \"broken_joints\": {},\n  \"dead_elements\": {},\n"
      "  \"finite\": {},\n",
      num(r.input_energy), num(r.balance_error_max), r.broken_joints, r.dead_elements, r.finite ? "true" : "false");
  s += fmt::format(
      "  \"run\": {{\"dt\": {}, \"steps\": {}, \"wall_seconds\": {}, \"threads\": {}, \"fine_size\": {}, "
      "\"triangles\": {}, \"impactor_mass_per_thickness\": {}{}}}\n}}\n",
      num(r.dt), r.steps, num(r.wall_seconds), r.threads, num(r.fine_size), r.triangles, num(r.impactor_mass),
      r.mass_scaling_step > 0
          ? fmt::format(", \"mass_scaling\": {{\"stable_step\": {}, \"added_mass\": {}, \"total_mass\": {}, "
                        "\"triangles\": {}}}",
                        num(r.mass_scaling_step), num(r.mass_scaling_added), num(r.mass_scaling_total),
                        r.mass_scaling_triangles)
          : std::string());
  return s;
}

void write_force_csv(const std::string& result, const std::string& csv) {
  const H5File f = H5File::open_read(result);
  const auto t = f.read_doubles("/series/time");
  const auto fx = f.read_doubles("/series/probes/impact/force_x");
  const auto fy = f.read_doubles("/series/probes/impact/force_y");
  const auto m = magnitude(fx, fy);
  const double peak = m.empty() ? 0.0 : *std::max_element(m.begin(), m.end());
  std::ofstream o(csv);
  if (!o) throw std::runtime_error("cannot write " + csv);
  o << "time_s,force_N_per_m,force_normalised,force_x_N_per_m,force_y_N_per_m\n";
  for (std::size_t i = 0; i < t.size(); ++i)
    o << fmt::format("{:.9g},{:.9g},{:.6g},{:.9g},{:.9g}\n", t[i], m[i], peak > 0 ? m[i] / peak : 0.0, fx[i], fy[i]);
}

}  // namespace shatter::lg
