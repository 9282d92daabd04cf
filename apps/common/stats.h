#pragma once
// Small statistics for ensemble summaries: Student's t quantile and the Wilson interval.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace shatter {

// Two-sided 95 % quantile of Student's t with `df` degrees of freedom (the tables; 1.96, the
// normal's, beyond 30); NaN for df = 0.
inline double student_t95(std::size_t df) {
  static const double q[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  return df == 0 ? std::numeric_limits<double>::quiet_NaN() : df <= 30 ? q[df - 1] : 1.96;
}

struct Interval {
  double lo, hi;
};

// The finite values of a sample, sorted, with their mean, standard deviation (n - 1) and the
// 95 % t interval of the mean (NaN where n is too small for them).
struct Sample {
  std::vector<double> sorted;
  double mean = std::numeric_limits<double>::quiet_NaN(), sd = mean;
  Interval ci95{mean, mean};
  std::size_t n() const { return sorted.size(); }
};
inline Sample describe(const std::vector<double>& values) {
  Sample s;
  for (double v : values)
    if (std::isfinite(v)) s.sorted.push_back(v);
  std::sort(s.sorted.begin(), s.sorted.end());
  const std::size_t n = s.sorted.size();
  if (n == 0) return s;
  s.mean = 0;
  for (double v : s.sorted) s.mean += v / static_cast<double>(n);
  if (n < 2) return s;
  double var = 0;
  for (double v : s.sorted) var += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(var / static_cast<double>(n - 1));
  const double half = student_t95(n - 1) * s.sd / std::sqrt(static_cast<double>(n));
  s.ci95 = {s.mean - half, s.mean + half};
  return s;
}

// The 95 % Wilson score interval of k successes in n trials (NaN for n = 0).
inline Interval wilson95(std::size_t k, std::size_t n) {
  if (n == 0) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double N = static_cast<double>(n), p = static_cast<double>(k) / N, z = 1.96;
  const double c = (p + z * z / (2 * N)) / (1 + z * z / N);
  const double h = z / (1 + z * z / N) * std::sqrt(p * (1 - p) / N + z * z / (4 * N * N));
  // At k = 0 and k = n the bound is 0 or 1 exactly (the closed form); c - h rounds to some 1e-17
  // there (2.8e-17 for 0 of 11).
  return {k == 0 ? 0.0 : std::max(0.0, c - h), k == n ? 1.0 : std::min(1.0, c + h)};
}

}  // namespace shatter
