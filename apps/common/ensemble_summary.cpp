// DIR/summary.csv (one row per member) and DIR/summary.json (per case: for each column the
// members that have a value, their mean, standard deviation, the 95 % confidence interval of
// the mean by Student's t, the range; for first_break_* also how many members broke that
// body, as a fraction with its 95 % Wilson interval).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "apps/common/ensemble.h"
#include "apps/common/result_summary.h"
#include "apps/common/stats.h"

namespace shatter {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  const EnsembleMember* member = nullptr;
  std::string status = "not run";
  double wall = kNaN;
  ResultSummary values;
};

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "null"; }

// A finished member's summary values, kept beside its result (one "column value" line each,
// value to 17 digits or "nan"), so that the summary still lists it once its result is moved
// or deleted.
void write_summary_values(const fs::path& p, const ResultSummary& s) {
  const fs::path tmp = fs::path(p.string() + ".tmp");
  {
    std::ofstream out(tmp);
    for (const auto& [k, v] : s.values) out << k << " " << (std::isfinite(v) ? fmt::format("{:.17g}", v) : "nan") << "\n";
  }
  fs::rename(tmp, p);
}

ResultSummary read_summary_values(const fs::path& p) {
  ResultSummary s;
  std::ifstream in(p);
  for (std::string k, v; in >> k >> v;) s.values.emplace_back(k, v == "nan" ? kNaN : std::stod(v));
  return s;
}

Row read_row(const EnsembleMember& m) {
  Row r;
  r.member = &m;
  std::ifstream in(m.status);
  std::string word;
  if (!(in >> word)) return r;
  r.status = word;
  if (word == "failed") {
    int code = 0;
    in >> code;
    r.status = fmt::format("failed (exit {})", code);
  }
  in >> r.wall;
  if (word != "done") return r;
  const fs::path kept = member_kept_path(m, "summary");
  try {
    if (fs::exists(m.result) || !fs::exists(kept)) {
      r.values = summarise_result(m.result);
      write_summary_values(kept, r.values);
    } else {
      r.values = read_summary_values(kept);
    }
  } catch (const std::exception& e) {
    r.status = "done, result unreadable";
  }
  return r;
}

std::string column_stats(const std::string& name, const std::vector<double>& v, std::size_t members) {
  const Sample x = describe(v);
  const std::size_t n = x.n();
  std::string s = fmt::format("\"{}\": {{\"n\": {}, \"mean\": {}, \"sd\": {}, \"ci95\": [{}, {}], \"min\": {}, \"max\": {}", name,
                              n, num(x.mean), num(x.sd), num(x.ci95.lo), num(x.ci95.hi), n ? num(x.sorted.front()) : "null",
                              n ? num(x.sorted.back()) : "null");
  if (name.rfind("first_break_", 0) == 0 && members > 0) {
    const double p = static_cast<double>(n) / static_cast<double>(members);
    const Interval ci = wilson95(n, members);
    s += fmt::format(", \"broke\": {}, \"fraction\": {}, \"fraction_ci95\": [{}, {}]", n, num(p), num(ci.lo), num(ci.hi));
  }
  return s + "}";
}

void write_csv(const EnsembleOptions& o, const std::vector<Row>& rows, const std::vector<std::string>& columns) {
  std::ofstream csv(fs::path(o.out_dir) / "summary.csv");
  csv << "member,seed";
  if (!rows.empty())
    for (const auto& [k, v] : rows.front().member->varied) csv << "," << k;
  csv << ",status,wall_seconds";
  for (const auto& c : columns) csv << "," << c;
  csv << "\n";
  for (const Row& r : rows) {
    csv << r.member->index << "," << r.member->seed;
    for (const auto& [k, v] : r.member->varied) csv << "," << v;
    csv << "," << r.status << "," << (std::isfinite(r.wall) ? fmt::format("{:.3f}", r.wall) : "");
    for (const auto& c : columns) {
      double v = kNaN;
      for (const auto& [k, x] : r.values.values)
        if (k == c) v = x;
      csv << "," << (std::isfinite(v) ? fmt::format("{:.9g}", v) : "");
    }
    csv << "\n";
  }
}

}  // namespace

void keep_member_summary(const EnsembleMember& m) {
  write_summary_values(member_kept_path(m, "summary"), summarise_result(m.result));
}

void write_ensemble_summary(const EnsembleOptions& o, const std::vector<EnsembleMember>& members) {
  std::vector<Row> rows;
  std::vector<std::string> columns;
  for (const auto& m : members) {
    rows.push_back(read_row(m));
    for (const auto& [k, v] : rows.back().values.values)
      if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
  }
  write_csv(o, rows, columns);
  std::map<std::vector<std::pair<std::string, std::string>>, std::vector<const Row*>> cases;
  std::vector<std::vector<std::pair<std::string, std::string>>> order;
  for (const Row& r : rows) {
    if (!cases.count(r.member->varied)) order.push_back(r.member->varied);
    cases[r.member->varied].push_back(&r);
  }
  std::string js = fmt::format("{{\n  \"scene\": \"{}\",\n  \"members_per_case\": {},\n  \"first_seed\": {},\n  \"cases\": [",
                               fs::absolute(o.scene).string(), o.members, o.first_seed);
  for (std::size_t c = 0; c < order.size(); ++c) {
    const auto& list = cases[order[c]];
    std::size_t done = 0, failed = 0;
    for (const Row* r : list) done += r->status == "done", failed += r->status.rfind("failed", 0) == 0;
    js += fmt::format("{}\n    {{\"vary\": {{", c ? "," : "");
    for (std::size_t i = 0; i < order[c].size(); ++i)
      js += fmt::format("{}\"{}\": \"{}\"", i ? ", " : "", order[c][i].first, order[c][i].second);
    js += fmt::format("}}, \"members\": {}, \"done\": {}, \"failed\": {}, \"columns\": {{", list.size(), done, failed);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      std::vector<double> v;
      for (const Row* r : list)
        for (const auto& [name, x] : r->values.values)
          if (name == columns[k]) v.push_back(x);
      js += (k ? ",\n      " : "\n      ") + column_stats(columns[k], v, done);
    }
    js += "}}";
  }
  js += "\n  ]\n}\n";
  std::ofstream(fs::path(o.out_dir) / "summary.json") << js;
}

}  // namespace shatter
