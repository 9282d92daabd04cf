// accuracy-cost's error floor (apps/accuracy-cost/floor.h) against hand-computed values: the
// sample spread, agreement within the floor (an event that did not occur agrees only with one
// that did not), the cheapest configuration within it, and the Wilson interval against its
// closed form at k = 0 and at one published value.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/accuracy-cost/floor.h"

using namespace shatter::accuracy;

// 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, so sd = sqrt(32 / 7); the NaN is counted
// as missing.
TEST(AccuracyFloor, SpreadOfTheFiniteValues) {
  const Spread s = spread({2, 4, 4, 4, NAN, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_EQ(s.missing, 1);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(32.0 / 7.0));
  EXPECT_TRUE(std::isnan(spread({3.0}).sd));
  EXPECT_EQ(spread({NAN, NAN}).n, 0);
}

// Against the reference 10 with a floor of 1: 10.9 agrees, 11.2 does not; NaN agrees only with
// a NaN reference. The cheapest agreeing configuration is picked by wall time, not by order.
TEST(AccuracyFloor, CheapestConfigurationWithinTheFloor) {
  EXPECT_TRUE(within(10.9, 10.0, 1.0));
  EXPECT_FALSE(within(11.2, 10.0, 1.0));
  EXPECT_FALSE(within(NAN, 10.0, 1.0));
  EXPECT_TRUE(within(NAN, NAN, 1.0));
  EXPECT_FALSE(within(10.0, NAN, 1.0));
  EXPECT_TRUE(within(10.0, 10.0, NAN));
  EXPECT_FALSE(within(10.1, 10.0, NAN));
  const std::vector<double> values{10.0, 10.5, 12.0, 8.8, 10.8}, wall{500, 120, 30, 60, 90};
  EXPECT_EQ(cheapest_within(values, wall, 10.0, 1.0), 4);  // 90 s; 12.0 (30 s) and 8.8 (60 s) lie outside
  EXPECT_EQ(cheapest_within(values, wall, 10.0, 0.1), 0);  // only the reference itself
  EXPECT_EQ(cheapest_within(values, wall, 20.0, 1.0), -1);
}

// k = 0: the interval is [0, z^2 / (n + z^2)]. k = 81 of 263 (Wilson 1927's worked numbers as
// reprinted by Newcombe 1998, example (a)): 0.2553 to 0.3662.
TEST(AccuracyFloor, WilsonInterval) {
  const Proportion zero = wilson(0, 5);
  EXPECT_DOUBLE_EQ(zero.lo, 0.0);
  EXPECT_NEAR(zero.hi, 1.96 * 1.96 / (5 + 1.96 * 1.96), 1e-12);
  const Proportion p = wilson(81, 263);
  EXPECT_NEAR(p.lo, 0.2553, 5e-5);
  EXPECT_NEAR(p.hi, 0.3662, 5e-5);
  EXPECT_TRUE(std::isnan(wilson(0, 0).p));
}
