// Contact force (the NBS broadphase: tests/nbs_test.cpp): a head-on collision of discs, friction on an incline,
// no pass-through at 50 m/s, determinism with many contacts, and the moving-body check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include <spdlog/fmt/fmt.h>

#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "engine/run/schedule.h"
#include "systems/contact_broadphase/nbs.h"
#include "systems/contact_force/potential.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

struct Momentum {
  double px = 0, py = 0, ke = 0;
};
Momentum momentum(const World& w) {
  Momentum m;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    const double ms = w.model.nodes.mass[k];
    m.px += ms * w.state.nodes.vx[k];
    m.py += ms * w.state.nodes.vy[k];
    m.ke += 0.5 * ms * (w.state.nodes.vx[k] * w.state.nodes.vx[k] + w.state.nodes.vy[k] * w.state.nodes.vy[k]);
  }
  return m;
}

// Nodes 3-5 as nodes 0-2 turned by th about node 0 and moved by (dx, dy).
void turned_copy(double px[6], double py[6], double th, double dx, double dy) {
  const double c = std::cos(th), sn = std::sin(th);
  for (int k = 0; k < 3; ++k) {
    px[3 + k] = px[0] + dx + c * (px[k] - px[0]) - sn * (py[k] - py[0]);
    py[3 + k] = py[0] + dy + sn * (px[k] - px[0]) + c * (py[k] - py[0]);
  }
}

// The pair force gives the bits of every edge through the clip (tolerance 0); its length in *len.
::testing::AssertionResult same_as_every_edge(const double px[6], const double py[6], double* len) {
  double fx[6], fy[6], gx[6], gy[6];
  *len = pair_normal_force(px, py, 1e10, fx, fy);
  const double ref = pair_normal_force_every_edge(px, py, 1e10, gx, gy);
  if (std::memcmp(len, &ref, sizeof ref) != 0) return ::testing::AssertionFailure() << "length " << *len << " against " << ref;
  if (std::memcmp(fx, gx, sizeof fx) != 0 || std::memcmp(fy, gy, sizeof fy) != 0)
    return ::testing::AssertionFailure() << "the forces differ";
  return ::testing::AssertionSuccess();
}

}  // namespace

// Two undamped glass discs collide head on (5 and -3 m/s): momentum is conserved to 1e-12
// of |m v|, and after separation the kinetic energy is at least 99 % of the initial one
// (the rest rings on as elastic vibration, which E_kin + E_strain accounts for).
TEST(Contact, DiscCollisionConservesMomentumAndEnergy) {
  const std::string s = contact_header(6e-5) + disc_body("left", -0.0101, 0.0, 0.01, 5.0, 0.0, 0.001) +
                        disc_body("right", 0.0101, 0.0, 0.01, -3.0, 0.0, 0.001) + "[contact]\npairs = \"all\"\n";
  World w = world_from(s);
  const Momentum m0 = momentum(w);
  double touch_after = -1;
  const uint64_t steps = static_cast<uint64_t>(6e-5 / w.model.dt);
  advance(w, steps, 2, 10, [&](const World& wd, double t) {
    for (uint8_t v : wd.state.contact.touching)
      if (v) touch_after = t;
  });
  const Momentum m1 = momentum(w);
  const double scale = w.model.nodes.mass[0] * w.model.nodes.size() * 5.0;
  EXPECT_LT(std::abs(m1.px - m0.px) / scale, 1e-12);
  EXPECT_LT(std::abs(m1.py - m0.py) / scale, 1e-12);
  ASSERT_GT(touch_after, 0) << "the discs never touched";
  bool separated = true;
  for (uint8_t v : w.state.contact.touching) separated = separated && !v;
  EXPECT_TRUE(separated);
  EXPECT_GT(m1.ke / m0.ke, 0.99);
  std::printf("discs: momentum change %.3g (relative), kinetic energy after %.4f of before\n",
              std::abs(m1.px - m0.px) / scale, m1.ke / m0.ke);
}

// The pair force leaves out, before their divisions, the edges whose ends are both outside
// one side of the other triangle. On 20,000 random pairs (neighbours across a shared edge, exactly
// or with a small overlap or gap, and pairs at random offsets and turns) it gives the bits of taking
// every edge through the clip (tolerance 0: a left-out edge integrates nothing).
TEST(Contact, OutsideEdgesLeftOutGiveTheSameForces) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int touching = 0, near = 0;
  for (int i = 0; i < 20000; ++i) {
    double px[6], py[6];
    const double ax = u(rng), ay = u(rng);
    px[0] = ax, py[0] = ay;
    px[1] = ax + 1 + 0.3 * u(rng), py[1] = ay + 0.3 * u(rng);
    px[2] = ax + 0.5 + 0.3 * u(rng), py[2] = ay + 0.8 + 0.3 * u(rng);
    if (i % 2 == 0) {  // the neighbour across edge 0-1, its nodes moved by up to 2 % of the size
      const double e = i % 4 == 0 ? 0.0 : 0.02;  // every fourth shares the edge exactly
      px[3] = px[1] + e * u(rng), py[3] = py[1] + e * u(rng);
      px[4] = px[0] + e * u(rng), py[4] = py[0] + e * u(rng);
      px[5] = 0.5 * (px[0] + px[1]) + 0.3 * u(rng), py[5] = py[0] - 0.8 + 0.3 * u(rng);
    } else {  // the same triangle turned and moved by up to its size
      const double th = M_PI * u(rng), dx = u(rng), dy = u(rng);
      turned_copy(px, py, th, dx, dy);
    }
    double len = 0;
    ASSERT_TRUE(same_as_every_edge(px, py, &len)) << i;
    touching += len > 0;
    near += len == 0 && !boxes_apart(px, py);
  }
  EXPECT_GT(touching, 5000);
  EXPECT_GT(near, 1000);
  std::printf("outside edges: %d of 20000 pairs touching, %d with boxes overlapping and no force\n", touching, near);
}

// The outside-edge skip where a cracked ply's neighbours lie: on 40,000 pairs whose boxes overlap
// (the neighbour across a shared edge moved off along its normal by 10^-10 to 10^-2 of the size,
// or pressed into it by as much, turned by up to 0.01 rad, and pairs at random offsets and
// turns, at the beam's size and place), the pair force gives the bits of taking every edge
// through the clip (tolerance 0), touching and not.
TEST(Contact, NearPairsGiveTheBitsOfEveryEdgeThroughTheClip) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int overlapping = 0, touching = 0;
  for (int i = 0; i < 40000; ++i) {
    double px[6], py[6];
    const double ax = 0.4 * u(rng), ay = 0.4 * u(rng), size = 1e-3 * (1 + 0.5 * u(rng));
    px[0] = ax, py[0] = ay;
    px[1] = ax + size * (1 + 0.3 * u(rng)), py[1] = ay + size * 0.3 * u(rng);
    px[2] = ax + size * (0.5 + 0.3 * u(rng)), py[2] = ay + size * (0.8 + 0.3 * u(rng));
    const double gap = std::pow(10.0, -10 + 8 * (0.5 + 0.5 * u(rng))) * (i % 3 == 1 ? -1 : 1);
    if (i % 3 != 2) {  // the neighbour across edge 0-1, off along its outward normal by `gap` times the size
      const double ex = px[1] - px[0], ey = py[1] - py[0], el = std::hypot(ex, ey);
      const double nx = ey / el, ny = -ex / el, th = 0.01 * u(rng), c = std::cos(th), sn = std::sin(th);
      const double q[3][2] = {{px[1], py[1]}, {px[0], py[0]}, {0.5 * (px[0] + px[1]) + size * 0.3 * u(rng),
                                                                py[0] - size * (0.8 + 0.3 * u(rng))}};
      for (int k = 0; k < 3; ++k) {  // turned about the edge's midpoint, then moved
        const double rx = q[k][0] - 0.5 * (px[0] + px[1]), ry = q[k][1] - 0.5 * (py[0] + py[1]);
        px[3 + k] = 0.5 * (px[0] + px[1]) + c * rx - sn * ry + gap * size * nx;
        py[3 + k] = 0.5 * (py[0] + py[1]) + sn * rx + c * ry + gap * size * ny;
      }
    } else {  // the same triangle turned and moved by up to its size
      const double th = M_PI * u(rng), dx = size * u(rng), dy = size * u(rng);
      turned_copy(px, py, th, dx, dy);
    }
    if (boxes_apart(px, py)) continue;
    ++overlapping;
    double len = 0;
    ASSERT_TRUE(same_as_every_edge(px, py, &len)) << i << " gap " << gap;
    touching += len > 0;
  }
  EXPECT_GT(overlapping, 20000);
  EXPECT_GT(touching, 5000);
  EXPECT_GT(overlapping - touching, 2000);  // boxes overlapping, no force: the skip's own case
  std::printf("near pairs: %d with overlapping boxes, %d of them touching\n", overlapping, touching);
}

// Pairs whose last evaluation left them all +0 skip the pair loop while their boxes stay
// apart, and skip its friction and writes where the normal force gives none. Two discs collide with friction and separate: the world that skips gives the bits of
// one that evaluates every pair every step (tolerance 0: the skip only leaves out writes of the
// values a pair already holds), with pairs skipped before, during and after the contact.
TEST(Contact, QuietPairsSkippedGiveTheEvaluatedBits) {
  const std::string s = contact_header(6e-5) + disc_body("left", -0.0101, 0.0, 0.01, 5.0, 0.0, 0.001) +
                        disc_body("right", 0.0101, 0.0, 0.01, -3.0, 0.0, 0.001) + "[contact]\npairs = \"all\"\nfriction = 0.3\n";
  World a = world_from(s), b = world_from(s);
  const Schedule sa(a.model, 1), sb(b.model, 1);
  const uint64_t steps = static_cast<uint64_t>(6e-5 / a.model.dt);
  uint64_t skipped = 0, skipped_after_touching = 0, skipped_overlapping = 0;
  std::vector<uint8_t> touched;
  for (uint64_t i = 0; i < steps; ++i) {
    StepInfo info = StepInfo::fixed(a.model.dt, i, i % 10 == 0);
    const auto& C = a.state.contact;
    if (touched.size() != C.a.size()) touched.assign(C.a.size(), 0);  // the list changed: count afresh
    for (std::size_t k = 0; k < C.a.size(); ++k) {
      double px[6], py[6];
      const auto& T = a.model.triangles;
      const uint32_t nd[6] = {T.n0[C.a[k]], T.n1[C.a[k]], T.n2[C.a[k]], T.n0[C.b[k]], T.n1[C.b[k]], T.n2[C.b[k]]};
      for (int j = 0; j < 6; ++j) px[j] = a.state.nodes.x[nd[j]], py[j] = a.state.nodes.y[nd[j]];
      const bool skip = C.quiet[k] && boxes_apart(px, py);
      skipped += skip;
      if (C.quiet[k] && !skip) {  // skipped after the normal force where it gives none
        double fx[6], fy[6];
        skipped_overlapping += !(pair_normal_force(px, py, a.model.contact.normal_penalty[C.law[k]], fx, fy) > 0);
      }
      skipped_after_touching += skip && touched[k];
      touched[k] = touched[k] || C.touching[k];
    }
    sa.step(a.model, a.state, info);
    std::fill(b.state.contact.quiet.begin(), b.state.contact.quiet.end(), 0);  // evaluate every pair
    sb.step(b.model, b.state, info);
    a.state.step = b.state.step = i + 1;
  }
  auto same = [](const auto& u, const auto& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
  };
  EXPECT_TRUE(same(a.state.nodes.x, b.state.nodes.x) && same(a.state.nodes.y, b.state.nodes.y));
  EXPECT_TRUE(same(a.state.nodes.vx, b.state.nodes.vx) && same(a.state.nodes.vy, b.state.nodes.vy));
  const auto &P = a.state.contact, &Q = b.state.contact;
  EXPECT_TRUE(same(P.fx, Q.fx) && same(P.fy, Q.fy) && same(P.ffx, Q.ffx) && same(P.ffy, Q.ffy));
  EXPECT_TRUE(same(P.slip, Q.slip) && same(P.spring_energy, Q.spring_energy) && same(P.touching, Q.touching));
  EXPECT_TRUE(same(P.normal_work, Q.normal_work) && same(P.friction_work, Q.friction_work));
  EXPECT_TRUE(a.state.energy.contact == b.state.energy.contact && a.state.energy.dissipated_friction == b.state.energy.dissipated_friction);
  EXPECT_GT(skipped, 10 * steps) << "few pairs skipped";
  EXPECT_GT(skipped_after_touching, steps) << "no pair went quiet after touching";
  EXPECT_GT(skipped_overlapping, 300u) << "few quiet pairs skipped after the normal force";
  std::printf("quiet pairs: %llu pair-steps skipped of %llu steps, %llu after touching, %llu more after the normal force\n",
              (unsigned long long)skipped, (unsigned long long)steps, (unsigned long long)skipped_after_touching,
              (unsigned long long)skipped_overlapping);
}

// A glass block (10 x 5 mm) on a fixed glass plate under gravity tilted by theta (the same as
// an incline): with tan theta > mu it slides at g (sin theta - mu cos theta), within 2 %;
// with tan theta < mu it sticks: it creeps less than 1e-7 m in 2 ms (the friction spring's
// elastic give, m g sin theta / (k_t L), is ~1e-13 m; the bound allows for contact ringing).
TEST(Contact, BlockOnInclineWithFriction) {
  const double g = 9.81, mu = 0.3;
  for (double theta_deg : {30.0, 10.0}) {
    const double th = theta_deg * M_PI / 180;
    const std::string s =
        contact_header(2e-3) + fmt::format("[gravity]\nacceleration = [{}, {}]\n", g * std::sin(th), -g * std::cos(th)) +
        "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
        "shape = { type = \"rectangle\", min = [-0.02, -0.004], max = [0.04, 0.0] }\n"
        "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.0025\n"
        "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.01, 0.005] }\n"
        "[[supports]]\nbody = \"plate\"\nmin = [-0.02, -0.004]\nmax = [0.04, 0.0]\nfix = [\"x\", \"y\"]\n" +
        fmt::format("[contact]\nfriction = {}\npairs = [[\"plate\", \"block\"]]\n", mu);
    World w = world_from(s);
    std::vector<uint32_t> block;
    for (uint32_t k = 0; k < w.model.nodes.size(); ++k)
      if (w.model.bodies.name[w.model.nodes.body[k]] == "block") block.push_back(k);
    auto mean = [&](const std::vector<double>& v) {
      double a = 0, m = 0;
      for (uint32_t k : block) a += w.model.nodes.mass[k] * v[k], m += w.model.nodes.mass[k];
      return a / m;
    };
    const uint64_t steps = static_cast<uint64_t>(2e-3 / w.model.dt);
    advance(w, steps, 2, 0);
    const double x_end = mean(w.state.nodes.x), v_end = mean(w.state.nodes.vx);
    const double T = steps * w.model.dt;
    if (std::tan(th) > mu) {
      const double expected = g * (std::sin(th) - mu * std::cos(th));
      // v = a t from rest: the mean acceleration over the run.
      EXPECT_NEAR(v_end / T / expected, 1.0, 0.02) << theta_deg << " degrees";
      std::printf("incline %.0f deg: acceleration %.4f m/s^2, expected %.4f\n", theta_deg, v_end / T, expected);
    } else {
      const double x0 = 0.005;  // block centroid x at rest
      EXPECT_LT(std::abs(x_end - x0), 1e-7) << theta_deg << " degrees";
      std::printf("incline %.0f deg: creep %.3g m in %.3g s\n", theta_deg, x_end - x0, T);
    }
  }
}

// A 5 mm glass block at 50 m/s hits a fixed glass plate (element size 1 mm): it never
// passes through; the deepest node of the block stays above the plate's face by more than
// -0.5 element sizes (a penetration of half an element at the most), and it rebounds.
TEST(Contact, NoPassThroughAt50MetresPerSecond) {
  const std::string s =
      contact_header(4e-5) +
      "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
      "shape = { type = \"rectangle\", min = [-0.02, -0.005], max = [0.02, 0.0] }\n"
      "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.001\nvelocity = [0.0, -50.0]\n"
      "shape = { type = \"rectangle\", min = [-0.0025, 0.0002], max = [0.0025, 0.0052] }\n"
      "[[supports]]\nbody = \"plate\"\nmin = [-0.02, -0.005]\nmax = [0.02, -0.005]\nfix = [\"x\", \"y\"]\n"
      "[contact]\npairs = \"all\"\n";
  World w = world_from(s);
  double deepest = 1;
  const uint64_t steps = static_cast<uint64_t>(4e-5 / w.model.dt);
  advance(w, steps, 2, 1, [&](const World& wd, double) {
    for (uint32_t k = 0; k < wd.model.nodes.size(); ++k)
      if (wd.model.nodes.body[k] == 1) deepest = std::min(deepest, wd.state.sample.y[k]);
  });
  double vy = 0, m = 0;
  for (uint32_t k = 0; k < w.model.nodes.size(); ++k)
    if (w.model.nodes.body[k] == 1) vy += w.model.nodes.mass[k] * w.state.nodes.vy[k], m += w.model.nodes.mass[k];
  EXPECT_GT(deepest, -0.5e-3) << "penetration " << -deepest << " m";
  EXPECT_GT(vy / m, 0.0) << "the block did not rebound";
  std::printf("50 m/s: deepest penetration %.3g m (%.2f element sizes), rebound %.2f m/s\n", -deepest, -deepest / 1e-3, vy / m);
}

// Many contacts (six discs in a ring, all converging): 1 and 2 threads bitwise identical.
TEST(Contact, DeterministicWithManyContacts) {
  std::string s = contact_header(4e-5);
  s.replace(s.find("[output]\n"), 9, "[output]\nframes_every = 1e-5\n");
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6;
    s += disc_body("d" + std::to_string(i), 0.0125 * std::cos(a), 0.0125 * std::sin(a), 0.006, -20 * std::cos(a), -20 * std::sin(a), 0.0012);
  }
  s += "[contact]\npairs = \"all\"\nfriction = 0.2\n";
  auto run = [&](int threads, const char* name) {
    World w = world_from(s);
    RunOptions o;
    o.threads = threads;
    o.output = temp_path(name);
    run_simulation(w, o, nullptr);
    return std::make_pair(o.output, w.state.contact.searches);
  };
  const auto [p1, n1] = run(1, "shatter_contact_1.h5");
  const auto [p2, n2] = run(2, "shatter_contact_2.h5");
  EXPECT_EQ(n1, n2);
  H5File a = H5File::open_read(p1), b = H5File::open_read(p2);
  const auto names = list_datasets(a);
  ASSERT_EQ(names, list_datasets(b));
  for (const auto& d : names) EXPECT_TRUE(read_raw(a, d) == read_raw(b, d)) << "dataset " << d << " differs";
  const auto pairs = a.read_doubles("/series/counts/touching_pairs");
  EXPECT_GT(*std::max_element(pairs.begin(), pairs.end()), 10.0) << "not many contacts";
}

// A body moving towards another with no contact pair is refused, naming both.
TEST(Contact, MovingBodyWithoutContactIsRefused) {
  const std::string s = contact_header(1e-5) + disc_body("left", -0.0101, 0.0, 0.01, 5.0, 0.0, 0.002) +
                        disc_body("right", 0.0101, 0.0, 0.01, 0.0, 0.0, 0.002);
  try {
    world_from(s);
    FAIL() << "accepted";
  } catch (const SceneError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("\"left\" moves towards body \"right\""), std::string::npos) << w;
    EXPECT_EQ(e.key, "bodies[0].velocity");
  }
  // Moving away is fine.
  EXPECT_NO_THROW(world_from(contact_header(1e-5) + disc_body("left", -0.0101, 0.0, 0.01, -5.0, 0.0, 0.002) +
                             disc_body("right", 0.0101, 0.0, 0.01, 0.0, 0.0, 0.002)));
}

// 2D Hertz: a steel cylinder (R = 40 mm, the impactor's head) pressed slowly onto a glass
// block in plane strain. At two loads the contact half-width from the second moment of the
// block's contact forces, a = 2 sqrt(sum f x^2 / sum f) (for p = p0 sqrt(1 - x^2/a^2) the
// second moment is a^2/4), is within 5 % of a = sqrt(4 P R / (pi E*)), 1/E* = sum (1-nu^2)/E
// (validation.md section 3); and the profile matches p0 sqrt(1 - x^2/a^2) with an RMS error
// below 15 % of p0 (the nodal forces are lumped over 0.1 mm of a 1 mm half-width).
TEST(Contact, HertzLineContact) {
  const double R = 0.04, v = 0.4;
  const std::string s =
      std::string("[time]\nend = 1.1e-4\n") +
      "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\nidealisation = \"plane_strain\"\ndamping = 0.5\n"
      "[materials.steel]\ndensity = 7850.0\nyoung = 200.0e9\npoisson = 0.3\nidealisation = \"plane_strain\"\ndamping = 0.5\n"
      "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [-0.01, -0.01], max = [0.01, 0.0] }\n"
      "[[bodies.refine]]\nmin = [-0.0025, -0.0008]\nmax = [0.0025, 0.0]\nsize = 0.0001\n"
      "[[bodies]]\nname = \"cylinder\"\nmaterial = \"steel\"\nmesh_size = 0.004\n"
      "shape = { type = \"impactor\", tip = [0.0, 0.0], width = 0.08, height = 0.045, radius = 0.04 }\n"
      "[[bodies.refine]]\nmin = [-0.0025, 0.0]\nmax = [0.0025, 0.0008]\nsize = 0.0001\n"
      "[[supports]]\nbody = \"block\"\nmin = [-0.01, -0.01]\nmax = [0.01, -0.01]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"cylinder\"\nmin = [-0.04, 0.045]\nmax = [0.04, 0.045]\n" +
      fmt::format("velocity = [0.0, {}]\n", -v) +
      "[contact]\npairs = [[\"block\", \"cylinder\"]]\n"
      "[[probes]]\nname = \"load\"\nkind = \"contact_force\"\nbetween = [\"block\", \"cylinder\"]\n";
  World w = world_from(s);
  const double Es = 1.0 / ((1 - 0.04) / 70e9 + (1 - 0.09) / 200e9);
  // Per block node: the contact force it receives (from the pair slots, through the incidence).
  auto block_forces = [&](const World& wd, std::vector<double>& fy) {
    fy.assign(wd.model.nodes.size(), 0.0);
    const auto& C = wd.state.contact;
    for (std::size_t k = 0; k < wd.model.nodes.size(); ++k)
      for (uint32_t i = C.offsets[k]; i < C.offsets[k + 1]; ++i) fy[k] += C.fy[C.slots[i]];
  };
  std::vector<std::pair<double, double>> checks;  // (P, a measured)
  const double targets[2] = {0.6e6, 1.0e6};      // N/m: half-widths of about 0.75 and 0.97 mm
  int next = 0;
  double rms_at_second = -1;
  const uint64_t steps = static_cast<uint64_t>(1.1e-4 / w.model.dt);  // the second load comes at about 1.0e-4 s
  double reached = 0;
  advance(w, steps, 2, 20, [&](const World& wd, double t) {
    if (next >= 2) return;
    reached = t;
    const double P = wd.state.contact.probe_fy[0];  // on the block from the cylinder: downwards
    if (-P < targets[next]) return;
    std::vector<double> fy;
    block_forces(wd, fy);
    double s0 = 0, s2 = 0;
    for (std::size_t k = 0; k < fy.size(); ++k) {
      if (wd.model.nodes.body[k] != 0 || fy[k] >= 0) continue;
      s0 += -fy[k];
      s2 += -fy[k] * wd.state.nodes.x[k] * wd.state.nodes.x[k];
    }
    const double a = 2 * std::sqrt(s2 / s0);
    checks.push_back({s0, a});
    if (next == 1) {
      // Profile: nodal force over its tributary length (0.1 mm) against the Hertz pressure.
      const double p0 = 2 * s0 / (M_PI * a);
      double err2 = 0;
      int cnt = 0;
      for (std::size_t k = 0; k < fy.size(); ++k) {
        if (wd.model.nodes.body[k] != 0 || std::abs(wd.model.nodes.y0[k]) > 1e-12) continue;
        const double x = wd.state.nodes.x[k];
        if (std::abs(x) > 0.8 * a) continue;  // the edges of the zone are where lumping errs most
        const double p = -fy[k] / 1e-4, ph = p0 * std::sqrt(1 - x * x / (a * a));
        err2 += (p - ph) * (p - ph);
        ++cnt;
      }
      rms_at_second = cnt ? std::sqrt(err2 / cnt) / p0 : 1.0;
    }
    ++next;
  });
  ASSERT_EQ(checks.size(), 2u) << "the loads were not reached";
  for (const auto& [P, a] : checks) {
    const double hertz = std::sqrt(4 * P * R / (M_PI * Es));
    std::printf("Hertz: P = %.4g N/m, a = %.4g mm, Hertz %.4g mm (ratio %.4f)\n", P, a * 1e3, hertz * 1e3, a / hertz);
    EXPECT_NEAR(a / hertz, 1.0, 0.05);
  }
  std::printf("Hertz profile RMS error %.3f of p0 (second load reached at %.3g s)\n", rms_at_second, reached);
  EXPECT_LT(rms_at_second, 0.15);
}
