#include "engine/schedule.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <sstream>

#include "systems/contact_broadphase/nbs.h"
#include "systems/contact_force/potential.h"
#include "systems/energy/energy.h"
#include "systems/fracture_update/fracture_update.h"
#include "systems/joint_law/discrete_crack.h"
#include "systems/joint_law/xu_needleman.h"
#include "systems/gather/gather.h"
#include "systems/integrator/central_difference.h"
#include "systems/internal_force/elastic.h"
#include "systems/internal_force/mooney_rivlin.h"
#include "systems/sensors/sensors.h"
#include "systems/supports/supports.h"

namespace shatter {

namespace {
const char* phase_name(Phase p) {
  switch (p) {
    case Phase::broadphase: return "broadphase";
    case Phase::force: return "force";
    case Phase::gather: return "gather";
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
      {"nbs", Phase::broadphase, {"nodes.x", "triangles", "contact_laws", "joints.broken"},
       {"contact.pairs", "contact.incidence"},
       [](const Model& m) { return m.contact.any; },
       [](const Model& m, State& s, const StepInfo& i) { nbs_broadphase(m, s, i); }},
      {"elastic", Phase::force, {"nodes.x", "nodes.v", "triangles", "materials"},
       {"slots.triangles", "triangles.stress", "triangles.energy"},
       [](const Model& m) { return m.elastic_end > m.elastic_begin; },
       [](const Model& m, State& s, const StepInfo& i) { elastic_force(m, s, i, m.elastic_begin, m.elastic_end, i.lanes); }},
      {"mooney_rivlin", Phase::force, {"nodes.x", "nodes.v", "triangles", "materials"},
       {"slots.triangles", "triangles.stress", "triangles.energy", "triangles.stretch3", "triangles.tearing"},
       [](const Model& m) { return m.mr_end > m.mr_begin; },
       [](const Model& m, State& s, const StepInfo& i) { mooney_rivlin(m, s, i); }},
      {"discrete_crack", Phase::force, {"nodes.x", "nodes.v", "joints", "crack_laws"},
       {"slots.joints", "joints.damage", "joints.failing", "joints.work", "joints.stored"},
       [](const Model& m) { return m.crack_end > m.crack_begin; },
       [](const Model& m, State& s, const StepInfo& i) { discrete_crack(m, s, i, i.lanes); }},
      {"potential_contact", Phase::force, {"nodes.x", "nodes.v", "contact.pairs", "contact_laws"},
       {"contact.slots", "contact.slip", "contact.work"},
       [](const Model& m) { return m.contact.any; },
       [](const Model& m, State& s, const StepInfo& i) { potential_contact(m, s, i); }},
      {"xu_needleman", Phase::force, {"nodes.x", "nodes.v", "joints", "interface_laws"},
       {"slots.joints", "interface.state", "joints.failing", "joints.work", "joints.stored"},
       [](const Model& m) { return m.xn_end > m.xn_begin; },
       [](const Model& m, State& s, const StepInfo& i) { xu_needleman(m, s, i); }},
      {"gather", Phase::gather, {"slots", "incidence"}, {"nodes.f"},
       [](const Model& m) { return m.nodes.size() > 0; },
       [](const Model& m, State& s, const StepInfo&) { gather_forces(m, s); },
       [](const Model& m, State& s, const StepInfo&, std::size_t b, std::size_t e) { gather_nodes(m, s, b, e); }},
      {"central_difference", Phase::integrate, {"nodes.f", "nodes.mass"}, {"nodes.x", "nodes.v", "sample"},
       [](const Model& m) { return m.nodes.size() > 0; },
       [](const Model& m, State& s, const StepInfo& i) { central_difference(m, s, i); },
       [](const Model& m, State& s, const StepInfo& i, std::size_t b, std::size_t e) {
         central_difference_nodes(m, s, i, b, e);
       }},
      {"supports", Phase::constrain, {"nodes.f", "supports"}, {"nodes.x (constrained)", "nodes.v (constrained)", "supports.work"},
       [](const Model& m) { return m.supports.size() > 0; },
       [](const Model& m, State& s, const StepInfo& i) { apply_supports(m, s, i); }},
      {"fracture_update", Phase::update, {"joints.failing", "triangles.tearing", "nodes.x"},
       {"joints.broken", "triangles.alive", "events"},
       [](const Model& m) { return m.joints.size() > 0 || m.any_tearing; },
       [](const Model& m, State& s, const StepInfo& i) { fracture_update(m, s, i); }},
      {"energy", Phase::sample, {"sample.kinetic", "triangles.energy", "joints.work", "joints.stored", "supports.work"},
       {"energy", "probes"},
       [](const Model& m) { return m.nodes.size() > 0; },
       [](const Model& m, State& s, const StepInfo&) { sum_energy(m, s); }},
      {"sensors", Phase::sample, {"triangles.stress", "sample"}, {"sensor_values"},
       [](const Model& m) { return m.sensors.size() > 0; },
       [](const Model& m, State& s, const StepInfo&) { sample_sensors(m, s); }},
  };
  return catalogue;
}

Schedule::Schedule(const Model& model) {
  for (const System& s : system_catalogue()) {
    if (!s.needed(model)) continue;
    active_.push_back(&s);
    if (s.phase == Phase::force) force_.push_back(&s);
  }
  for (const System* s : active_) {
    if (s->phase == Phase::force || s->phase == Phase::broadphase) continue;
    const bool fuse = s->nodes && !passes_.empty() && passes_.back().back()->nodes &&
                      (s->phase == Phase::sample) == (passes_.back().back()->phase == Phase::sample);
    if (fuse)
      passes_.back().push_back(s);
    else
      passes_.push_back({s});
  }
}

void Schedule::step(const Model& model, State& state, const StepInfo& info) const {
  for (const System* s : active_)
    if (s->phase == Phase::broadphase) s->run(model, state, info);
  // Force phase: concurrent, each system writes only its own slots.
  if (force_.size() == 1) {
    force_[0]->run(model, state, info);
  } else if (!force_.empty()) {
    tbb::task_group g;
    for (const System* s : force_) g.run([&, s] { s->run(model, state, info); });
    g.wait();
  }
  for (const auto& pass : passes_) {
    if (pass[0]->phase == Phase::sample && !info.sample) continue;
    if (pass.size() == 1) {
      pass[0]->run(model, state, info);
      continue;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, model.nodes.size(), kNodeGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
      for (const System* s : pass) s->nodes(model, state, info, r.begin(), r.end());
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
  return os.str();
}

}  // namespace shatter
