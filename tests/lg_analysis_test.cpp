// The beam analysis (apps/lg-impact/analysis) on synthetic signals with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/lg-impact/analysis.h"
#include "apps/lg-impact/ensemble.h"

namespace shatter::lg {
namespace {

std::vector<double> times(double dt, std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = dt * static_cast<double>(i);
  return t;
}

TEST(LgAnalysis, FirstCrossingInterpolatesLinearly) {
  const auto t = times(0.1, 11);
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) v[i] = 2.0 - 3.0 * t[i];  // |v - v0| = 3 t
  EXPECT_NEAR(first_crossing(t, v, 1.05), 0.35, 1e-12);               // exact for a linear signal
  EXPECT_NEAR(first_crossing(t, v, 1.05, 0.5), 0.5, 1e-12);           // already above at t_from
  EXPECT_TRUE(std::isnan(first_crossing(t, v, 100.0)));
  // An arrival needs the signal below the threshold when the window opens.
  EXPECT_NEAR(arrival_from(t, v, 1.05, 0.2), 0.35, 1e-12);
  EXPECT_TRUE(std::isnan(arrival_from(t, v, 1.05, 0.5)));  // already above at t_from: no arrival
}

TEST(LgAnalysis, ArrivalOfAFrontAndTheSpeedBetweenTwoPoints) {
  // Two points 0.2 m apart, a front at c = 5000 m/s: v_k = (t - x_k / c)^2 behind the front.
  // The pick with one threshold for both points differs by exactly dx / c.
  const double c = 5000, x1 = 0.05, x2 = 0.25, dt = 1e-7;
  const auto t = times(dt, 3000);
  std::vector<double> a(t.size()), b(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s1 = t[i] - x1 / c, s2 = t[i] - x2 / c;
    a[i] = s1 > 0 ? s1 * s1 * 1e12 : 0.0;
    b[i] = s2 > 0 ? s2 * s2 * 1e12 : 0.0;
  }
  const double thr = 1.0;  // reached 1 us behind each front
  const double ta = first_crossing(t, a, thr), tb = first_crossing(t, b, thr);
  EXPECT_NEAR(ta, x1 / c + 1e-6, dt * 0.05);  // linear interpolation of a parabola: error < dt^2 curvature
  EXPECT_NEAR((x2 - x1) / (tb - ta), c, c * 1e-3);
  // The relative pick: a fraction of the peak over the window.
  const double peak = a[static_cast<std::size_t>(2e-4 / dt)];
  EXPECT_NEAR(arrival_time(t, a, 1.0 / peak, 0.0, 2e-4), ta, dt * 0.05);
}

// Three points, a front at c = 5000 m/s (a_k = 1e12 (t - x_k / c)^2 behind it) and a ringing
// of amplitude B = 1e-6 of the peak on every point from t = 0 (a beam not fully at rest).
// Without it the pick stays at its lowest level; with it the level rises to the first decade
// ten times above the ringing (|a - a(0)| up to B before contact: 1e-5), where the picks give
// c back. The ringing shifts each pick by B / (slope at the pick) = 5e-8 s of the 4e-5 s
// between points: 0.1 %, so a 0.5 % bound.
TEST(LgAnalysis, FrontPickRisesAboveMotionBeforeContact) {
  const double c = 5000, dt = 1e-7, t_from = 5e-6;
  const double x[3] = {0.05, 0.25, 0.45};
  const auto t = times(dt, 3000);
  const double peak = 1e12 * (t.back() - x[0] / c) * (t.back() - x[0] / c);
  auto signals = [&](double B) {
    std::vector<std::vector<double>> a(3, std::vector<double>(t.size()));
    for (int k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double s = t[i] - x[k] / c;
        a[k][i] = (s > 0 ? 1e12 * s * s : 0.0) + B * (1 + std::sin(2 * M_PI * t[i] / 2e-6));
      }
    return a;
  };
  const FrontPick quiet = pick_front(t, signals(0), peak, t_from, 1e-6);
  EXPECT_EQ(quiet.level, 1e-6);
  EXPECT_EQ(quiet.before, 0.0);
  EXPECT_NEAR((x[2] - x[0]) / (quiet.arrival[2] - quiet.arrival[0]), c, 1e-3 * c);
  const auto ringing = signals(1e-6 * peak);
  const FrontPick p = pick_front(t, ringing, peak, t_from, 1e-6);
  EXPECT_NEAR(p.before, 1e-6, 1e-8);
  EXPECT_NEAR(p.level, 1e-5, 1e-15);
  EXPECT_NEAR((x[1] - x[0]) / (p.arrival[1] - p.arrival[0]), c, 5e-3 * c);
  EXPECT_NEAR((x[2] - x[1]) / (p.arrival[2] - p.arrival[1]), c, 5e-3 * c);
  // Capped below the ringing: no level, no picks.
  const FrontPick capped = pick_front(t, ringing, peak, t_from, 1e-6, 1e-6);
  EXPECT_TRUE(std::isnan(capped.level));
  EXPECT_TRUE(std::isnan(capped.arrival[0]));
  // A point the front never reaches within the window has no pick at any level.
  auto silent = signals(0);
  std::fill(silent[2].begin(), silent[2].end(), 0.0);
  EXPECT_TRUE(std::isnan(pick_front(t, silent, peak, t_from, 1e-6).level));
}

TEST(LgAnalysis, ContactSummaryOfAHalfSinePulse) {
  // F = sin(pi (t - t0) / T) on [t0, t0 + T]: peak at t0 + T/2, last sample above 1 % of the
  // peak at t0 + T (1 - asin(0.01) / pi), duration from the first force sample.
  const double t0 = 1e-5, T = 2e-4, dt = 1e-8;
  const auto t = times(dt, 30000);
  std::vector<double> f(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    f[i] = (t[i] > t0 && t[i] < t0 + T) ? std::sin(M_PI * (t[i] - t0) / T) : 0.0;
  const ContactSummary c = contact_summary(t, f, 0.01);
  EXPECT_NEAR(c.peak, 1.0, 1e-8);
  EXPECT_NEAR(c.t_peak, t0 + T / 2, dt);
  EXPECT_NEAR(c.first, t0, dt);
  EXPECT_NEAR(c.last, t0 + T * (1 - std::asin(0.01) / M_PI), dt);
  EXPECT_NEAR(c.duration, T * (1 - std::asin(0.01) / M_PI), 2 * dt);
  EXPECT_FALSE(c.at_end);
  EXPECT_EQ(c.episodes, 1);
  EXPECT_NEAR(c.first_episode, c.duration, 1e-15);
  // A second pulse 5e-5 s after the first, longer than the 2e-5 s gap: two episodes, the first
  // ending where the first pulse did.
  std::vector<double> f2 = f;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > t0 + T + 5e-5 && t[i] < t0 + 2 * T + 5e-5) f2[i] = 0.5 * std::sin(M_PI * (t[i] - t0 - T - 5e-5) / T);
  const ContactSummary c2 = contact_summary(t, f2, 0.01, 2e-5);
  EXPECT_EQ(c2.episodes, 2);
  EXPECT_NEAR(c2.first_episode_end, c.last, dt);
  // Cut the series while in contact: flagged.
  std::vector<double> ts(t.begin(), t.begin() + 10000), fs(f.begin(), f.begin() + 10000);
  EXPECT_TRUE(contact_summary(ts, fs, 0.01).at_end);
}

// The seed's measures on a made history: contact at t0 = 0.1 ms with a spike of 3 (20 us
// wide), a broad half-sine of 1 over 0.5 ms, then 0.4 with zero-force gaps of 20 us every
// 0.5 ms until 2 ms, then zero. Oracles: the contact ends at the last nonzero sample (2 ms);
// the 0.1 ms mean of the half-sine peaks at (2 T / (pi w)) sin(pi w / (2 T)) = 0.9934
// (w = 0.1 ms, T = 0.5 ms), which the spike's mean (3 x 0.2 plus the half-sine's start, 0.71)
// does not reach; the plateau's median over the samples in contact is the 0.4 (the gaps do
// not count, and the samples whose window meets a gap or the half-sine are fewer than half on
// either side); tolerances: one sample of 1e-8 s, 1e-3 of the peak for the window's rounding
// to samples, 1e-9 for the cumulative sums' rounding.
// The largest force over every step from a probe's peak series: the largest entry and its
// sample's time; NaN entries (samples from before the column) left out, so a series of NaN only
// leaves it NaN.
TEST(LgAnalysis, LargestForceFromThePeakSeries) {
  const auto t = times(0.5, 5);
  const double nan = std::nan("");
  ContactSummary c;
  largest_force(t, {nan, nan, 3.0, 7.5, 2.0}, c);
  EXPECT_EQ(c.largest, 7.5);
  EXPECT_EQ(c.t_largest, 1.5);
  ContactSummary d;
  largest_force(t, {nan, nan, nan, nan, nan}, d);
  EXPECT_TRUE(std::isnan(d.largest));
  EXPECT_TRUE(std::isnan(d.t_largest));
}

TEST(LgAnalysis, SeedForceMeasuresFullPeakPlateauAndZeroForGood) {
  const double dt = 1e-8, t0 = 1e-4, T = 5e-4, w = 1e-4;
  const auto t = times(dt, 250000);
  std::vector<double> f(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = t[i] - t0;
    if (s < 0) continue;
    if (s < 2e-5) f[i] += 3.0;
    if (s < T) f[i] += std::sin(M_PI * s / T);
    else if (t[i] <= 2e-3 && std::fmod(s - T, 5e-4) >= 2e-5) f[i] = 0.4;
  }
  const SeedForce e = seed_force(t, f, w);
  EXPECT_NEAR(e.first, t0 + dt, dt);
  EXPECT_NEAR(e.zero_for_good, 2e-3, dt);
  EXPECT_NEAR(e.duration, 2e-3 - t0 - dt, 2 * dt);
  EXPECT_NEAR(e.full_peak, 2 * T / (M_PI * w) * std::sin(M_PI * w / (2 * T)), 1e-3);
  EXPECT_NEAR(e.t_full_peak, t0 + T / 2, 2e-6);
  EXPECT_NEAR(e.plateau, 0.4, 1e-9);
  EXPECT_NEAR(e.plateau_fraction, 0.4 / e.full_peak, 1e-9);
}

// The seed's reading of the wave speed: the lag between the first clear extrema. Three points
// at the reference distances get the same response, minus a Ricker wavelet of 20 kHz, at
// x / 2000 m/s, behind a precursor of 1e-3 of it at x / 5400 m/s (a first-arrival pick at 1e-4
// would take the precursor). Oracle: 2000 m/s from the extrema (to the sampling: the lag is
// known to 1e-8 s of about 1e-4 s, 2e-4 relative; tolerance 1 %), and NaN for a flat signal.
TEST(LgAnalysis, FirstClearExtremaGiveTheResponseSpeed) {
  const double dt = 1e-8, c = 2000, cp = 5400, fr = 2e4;
  const auto t = times(dt, 60000);
  const double xs[3] = {0.076, 0.25, 0.46};
  auto ricker = [&](double s) {
    const double a = M_PI * fr * (s - 4e-5);
    return (1 - 2 * a * a) * std::exp(-a * a);
  };
  double tr[3];
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      v[i] = -ricker(t[i] - xs[k] / c) + 1e-3 * std::sin(2 * M_PI * 1e5 * (t[i] - xs[k] / cp)) * (t[i] > xs[k] / cp);
    tr[k] = first_clear_extremum(t, v, 0.2, 0.0, 6e-4);
    ASSERT_FALSE(std::isnan(tr[k]));
  }
  EXPECT_NEAR((xs[1] - xs[0]) / (tr[1] - tr[0]), c, 0.01 * c);
  EXPECT_NEAR((xs[2] - xs[1]) / (tr[2] - tr[1]), c, 0.01 * c);
  EXPECT_TRUE(std::isnan(first_clear_extremum(t, std::vector<double>(t.size(), 0.0), 0.2, 0.0, 6e-4)));
}

TEST(LgAnalysis, Extremes) {
  const std::vector<double> t{0, 1, 2, 3}, v{1, -5, 3, 2};
  EXPECT_EQ(max_of(t, v).value, 3);
  EXPECT_EQ(max_of(t, v).time, 2);
  EXPECT_EQ(max_abs_of(t, v).value, 5);
  EXPECT_EQ(max_abs_of(t, v).time, 1);
}

}  // namespace
}  // namespace shatter::lg

namespace shatter::lg {
namespace {

TEST(LgAnalysis, FragmentsOfAPly) {
  // Ply 0 holds triangles of fragments 7 (areas 1 + 3 = 4 mm^2: size 2 mm) and 9 (0.16:
  // 0.4 mm); the triangle of ply 1 is not counted.
  const std::vector<double> area{1.0, 3.0, 0.16, 50.0}, frag{7, 7, 9, 7}, body{0, 0, 0, 1};
  const PlyFragments p = ply_fragments(area, frag, body, 0, "top");
  EXPECT_EQ(p.count, 2u);
  EXPECT_DOUBLE_EQ(p.largest, 2.0);
  EXPECT_EQ(p.histogram[0], 1u);  // 0.4 mm < 0.5 mm
  EXPECT_EQ(p.histogram[3], 1u);  // 2 mm in [2, 4)
}

// The 95 % Wilson score interval against its closed forms: k = 0 gives [0, z^2 / (n + z^2)]
// (0.6576 for n = 2), k = n the mirror image, and 10 of 20 the symmetric (0.2993, 0.7007).
TEST(LgEnsemble, WilsonIntervalMatchesItsClosedForms) {
  const double z2 = 1.96 * 1.96;
  const Interval a = wilson95(0, 2), b = wilson95(2, 2), c = wilson95(10, 20);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_NEAR(a.hi, z2 / (2 + z2), 1e-12);
  EXPECT_NEAR(b.lo, 1 - z2 / (2 + z2), 1e-12);
  EXPECT_DOUBLE_EQ(b.hi, 1.0);
  EXPECT_NEAR(c.lo, 0.2993, 1e-4);
  EXPECT_NEAR(c.hi, 0.7007, 1e-4);
  EXPECT_TRUE(std::isnan(wilson95(0, 0).lo));
  // Every n: 0 and 1 exactly at the ends (0 of 11 rounded to 2.8e-17 before).
  for (std::size_t n = 1; n <= 40; ++n) {
    EXPECT_EQ(wilson95(0, n).lo, 0.0) << n;
    EXPECT_EQ(wilson95(n, n).hi, 1.0) << n;
    EXPECT_NEAR(wilson95(0, n).hi, z2 / (n + z2), 1e-12) << n;
  }
}

}  // namespace
}  // namespace shatter::lg
