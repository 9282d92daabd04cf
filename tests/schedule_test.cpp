// Only the effects a scene calls for: the schedule of five scenes holds exactly the systems
// their content needs (the oracle is the list written here from each scene's content, not
// derived from the engine's own predicates).
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <type_traits>

#include "engine/setup/builder.h"
#include "engine/run/schedule.h"
#include "engine/core/state_columns.h"
#include "systems/lanes/kernels.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::plate_scene;
using testing::world_from;

std::set<std::string> scheduled(const World& w) {
  std::set<std::string> names;
  const Schedule schedule(w.model);
  for (const System* s : schedule.systems()) names.insert(s->name);
  return names;
}

// Step n of a world, sampled every `sample_every` steps.
// The 4 mm beam (every force system, contact, supports) with random velocities of up to
// amplitude / 2 m/s added to its free nodes.
World shaken_beam(uint64_t seed, double amplitude) {
  const SceneSpec spec =
      load_scene_file(std::string(SHATTER_SOURCE_DIR) + "/scenes/lg-beam/ANG-FTG.toml",
                      {"bodies.top.refine.0.size=0.004", "bodies.pvb.refine.0.size=0.004",
                       "bodies.bottom.refine.0.size=0.004", "bodies.impactor.refine.0.size=0.004"});
  World w = build_world(spec);
  uint64_t h = seed;
  for (std::size_t k = 0; k < w.state.nodes.vx.size(); ++k) {
    if (w.model.nodes.constrained[k]) continue;
    h = h * 6364136223846793005ull + 1442695040888963407ull;
    w.state.nodes.vx[k] += amplitude * (static_cast<double>(h >> 11) / 9007199254740992.0 - 0.5);
    w.state.nodes.vy[k] += amplitude * (static_cast<double>((h >> 3) & 0xffff) / 65536.0 - 0.5);
  }
  return w;
}

StepInfo step_of(const World& w, uint64_t n, uint64_t sample_every) {
  StepInfo info = StepInfo::fixed(w.model.dt, n, n % sample_every == 0);
  return info;
}

// Every scene integrates, gathers and accounts energy.
const std::set<std::string> kAlways = {"gather", "central_difference", "energy"};

std::set<std::string> with(std::set<std::string> extra) {
  extra.insert(kAlways.begin(), kAlways.end());
  return extra;
}

TEST(Schedule, ElasticOnly) {
  const World w = world_from(plate_scene(0.1, 0.01, 0.005, 1e-5));
  EXPECT_EQ(scheduled(w), with({"elastic"}));
}

TEST(Schedule, WithFracture) {
  const World w = world_from(plate_scene(0.1, 0.01, 0.005, 1e-5,
                                         "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
                                         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\n"
                                         "fix = [\"x\", \"y\"]\n"));
  EXPECT_EQ(scheduled(w), with({"elastic", "discrete_crack", "fracture_update", "supports"}));
}

TEST(Schedule, WithContact) {
  const std::string text = plate_scene(0.1, 0.01, 0.005, 1e-5,
                                       "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.005\n"
                                       "velocity = [0.0, -1.0]\n"
                                       "shape = { type = \"rectangle\", min = [0.0, 0.011], max = [0.02, 0.02] }\n"
                                       "[contact]\npairs = [[\"plate\", \"block\"]]\n"
                                       "[[sensors]]\nname = \"s\"\npoint = [0.05, 0.0]\nquantities = [\"velocity\"]\n");
  EXPECT_EQ(scheduled(world_from(text)), with({"elastic", "nbs", "potential_contact", "sensors"}));
}

TEST(Schedule, WithPvb) {
  const std::string text =
      "[time]\nend = 1e-5\n[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
      "[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.02, 0.002] }\n";
  EXPECT_EQ(scheduled(world_from(text)), with({"mooney_rivlin"}));
  // Tearing (failure_stress) adds the fracture update, which retires torn elements.
  std::string t2 = text;
  t2.replace(t2.find("density = 1100.0\n"), 17, "density = 1100.0\nfailure_stress = 25e6\n");
  EXPECT_EQ(scheduled(world_from(t2)), with({"mooney_rivlin", "fracture_update"}));
}

TEST(Schedule, FullBeamRunsEverySystem) {
  const SceneSpec spec =
      load_scene_file(std::string(SHATTER_SOURCE_DIR) + "/scenes/lg-beam/ANG-FTG.toml",
                      {"bodies.top.refine.0.size=0.004", "bodies.pvb.refine.0.size=0.004",
                       "bodies.bottom.refine.0.size=0.004", "bodies.impactor.refine.0.size=0.004",
                       "time.viscous=midpoint"});
  const World w = build_world(spec);
  std::set<std::string> all;
  for (const System& s : system_catalogue()) all.insert(s.name);
  EXPECT_EQ(scheduled(w), all);
  EXPECT_EQ(all.size(), 14u);
}

// The gather and the integrator run as one pass over node blocks; the oracle is the step
// with every scheduled system run on its own, one after another in the catalogue's order
// (the force systems too): 200 steps of a jointed plate pulled at one end, on 2 threads,
// give bitwise the same positions and velocities.
TEST(Schedule, FusedNodePassEqualsTheSystemsOneByOne) {
  World a = world_from(plate_scene(0.05, 0.01, 0.002, 1e-3,
                                   "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
                                   "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\n"
                                   "fix = [\"x\", \"y\"]\n"
                                   "[[supports]]\nbody = \"plate\"\nmin = [0.05, 0.0]\nmax = [0.05, 0.01]\n"
                                   "velocity = [2.0, 0.0]\n",
                                   1.0));
  World b = a;
  const Schedule schedule(a.model);
  EXPECT_NE(schedule.describe().find("one pass over node blocks: gather, central_difference"), std::string::npos)
      << schedule.describe();
  tbb::task_arena arena(2);
  for (uint64_t n = 0; n < 200; ++n) {
    const StepInfo info = step_of(a, n, 50);
    arena.execute([&] {
      schedule.step(a.model, a.state, info);
      for (const System* s : schedule.systems())
        if (s->phase != Phase::sample || info.sample) s->run(b.model, b.state, info, Lanes::widest);
    });
  }
  const std::vector<double>* fused[] = {&a.state.nodes.x, &a.state.nodes.y, &a.state.nodes.vx, &a.state.nodes.vy};
  const std::vector<double>* apart[] = {&b.state.nodes.x, &b.state.nodes.y, &b.state.nodes.vx, &b.state.nodes.vy};
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(fused[i]->size(), apart[i]->size());
    EXPECT_EQ(std::memcmp(fused[i]->data(), apart[i]->data(), fused[i]->size() * sizeof(double)), 0) << "column " << i;
  }
  double moved = 0;
  for (std::size_t k = 0; k < a.state.nodes.vx.size(); ++k) moved = std::max(moved, std::abs(a.state.nodes.vx[k]));
  EXPECT_GT(moved, 0.5);  // the pull has reached the plate: the steps did something
}

// Fixed parts: thread p takes the entities whose first node is in node part p. The oracle is
// the one-thread step (one part, every entity in order): 100 steps of the 4 mm laminated
// beam, every force system in it, its nodes set moving at random first, give bitwise the same
// positions and velocities on 3 threads with 3 owned parts, and on 3 threads with a schedule
// made for 2 (equal contiguous parts instead). A part that missed or repeated an entity would
// leave a stale or doubled slot.
TEST(Schedule, FixedPartsGiveTheOneThreadResultsBitwise) {
  World one = shaken_beam(12345, 0.2);
  World owned = one, equal = one;
  const Schedule s1(one.model, 1), s3(owned.model, 3), s2(equal.model, 2);
  const std::string d = s3.describe();
  const std::size_t at = d.find("in 3 fixed parts");
  ASSERT_NE(at, std::string::npos) << d;
  const std::string line = d.substr(at, d.find('\n', at) - at);
  for (const char* name : {"elastic", "mooney_rivlin", "discrete_crack", "potential_contact", "xu_needleman"})
    EXPECT_NE(line.find(name), std::string::npos) << name << " is not in the force phase: " << line;
  tbb::task_arena a1(1), a3(3);
  for (uint64_t n = 0; n < 100; ++n) {
    const StepInfo info = step_of(one, n, 25);
    a1.execute([&] { s1.step(one.model, one.state, info); });
    a3.execute([&] {
      s3.step(owned.model, owned.state, info);
      s2.step(equal.model, equal.state, info);
    });
  }
  for (const World* w : {&owned, &equal}) {
    const std::vector<double>* got[] = {&w->state.nodes.x, &w->state.nodes.y, &w->state.nodes.vx, &w->state.nodes.vy};
    const std::vector<double>* ref[] = {&one.state.nodes.x, &one.state.nodes.y, &one.state.nodes.vx, &one.state.nodes.vy};
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(std::memcmp(got[i]->data(), ref[i]->data(), got[i]->size() * sizeof(double)), 0)
          << (w == &owned ? "owned parts" : "equal parts") << ", column " << i;
  }
}

// Every lane path of the step (elastic, discrete crack, integrator: 8, 4 or 2 lanes as
// far as the CPU has them) against the one-entity paths, on the 4 mm beam with every force
// system, contact and supports, from random velocities: 100 steps give the same nodes and
// slots bit for bit. Exact equality is the oracle (each lane does the one-entity operations
// in their order).
TEST(Schedule, LanesGiveTheOneEntityResultsBitwise) {
  World one = shaken_beam(54321, 0.5);
  const World start = one;
  tbb::task_arena arena(1);
  auto run = [&](World& w, Lanes lanes) {
    const Schedule schedule(w.model, 1, lanes);
    for (uint64_t n = 0; n < 100; ++n) {
      StepInfo info = step_of(w, n, 25);
      arena.execute([&] { schedule.step(w.model, w.state, info); });
    }
  };
  run(one, Lanes::one);
  ASSERT_GT(one.state.contact.a.size(), 0u);
  for (Lanes lanes : {Lanes::two, Lanes::four, Lanes::eight}) {
    World w = start;
    run(w, lanes);
    const std::vector<double>* got[] = {&w.state.nodes.x, &w.state.nodes.y, &w.state.nodes.vx, &w.state.nodes.vy,
                                        &w.state.nodes.fx, &w.state.slots.fx, &w.state.contact.fx};
    const std::vector<double>* ref[] = {&one.state.nodes.x, &one.state.nodes.y, &one.state.nodes.vx,
                                        &one.state.nodes.vy, &one.state.nodes.fx, &one.state.slots.fx,
                                        &one.state.contact.fx};
    for (int i = 0; i < 7; ++i) {
      ASSERT_EQ(got[i]->size(), ref[i]->size()) << "column " << i;
      EXPECT_EQ(std::memcmp(got[i]->data(), ref[i]->data(), got[i]->size() * sizeof(double)), 0)
          << lane_width(lanes) << " lanes, column " << i;
    }
  }
}

}  // namespace
}  // namespace shatter

namespace shatter {
namespace {

bool listed(const std::vector<const char*>& names, const std::string& column) {
  for (const char* w : names) {
    const std::string d = w;
    if (d == column || (d.back() == '/' && column.rfind(d, 0) == 0)) return true;
  }
  return false;
}
bool declared(const System& s, const std::string& column) { return listed(s.writes, column); }

// A glass plate (cracking, tearing at 60 MPa) under a Mooney-Rivlin layer (plane stress,
// tearing at 0.5 MPa) bonded by an interface, both held on the left and pulled to the right,
// the layer also up; a second, damped glass (no tearing stress) pulled at one end, whose
// damping the midpoint system takes; contact among all, a sensor and a probe: every system of
// the catalogue.
std::string every_system_scene() {
  return std::string("[time]\nend = 1e-4\nviscous = \"midpoint\"\n") +
         "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\ndamping = 0.1\nfailure_stress = 60e6\n"
         "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
         "[materials.glass2]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\ndamping = 1.0\n"
         "[materials.glass2.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
         "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\nfailure_stress = 0.5e6\ndamping = 0.1\n"
         "idealisation = \"plane_stress\"\n"
         "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.02, 0.01] }\n"
         "[[bodies]]\nname = \"pulled\"\nmaterial = \"glass2\"\nmesh_size = 0.002\n"
         "shape = { type = \"rectangle\", min = [0.03, 0.0], max = [0.036, 0.004] }\n"
         "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.002\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.01], max = [0.02, 0.012] }\n"
         "[[interfaces]]\nbetween = [\"plate\", \"pvb\"]\nnormal_strength = 1e6\nshear_strength = 1e6\ng1c = 10.0\ng2c = 10.0\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.02, 0.0]\nmax = [0.02, 0.01]\nvelocity = [30.0, 0.0]\n"
         "[[supports]]\nbody = \"pvb\"\nmin = [0.0, 0.01]\nmax = [0.0, 0.012]\nfix = [\"x\", \"y\"]\n"
         "[[supports]]\nbody = \"pvb\"\nmin = [0.02, 0.01]\nmax = [0.02, 0.012]\nvelocity = [30.0, 5.0]\n"
         "[[supports]]\nbody = \"pulled\"\nmin = [0.036, 0.0]\nmax = [0.036, 0.004]\nvelocity = [5.0, 0.0]\n"
         "[[sensors]]\nname = \"s\"\npoint = [0.01, 0.005]\nquantities = [\"stress\", \"velocity\"]\n"
         "[contact]\npairs = \"all\"\nfriction = 0.2\n"
         "[[probes]]\nname = \"p\"\nbetween = [\"plate\", \"pvb\"]\n";
}

// Each system changes only the State columns it declares as writes: each runs alone, in the
// schedule's order, for 1,500 steps (every tenth a sample), and the columns are compared
// before and after it. (Declarations wider than the code are not caught: a declared column
// need not change in this scene; the scene's reach is checked by a few of the pairs.)
TEST(Schedule, SystemsWriteOnlyWhatTheyDeclare) {
  World w = world_from(every_system_scene());
  const Schedule schedule(w.model, 1);
  ASSERT_EQ(schedule.systems().size(), system_catalogue().size());  // every system takes part
  std::set<std::string> seen;
  for (uint64_t n = 0; n < 1500; ++n) {
    StepInfo info = StepInfo::fixed(w.model.dt, n, n % 10 == 0);
    for (const System* s : schedule.systems()) {
      if (s->phase == Phase::sample && !info.sample) continue;
      const auto before = testing::state_bytes(w.state);
      s->run(w.model, w.state, info, Lanes::widest);
      const auto after = testing::state_bytes(w.state);
      for (std::size_t c = 0; c < before.size(); ++c) {
        if (before[c].second == after[c].second) continue;
        ASSERT_TRUE(declared(*s, before[c].first))
            << s->name << " wrote " << before[c].first << ", which it does not declare (step " << n << ")";
        seen.insert(std::string(s->name) + ":" + before[c].first);
      }
    }
    w.state.step = n + 1;
  }
  // The run reached what the systems write only in its later part.
  for (const char* k : {"elastic:triangles/tearing", "mooney_rivlin:triangles/stretch3", "mooney_rivlin:triangles/tearing",
                        "xu_needleman:interface/0/kn", "fracture_update:triangles/alive", "fracture_update:events/dead",
                        "supports:supports/external_work", "sensors:sensor_values", "energy:energy/kinetic",
                        "viscous_midpoint:triangles/damping_dissipated"})
    EXPECT_TRUE(seen.count(k)) << k << " never changed: the scene no longer reaches it";
  std::printf("%zu system-column pairs seen changing, each declared\n", seen.size());
  EXPECT_GT(w.state.events.dead, 0u);
}


// Each system reads only the State columns it declares (reads or writes): every tenth step of
// the same run, each system runs once on the state as it is and once on a copy whose every
// other floating-point column and scalar is NaN and every other flag column flipped; the
// columns it declares as writes must come out bitwise the same. (Index columns, such as the
// contact pairs' offsets, are left as they are: scrambled, a read of one would crash the run
// rather than fail the test.) Mutation-checked: dropping "nodes/vx" from elastic's reads, or
// "joints/failing" from the fracture update's, fails it.
TEST(Schedule, SystemsReadOnlyWhatTheyDeclare) {
  World w = world_from(every_system_scene());
  const Schedule schedule(w.model, 1);
  uint64_t compared = 0;
  for (uint64_t n = 0; n < 1500; ++n) {
    StepInfo info = StepInfo::fixed(w.model.dt, n, n % 20 == 0);
    for (const System* s : schedule.systems()) {
      if (s->phase == Phase::sample && !info.sample) continue;
      if (n % 10 == 0) {
        State other = w.state;
        visit_state(other, [&](const std::string& name, auto& x) {
          if (listed(s->reads, name) || listed(s->writes, name)) return;
          using X = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<X, std::vector<double>>)
            std::fill(x.begin(), x.end(), std::nan(""));
          else if constexpr (std::is_same_v<X, std::vector<uint8_t>>)
            for (auto& v : x) v = v ? 0 : 1;
          else if constexpr (std::is_same_v<X, double>)
            x = std::nan("");
        });
        s->run(w.model, other, info, Lanes::widest);
        s->run(w.model, w.state, info, Lanes::widest);
        const auto a = testing::state_bytes(w.state), b = testing::state_bytes(other);
        for (std::size_t c = 0; c < a.size(); ++c) {
          if (!declared(*s, a[c].first)) continue;
          ASSERT_EQ(a[c].second, b[c].second) << s->name << " wrote " << a[c].first << " differently with the "
                                               << "columns it does not declare scrambled (step " << n << ")";
        }
        ++compared;
      } else {
        s->run(w.model, w.state, info, Lanes::widest);
      }
    }
    w.state.step = n + 1;
  }
  EXPECT_GT(w.state.events.dead, 0u);  // the run reached the tearing and the retirements
  std::printf("%llu system runs compared\n", static_cast<unsigned long long>(compared));
}


// Every name a system declares as a read or a write is a State column of engine/core/
// state_columns.h, or a group of them (a prefix ending in "/"): a misspelt declaration would
// otherwise check nothing.
TEST(Schedule, DeclaredColumnsAreStateColumns) {
  State s;
  std::vector<std::string> columns;
  visit_state(s, [&](const std::string& name, auto&) { columns.push_back(name); });
  for (const System& sys : system_catalogue())
    for (const auto* list : {&sys.reads, &sys.writes})
      for (const char* d : *list) {
        bool found = false;
        for (const auto& c : columns) found = found || listed({d}, c);
        EXPECT_TRUE(found) << sys.name << " declares " << d << ", which names no State column";
      }
}

}  // namespace
}  // namespace shatter
