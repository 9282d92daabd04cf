#pragma once
// The error floor of accuracy-cost (issue 27): the spread of a quantity over mesh seeds at one
// size and step says how far apart two runs can lie by the mesh alone. An error against the
// reference below twice that spread is not resolved by one run; the cheapest configuration
// within it answers "which mesh, which step, how many minutes" for that quantity.
#include <cmath>
#include <vector>

namespace shatter::accuracy {

struct Spread {
  double mean = NAN, sd = NAN;  // over the finite values; sd with n - 1
  int n = 0;                    // finite values
  int missing = 0;              // NaN values (an event that did not occur)
};

inline Spread spread(const std::vector<double>& v) {
  Spread s;
  double sum = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      sum += x;
      ++s.n;
    } else {
      ++s.missing;
    }
  }
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  if (s.n < 2) return s;
  double q = 0;
  for (double x : v)
    if (std::isfinite(x)) q += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(q / (s.n - 1));
  return s;
}

// A value agrees with the reference within `floor` (an event that did not occur, NaN, agrees only
// with NaN); `floor` NaN: only exact agreement counts.
inline bool within(double value, double ref, double floor) {
  if (std::isnan(value) || std::isnan(ref)) return std::isnan(value) && std::isnan(ref);
  return std::abs(value - ref) <= (std::isfinite(floor) ? floor : 0.0);
}

// The index of the cheapest configuration (by wall seconds; the lower index on a tie) whose
// value lies within `floor` of the reference; -1 where none does.
inline int cheapest_within(const std::vector<double>& values, const std::vector<double>& wall, double ref,
                           double floor) {
  int best = -1;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (within(values[i], ref, floor) && (best < 0 || wall[i] < wall[static_cast<std::size_t>(best)]))
      best = static_cast<int>(i);
  return best;
}

// A proportion k of n with its 95 % Wilson interval.
struct Proportion {
  double p = NAN, lo = NAN, hi = NAN;
  int k = 0, n = 0;
};

inline Proportion wilson(int k, int n, double z = 1.96) {
  Proportion r;
  r.k = k;
  r.n = n;
  if (n <= 0) return r;
  const double p = static_cast<double>(k) / n, z2 = z * z / n;
  const double centre = (p + z2 / 2) / (1 + z2), half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z2);
  r.p = p;
  r.lo = std::max(0.0, centre - half);
  r.hi = std::min(1.0, centre + half);
  return r;
}

}  // namespace shatter::accuracy
