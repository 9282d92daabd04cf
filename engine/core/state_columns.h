#pragma once
// Every column and scalar of the changing State, named once. The checkpoint writer and
// reader and the determinism tests all walk this one list, so a column added to a component
// is added here and nowhere else. A visitor takes (name, std::vector<T>&) for columns and
// (name, T&) for scalars, T one of double, uint8_t, uint32_t, uint64_t.
#include <string>

#include "engine/core/world.h"

namespace shatter {

template <class V>
void visit_state(State& s, V&& v) {
  v("step", s.step);
  v("time", s.time);
  v("clock/dt", s.clock.dt);
  v("clock/dt_previous", s.clock.dt_previous);
  v("clock/anchor_step", s.clock.anchor_step);
  v("clock/anchor_time", s.clock.anchor_time);
  v("clock/changes", s.clock.changes);
  v("kinetic0", s.kinetic0);
  v("energy0", s.energy0);
  v("nodes/x", s.nodes.x);
  v("nodes/y", s.nodes.y);
  v("nodes/vx", s.nodes.vx);
  v("nodes/vy", s.nodes.vy);
  v("nodes/fx", s.nodes.fx);
  v("nodes/fy", s.nodes.fy);
  v("sample/x", s.sample.x);
  v("sample/y", s.sample.y);
  v("sample/vx", s.sample.vx);
  v("sample/vy", s.sample.vy);
  v("sample/ax", s.sample.ax);
  v("sample/ay", s.sample.ay);
  v("sample/kinetic", s.sample.kinetic);
  v("triangles/sxx", s.triangles.sxx);
  v("triangles/syy", s.triangles.syy);
  v("triangles/sxy", s.triangles.sxy);
  v("triangles/strain_energy", s.triangles.strain_energy);
  v("triangles/damping_dissipated", s.triangles.damping_dissipated);
  v("triangles/alive", s.triangles.alive);
  v("triangles/tearing", s.triangles.tearing);
  v("triangles/stretch3", s.triangles.stretch3);
  v("triangles/unstable", s.triangles.unstable);
  v("joints/dmax0", s.joints.dmax0);
  v("joints/dmax1", s.joints.dmax1);
  v("joints/dmax2", s.joints.dmax2);
  v("joints/broken", s.joints.broken);
  v("joints/failing", s.joints.failing);
  v("joints/work", s.joints.work);
  v("joints/stored", s.joints.stored);
  for (int q = 0; q < 3; ++q) {
    const std::string p = "interface/" + std::to_string(q) + "/";
    v(p + "kn", s.iface.kn[q]);
    v(p + "kt", s.iface.kt[q]);
    v(p + "pn", s.iface.pn[q]);
    v(p + "pt", s.iface.pt[q]);
    v(p + "o_prev", s.iface.o_prev[q]);
    v(p + "s_prev", s.iface.s_prev[q]);
  }
  v("interface/work_normal", s.iface.work_normal);
  v("interface/work_shear", s.iface.work_shear);
  v("interface/mode_ratio", s.iface.mode_ratio);
  v("events/time", s.events.time);
  v("events/x", s.events.x);
  v("events/y", s.events.y);
  v("events/joint", s.events.joint);
  v("events/body", s.events.body);
  v("events/first_break", s.events.first_break);
  v("events/broken", s.events.broken);
  v("events/tear_time", s.events.tear_time);
  v("events/tear_x", s.events.tear_x);
  v("events/tear_y", s.events.tear_y);
  v("events/tear_triangle", s.events.tear_triangle);
  v("events/tear_body", s.events.tear_body);
  v("events/dead", s.events.dead);
  v("events/tri_broken", s.events.tri_broken);
  v("supports/external_work", s.supports.external_work);
  v("supports/work_at_sample", s.supports.work_at_sample);
  v("slots/fx", s.slots.fx);
  v("slots/fy", s.slots.fy);
  v("contact/a", s.contact.a);
  v("contact/b", s.contact.b);
  v("contact/law", s.contact.law);
  v("contact/fx", s.contact.fx);
  v("contact/fy", s.contact.fy);
  v("contact/ffx", s.contact.ffx);
  v("contact/ffy", s.contact.ffy);
  v("contact/slip", s.contact.slip);
  v("contact/normal_work", s.contact.normal_work);
  v("contact/friction_work", s.contact.friction_work);
  v("contact/spring_energy", s.contact.spring_energy);
  v("contact/touching", s.contact.touching);
  v("contact/offsets", s.contact.offsets);
  v("contact/slots", s.contact.slots);
  v("contact/ref_x", s.contact.ref_x);
  v("contact/ref_y", s.contact.ref_y);
  v("contact/retired_normal_work", s.contact.retired_normal_work);
  v("contact/retired_friction_work", s.contact.retired_friction_work);
  v("contact/searches", s.contact.searches);
  v("contact/refresh", s.contact.refresh);
  v("contact/probe_fx", s.contact.probe_fx);
  v("contact/probe_fy", s.contact.probe_fy);
  v("energy/kinetic", s.energy.kinetic);
  v("energy/strain", s.energy.strain);
  v("energy/dissipated_damping", s.energy.dissipated_damping);
  v("energy/external_work", s.energy.external_work);
  v("energy/joint_stored", s.energy.joint_stored);
  v("energy/dissipated_fracture", s.energy.dissipated_fracture);
  v("energy/unstable_elements", s.energy.unstable_elements);
  v("energy/contact", s.energy.contact);
  v("energy/dissipated_friction", s.energy.dissipated_friction);
  v("energy/gravity_work", s.energy.gravity_work);
  v("sensor_values", s.sensor_values);
}

}  // namespace shatter
