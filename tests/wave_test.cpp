// P wave along a 1 m x 10 mm glass bar: arrival at 0.5 m at the plane-stress P speed.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

// The left end is driven at 1 m/s along the bar from t = 0; the top and bottom faces are
// on rollers (y fixed), so the motion is a plane wave with eps_yy = 0, whose speed in a
// plane-stress continuum is c_P = sqrt(E / (rho (1 - nu^2))) = 5400.6 m/s for glass
// (validation.md section 1). The arrival at x = 0.5 m is taken where the particle velocity
// crosses half the driven velocity (the centre of the front; numerical dispersion spreads
// the front symmetrically about it to first order). Required: within 2 % of 0.5 / c_P.
// (With free faces the long-wave speed would be the bar speed sqrt(E/rho) = 5291.5 m/s,
// 2 % lower: the rollers make the oracle exact rather than asymptotic.)
TEST(Wave, PWaveArrivalAtHalfMetre) {
  const double E = 70e9, nu = 0.2, rho = 2500;
  const double cp = std::sqrt(E / (rho * (1 - nu * nu)));
  const std::string extra =
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [1.0, 0.0]\nfix = [\"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.01]\nmax = [1.0, 0.01]\nfix = [\"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nvelocity = [1.0, 0.0]\n"
      "[[sensors]]\nname = \"mid\"\npoint = [0.5, 0.005]\nquantities = [\"velocity\"]\n";
  World w = world_from(plate_scene(1.0, 0.01, 0.002, 1.2e-4, extra));
  const double expected = 0.5 / cp;
  const uint64_t steps = static_cast<uint64_t>(1.3 * expected / w.model.dt);
  double arrival = -1, prev_t = 0, prev_v = 0;
  advance(w, steps, 2, 1, [&](const World& wd, double t) {
    const double v = wd.state.sensor_values[0];
    if (arrival < 0 && v >= 0.5) arrival = prev_t + (0.5 - prev_v) / (v - prev_v) * (t - prev_t);
    prev_t = t;
    prev_v = v;
  });
  ASSERT_GT(arrival, 0) << "the front never reached the sensor";
  std::printf("P wave: arrival %.5g s at 0.5 m, expected %.5g s (ratio %.4f)\n", arrival, expected, arrival / expected);
  EXPECT_NEAR(arrival / expected, 1.0, 0.02) << "arrival " << arrival << " s, expected " << expected << " s";
}
