#include "engine/run/schedule.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "engine/core/parts.h"
#include "engine/core/subcycling.h"
#include "systems/contact_broadphase/nbs.h"
#include "systems/contact_force/potential.h"
#include "systems/energy/energy.h"
#include "systems/fracture_update/fracture_update.h"
#include "systems/joint_law/discrete_crack.h"
#include "systems/joint_law/xu_needleman.h"
#include "systems/probe_peak/probe_peak.h"
#include "systems/gather/gather.h"
#include "systems/integrator/central_difference.h"
#include "systems/internal_force/elastic.h"
#include "systems/internal_force/mooney_rivlin.h"
#include "systems/internal_force/viscous_midpoint.h"
#include "systems/lanes/kernels.h"
#include "systems/sensors/sensors.h"
#include "systems/supports/supports.h"

namespace shatter {

namespace {
const char* phase_name(Phase p) {
  switch (p) {
    case Phase::broadphase: return "broadphase";
    case Phase::force: return "force";
    case Phase::gather: return "gather";
    case Phase::viscous: return "viscous";
    case Phase::integrate: return "integrate";
    case Phase::constrain: return "constrain";
    case Phase::update: return "update";
    case Phase::sample: return "sample";
  }
  return "?";
}
}  // namespace

const std::vector<System>& system_catalogue() {
  static const std::vector<System> catalogue{
      {"nbs", Phase::broadphase, {"nodes/x", "nodes/y", "triangles/alive", "joints/broken", "contact/"},
       {"contact/"},
       [](const Model& m) { return m.contact.any; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { nbs_broadphase(m, s, i); }},
      {"elastic", Phase::force, {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "triangles/alive"},
       {"slots/fx", "slots/fy", "triangles/sxx", "triangles/syy", "triangles/sxy", "triangles/strain_energy",
        "triangles/damping_dissipated", "triangles/tearing"},
       [](const Model& m) { return m.elastic_end > m.elastic_begin; },
       [](const Model& m, State& s, const StepInfo& i, Lanes l) { elastic_force(m, s, i, m.elastic_begin, m.elastic_end, l); },
       nullptr,
       [](const Model& m, State& s, const StepInfo& i, Lanes l, Part p) {
         elastic_force(m, s, i, m.elastic_begin, m.elastic_end, l, p);
       },
       [](const Model& m) { return Run{m.elastic_begin, m.elastic_end}; },
       [](const Model& m, uint32_t t) { return m.triangles.n0[t]; },
       [](const Model& m, uint32_t t) { return m.triangles.level[t]; }},
      {"mooney_rivlin", Phase::force, {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "triangles/alive", "triangles/stretch3"},
       {"slots/fx", "slots/fy", "triangles/sxx", "triangles/syy", "triangles/sxy", "triangles/strain_energy",
        "triangles/damping_dissipated", "triangles/stretch3", "triangles/tearing", "triangles/unstable"},
       [](const Model& m) { return m.mr_end > m.mr_begin; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { mooney_rivlin(m, s, i); },
       nullptr,
       [](const Model& m, State& s, const StepInfo& i, Lanes, Part p) { mooney_rivlin(m, s, i, p); },
       [](const Model& m) { return Run{m.mr_begin, m.mr_end}; },
       [](const Model& m, uint32_t t) { return m.triangles.n0[t]; },
       [](const Model& m, uint32_t t) { return m.triangles.level[t]; }},
      {"discrete_crack", Phase::force, {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "joints/broken", "joints/dmax0",
                                         "joints/dmax1", "joints/dmax2", "joints/unreached"},
       {"slots/fx", "slots/fy", "joints/dmax0", "joints/dmax1", "joints/dmax2", "joints/failing", "joints/work",
        "joints/stored", "joints/onset"},
       [](const Model& m) { return m.crack_end > m.crack_begin; },
       [](const Model& m, State& s, const StepInfo& i, Lanes l) { discrete_crack(m, s, i, l); },
       nullptr,
       [](const Model& m, State& s, const StepInfo& i, Lanes l, Part p) { discrete_crack(m, s, i, l, p); },
       [](const Model& m) { return Run{m.crack_begin, m.crack_end}; },
       [](const Model& m, uint32_t j) { return m.joints.i0[j]; },
       [](const Model& m, uint32_t j) { return m.joints.level[j]; }},
      {"potential_contact", Phase::force, {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "triangles/alive", "contact/a",
                                            "contact/b", "contact/law", "contact/slip"},
       {"contact/fx", "contact/fy", "contact/ffx", "contact/ffy", "contact/slip", "contact/normal_work",
        "contact/friction_work", "contact/spring_energy", "contact/touching"},
       [](const Model& m) { return m.contact.any; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { potential_contact(m, s, i); },
       nullptr,
       [](const Model& m, State& s, const StepInfo& i, Lanes, Part p) { potential_contact(m, s, i, p); }},
      {"xu_needleman", Phase::force, {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "joints/broken", "interface/"},
       {"slots/fx", "slots/fy", "interface/", "joints/failing", "joints/work", "joints/stored"},
       [](const Model& m) { return m.xn_end > m.xn_begin; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { xu_needleman(m, s, i); },
       nullptr,
       [](const Model& m, State& s, const StepInfo& i, Lanes, Part p) { xu_needleman(m, s, i, p); },
       [](const Model& m) { return Run{m.xn_begin, m.xn_end}; },
       [](const Model& m, uint32_t j) { return m.joints.i0[j]; },
       [](const Model& m, uint32_t j) { return m.joints.level[j]; }},
      {"gather", Phase::gather, {"slots/fx", "slots/fy", "contact/fx", "contact/fy", "contact/offsets", "contact/slots"},
       {"nodes/fx", "nodes/fy"},
       [](const Model& m) { return m.nodes.size() > 0; },
       [](const Model& m, State& s, const StepInfo&, Lanes) { gather_forces(m, s); },
       [](const Model& m, State& s, const StepInfo& i, Lanes, std::size_t b, std::size_t e) { gather_nodes(m, s, b, e, i.n); }},
      {"central_difference", Phase::integrate, {"nodes/fx", "nodes/fy"},
       {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "sample/"},
       [](const Model& m) { return m.nodes.size() > 0; },
       [](const Model& m, State& s, const StepInfo& i, Lanes l) { central_difference(m, s, i, l); },
       [](const Model& m, State& s, const StepInfo& i, Lanes l, std::size_t b, std::size_t e) {
         central_difference_nodes(m, s, i, l, b, e);
       }},
      {"viscous_midpoint", Phase::viscous,
       {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "nodes/fx", "nodes/fy", "triangles/alive"},
       {"nodes/fx", "nodes/fy", "nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "sample/", "triangles/damping_dissipated",
        "triangles/sxx", "triangles/syy", "triangles/sxy"},
       [](const Model& m) {
         const auto& v = m.materials.viscous_midpoint;
         return std::find(v.begin(), v.end(), uint8_t{1}) != v.end();
       },
       [](const Model& m, State& s, const StepInfo& i, Lanes l) { viscous_midpoint(m, s, i, l); },
       nullptr,
       [](const Model& m, State& s, const StepInfo& i, Lanes l, Part p) { viscous_midpoint(m, s, i, l, p); },
       [](const Model& m) { return Run{m.elastic_begin, m.elastic_end}; },
       [](const Model& m, uint32_t t) { return m.triangles.n0[t]; },
       [](const Model& m, uint32_t t) { return m.triangles.level[t]; }},
      {"supports", Phase::constrain, {"nodes/fx", "nodes/fy", "supports/external_work"},
       {"nodes/x", "nodes/y", "nodes/vx", "nodes/vy", "sample/", "supports/external_work", "supports/work_at_sample"},
       [](const Model& m) { return m.supports.size() > 0; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { apply_supports(m, s, i); }},
      {"fracture_update", Phase::update, {"joints/failing", "joints/broken", "triangles/tearing", "triangles/alive",
                                          "nodes/x", "nodes/y", "interface/work_normal", "interface/work_shear",
                                          "joints/onset"},
       {"joints/broken", "triangles/alive", "events/", "interface/mode_ratio", "contact/refresh", "joints/unreached",
        "joints/onset"},
       [](const Model& m) { return m.joints.size() > 0 || m.any_tearing; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { fracture_update(m, s, i); }},
      {"probe_peak", Phase::update, {"contact/a", "contact/b", "contact/fx", "contact/fy", "contact/probe_peak_run"},
       {"contact/probe_peak_run", "contact/probe_peak", "contact/probe_fx", "contact/probe_fy"},
       [](const Model& m) { return !m.contact.probe_name.empty(); },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { track_probe_peaks(m, s, i); }},
      {"energy", Phase::sample, {"sample/", "triangles/strain_energy", "triangles/damping_dissipated", "joints/work",
                                 "joints/stored", "supports/work_at_sample", "contact/", "triangles/unstable"},
       {"energy/"},
       [](const Model& m) { return m.nodes.size() > 0; },
       [](const Model& m, State& s, const StepInfo&, Lanes) { sum_energy(m, s); }},
      {"sensors", Phase::sample,
       {"triangles/sxx", "triangles/syy", "triangles/sxy", "sample/", "nodes/fx", "nodes/fy", "section_filter"},
       {"sensor_values", "section_filter"},
       [](const Model& m) { return m.sensors.size() > 0 || m.sensors.sections() > 0; },
       [](const Model& m, State& s, const StepInfo& i, Lanes) { sample_sensors(m, s, i.t, !i.end_only); }},
  };
  return catalogue;
}

Schedule::Schedule(const Model& model, std::size_t parts, Lanes lanes) : lanes_(lanes) {
  for (const System& s : system_catalogue()) {
    if (!s.needed(model)) continue;
    active_.push_back(&s);
    if (s.phase == Phase::force) force_.push_back(&s);
  }
  if (force_.size() > kMaxForce) throw std::logic_error("schedule: more force systems than kMaxForce");
  // Systems with owned runs first; those that share blocks last (engine/core/parts.h).
  std::stable_partition(force_.begin(), force_.end(), [](const System* s) { return s->entities != nullptr; });
  // Node part p is [n p / P, n (p + 1) / P); an entity belongs to the part of its first node.
  parts_ = parts ? parts : static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  const std::size_t n = model.nodes.size();
  for (const System* s : force_) runs_.push_back(owned_runs(model, *s, n));
  if (!model.nodes.level.empty()) levels_ = model.subcycling;
  for (std::size_t i = 0; levels_ && i < force_.size(); ++i)
    force_levels_.push_back(split_by_level(model, *force_[i], runs_[i]));
  for (const System* s : active_) {
    if (s->phase == Phase::force || s->phase == Phase::broadphase) continue;
    const bool fuse = s->nodes && !passes_.empty() && passes_.back().back()->nodes &&
                      (s->phase == Phase::sample) == (passes_.back().back()->phase == Phase::sample);
    if (fuse) {
      passes_.back().push_back(s);
      continue;
    }
    passes_.push_back({s});
    // A pass of one system over entities fixed to nodes (viscous_midpoint) takes the force
    // phase's parts too.
    pass_runs_.push_back(s->part && s->entities ? owned_runs(model, *s, n) : std::vector<std::vector<Run>>{});
    if (levels_) pass_levels_.push_back(split_by_level(model, *s, pass_runs_.back()));
  }
}

namespace {
// Entity e after the runs (a run grows where e follows it).
void append(std::vector<Run>& runs, uint32_t e) {
  if (!runs.empty() && runs.back().end == e)
    ++runs.back().end;
  else
    runs.push_back({e, e + 1});
}
}  // namespace

std::vector<std::vector<Run>> Schedule::owned_runs(const Model& model, const System& s, std::size_t n) const {
  std::vector<std::vector<Run>> own(parts_);
  if (!s.entities) return own;
  const Run range = s.entities(model);
  for (uint32_t e = range.begin; e != range.end; ++e) {
    const std::size_t k = s.first_node(model, e);
    std::size_t p = 0;
    while (p + 1 < parts_ && part_bound(std::size_t{0}, n, p + 1, parts_) <= k) ++p;
    append(own[p], e);
  }
  return own;
}

Schedule::LevelRuns Schedule::split_by_level(const Model& model, const System& s,
                                             const std::vector<std::vector<Run>>& owned) const {
  LevelRuns r;
  if (!s.entities || owned.empty()) return r;
  if (!s.level) throw std::logic_error(std::string("schedule: system ") + s.name + " names no entity level");
  const auto L = static_cast<std::size_t>(levels_) + 1;
  r.owned.assign(owned.size(), std::vector<std::vector<Run>>(L));
  r.all.resize(L);
  for (std::size_t p = 0; p < owned.size(); ++p)
    for (const Run& run : owned[p])
      for (uint32_t e = run.begin; e != run.end; ++e) append(r.owned[p][s.level(model, e)], e);
  const Run range = s.entities(model);
  for (uint32_t e = range.begin; e != range.end; ++e) append(r.all[s.level(model, e)], e);
  return r;
}

void Schedule::run_levels(const Model& model, State& state, const StepInfo& info, const System& s, const LevelRuns& r,
                          std::size_t p, std::size_t parts) const {
  const bool owned = parts == parts_;
  if (!owned && p != 0) return;
  StepInfo at = info;
  Part part{p, parts};
  for (int k = 0; k <= due_levels(info.n, levels_); ++k) {
    part.runs = owned ? &r.owned[p][k] : &r.all[k];
    at.level = static_cast<uint8_t>(k);
    if (!part.runs->empty()) s.part(model, state, at, lanes_, part);
  }
}

void Schedule::step(const Model& model, State& state, const StepInfo& info, uint32_t phases) const {
  auto wanted = [phases](const System* s) { return (phases & phase_bit(s->phase)) != 0; };
  for (const System* s : active_)
    if (s->phase == Phase::broadphase && wanted(s)) s->run(model, state, info, lanes_);
  // Thread p of P takes part p (engine/core/parts.h). The static partitioner splits [0, P) into
  // P pieces and hands piece p to the arena's slot p: the calling thread keeps part 0.
  const std::size_t parts = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  auto each_part = [&](const auto& body) {
    if (parts == 1) {
      body(std::size_t{0});
      return;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t p = r.begin(); p != r.end(); ++p) body(p);
    }, tbb::static_partitioner());
  };
  // Force phase: one region, each system writes only its own slots.
  const bool owned = parts == parts_;
  std::atomic<std::size_t> next[kMaxForce];  // the shared block counters (no allocation per step)
  for (auto& c : next) c.store(0, std::memory_order_relaxed);
  if (!force_.empty() && (phases & phase_bit(Phase::force)))
    each_part([&](std::size_t p) {
      for (std::size_t i = 0; i < force_.size(); ++i) {
        const System* s = force_[i];
        Part part{p, parts};
        if (!s->entities) {
          part.next = &next[i];
        } else if (levels_) {  // subcycling: the entities of each level due at this step
          run_levels(model, state, info, *s, force_levels_[i], p, parts);
          continue;
        } else if (owned) {
          part.runs = &runs_[i][p];
        }
        s->part(model, state, info, lanes_, part);
      }
    });
  for (std::size_t i = 0; i < passes_.size(); ++i) {
    const auto& pass = passes_[i];
    if (pass[0]->phase == Phase::sample && !info.sample) continue;
    if (pass.size() == 1 && !wanted(pass[0])) continue;
    if (pass.size() == 1 && !pass_runs_[i].empty() && levels_) {
      each_part([&](std::size_t p) { run_levels(model, state, info, *pass[0], pass_levels_[i], p, parts); });
      continue;
    }
    if (pass.size() == 1 && !pass_runs_[i].empty()) {
      each_part([&](std::size_t p) {
        Part part{p, parts};
        if (owned) part.runs = &pass_runs_[i][p];
        pass[0]->part(model, state, info, lanes_, part);
      });
      continue;
    }
    if (pass.size() == 1) {
      pass[0]->run(model, state, info, lanes_);
      continue;
    }
    // The node pass: each part in blocks, every system of the pass on a block before the next.
    each_part([&](std::size_t p) {
      const std::size_t n = model.nodes.size();
      const std::size_t end = part_bound(std::size_t{0}, n, p + 1, parts);
      for (std::size_t b = part_bound(std::size_t{0}, n, p, parts); b < end; b += kNodeGrain)
        for (const System* s : pass)
          if (wanted(s)) s->nodes(model, state, info, lanes_, b, std::min(end, b + kNodeGrain));
    });
  }
}

std::string Schedule::describe() const {
  std::ostringstream os;
  for (const System* s : active_) {
    os << "  " << phase_name(s->phase) << "  " << s->name << "  reads [";
    for (std::size_t i = 0; i < s->reads.size(); ++i) os << (i ? ", " : "") << s->reads[i];
    os << "] writes [";
    for (std::size_t i = 0; i < s->writes.size(); ++i) os << (i ? ", " : "") << s->writes[i];
    os << "]\n";
  }
  for (const auto& pass : passes_) {
    if (pass.size() < 2) continue;
    os << "  one pass over node blocks:";
    for (std::size_t i = 0; i < pass.size(); ++i) os << (i ? ", " : " ") << pass[i]->name;
    os << "\n";
  }
  os << "  lane paths (elastic, discrete_crack, central_difference): " << lane_width(lanes_) << " lanes on this CPU\n";
  if (parts_ > 1 && !force_.empty()) {
    os << "  force phase and node pass in " << parts_ << " fixed parts (entities in runs by their first node's part):";
    for (std::size_t i = 0; i < force_.size(); ++i) {
      os << (i ? "; " : " ") << force_[i]->name;
      if (!force_[i]->entities) {
        os << " shared blocks";
        continue;
      }
      for (std::size_t p = 0; p < parts_; ++p) {
        uint64_t count = 0;
        for (const Run& r : runs_[i][p]) count += r.end - r.begin;
        os << (p ? " / " : " ") << count;
      }
      std::size_t runs = 0;
      for (const auto& r : runs_[i]) runs += r.size();
      os << " (" << runs << " runs)";
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace shatter
