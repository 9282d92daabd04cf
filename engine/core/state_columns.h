#pragma once
// Every column and scalar of the changing State, named once with its shape. The checkpoint
// writer and reader, the determinism tests, the memory report and the setup's allocation
// (allocate_state) all walk this one list, so a column added to a component is added here and
// nowhere else. A visitor of visit_state takes (name, std::vector<T>&) for columns and
// (name, T&) for scalars, T one of double, uint8_t, uint32_t, uint64_t; one of
// visit_state_shaped takes the column's Shape as a third argument.
#include <cstdint>
#include <limits>
#include <string>

#include "engine/core/world.h"

namespace shatter {

// How many entries a column has when a run starts: one per node (nodes_and_one: the contact
// offsets' n + 1), triangle, joint, interface joint, force slot (3 per triangle and 4 per
// joint), body, constrained node or contact probe; none for scalars and for the columns the run
// grows (events, contact pairs, sensor values), which start empty; section_filters: 9 per
// section probe.
enum class Extent : uint8_t {
  none, nodes, nodes_and_one, triangles, joints, interface_joints, slots, bodies, supports, probes, section_filters,
  flawless_joints,  // every joint where a material has a flawless interior, else none
  release_watch     // 3 where the scene has time.stop, else none
};

struct Shape {
  Extent extent;
  double initial;  // a scalar's or every entry's value at the start (positions and velocities: set after, by the setup)
  // A column added after checkpoints were written: one that lacks it continues with the
  // column at `initial` (the checkpoint reader), so its first entries after the resume say so.
  bool added_later = false;
};

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class V>
void visit_state_shaped(State& s, V&& v) {
  v("step", s.step, Shape{Extent::none, 0});
  v("time", s.time, Shape{Extent::none, 0});
  v("clock/dt", s.clock.dt, Shape{Extent::none, 0});
  v("clock/dt_previous", s.clock.dt_previous, Shape{Extent::none, 0});
  v("clock/anchor_step", s.clock.anchor_step, Shape{Extent::none, 0});
  v("clock/anchor_time", s.clock.anchor_time, Shape{Extent::none, 0});
  v("clock/changes", s.clock.changes, Shape{Extent::none, 0});
  v("kinetic0", s.kinetic0, Shape{Extent::none, 0});
  v("energy0", s.energy0, Shape{Extent::none, 0});
  v("nodes/x", s.nodes.x, Shape{Extent::nodes, 0});
  v("nodes/y", s.nodes.y, Shape{Extent::nodes, 0});
  v("nodes/vx", s.nodes.vx, Shape{Extent::nodes, 0});
  v("nodes/vy", s.nodes.vy, Shape{Extent::nodes, 0});
  v("nodes/fx", s.nodes.fx, Shape{Extent::nodes, 0});
  v("nodes/fy", s.nodes.fy, Shape{Extent::nodes, 0});
  v("sample/x", s.sample.x, Shape{Extent::nodes, 0});
  v("sample/y", s.sample.y, Shape{Extent::nodes, 0});
  v("sample/vx", s.sample.vx, Shape{Extent::nodes, 0});
  v("sample/vy", s.sample.vy, Shape{Extent::nodes, 0});
  v("sample/ax", s.sample.ax, Shape{Extent::nodes, 0});
  v("sample/ay", s.sample.ay, Shape{Extent::nodes, 0});
  v("sample/kinetic", s.sample.kinetic, Shape{Extent::nodes, 0});
  v("triangles/sxx", s.triangles.sxx, Shape{Extent::triangles, 0});
  v("triangles/syy", s.triangles.syy, Shape{Extent::triangles, 0});
  v("triangles/sxy", s.triangles.sxy, Shape{Extent::triangles, 0});
  v("triangles/strain_energy", s.triangles.strain_energy, Shape{Extent::triangles, 0});
  v("triangles/damping_dissipated", s.triangles.damping_dissipated, Shape{Extent::triangles, 0});
  v("triangles/alive", s.triangles.alive, Shape{Extent::triangles, 1});
  v("triangles/tearing", s.triangles.tearing, Shape{Extent::triangles, 0});
  v("triangles/stretch3", s.triangles.stretch3, Shape{Extent::triangles, 1});
  v("triangles/unstable", s.triangles.unstable, Shape{Extent::triangles, 0});
  v("joints/dmax0", s.joints.dmax0, Shape{Extent::joints, 0});
  v("joints/dmax1", s.joints.dmax1, Shape{Extent::joints, 0});
  v("joints/dmax2", s.joints.dmax2, Shape{Extent::joints, 0});
  v("joints/broken", s.joints.broken, Shape{Extent::joints, 0});
  v("joints/failing", s.joints.failing, Shape{Extent::joints, 0});
  v("joints/work", s.joints.work, Shape{Extent::joints, 0});
  v("joints/stored", s.joints.stored, Shape{Extent::joints, 0});
  v("joints/unreached", s.joints.unreached, Shape{Extent::flawless_joints, 0});  // set after, by the setup
  v("joints/onset", s.joints.onset, Shape{Extent::flawless_joints, 0});
  for (int q = 0; q < 3; ++q) {
    const std::string p = "interface/" + std::to_string(q) + "/";
    v(p + "kn", s.iface.kn[q], Shape{Extent::interface_joints, 0});
    v(p + "kt", s.iface.kt[q], Shape{Extent::interface_joints, 0});
    v(p + "pn", s.iface.pn[q], Shape{Extent::interface_joints, 0});
    v(p + "pt", s.iface.pt[q], Shape{Extent::interface_joints, 0});
    v(p + "o_prev", s.iface.o_prev[q], Shape{Extent::interface_joints, 0});
    v(p + "s_prev", s.iface.s_prev[q], Shape{Extent::interface_joints, 0});
  }
  v("interface/work_normal", s.iface.work_normal, Shape{Extent::interface_joints, 0});
  v("interface/work_shear", s.iface.work_shear, Shape{Extent::interface_joints, 0});
  v("interface/mode_ratio", s.iface.mode_ratio, Shape{Extent::interface_joints, kNaN});
  v("events/time", s.events.time, Shape{Extent::none, 0});
  v("events/x", s.events.x, Shape{Extent::none, 0});
  v("events/y", s.events.y, Shape{Extent::none, 0});
  v("events/joint", s.events.joint, Shape{Extent::none, 0});
  v("events/body", s.events.body, Shape{Extent::none, 0});
  v("events/first_break", s.events.first_break, Shape{Extent::bodies, kNaN});
  v("events/broken", s.events.broken, Shape{Extent::none, 0});
  v("events/tear_time", s.events.tear_time, Shape{Extent::none, 0});
  v("events/tear_x", s.events.tear_x, Shape{Extent::none, 0});
  v("events/tear_y", s.events.tear_y, Shape{Extent::none, 0});
  v("events/tear_triangle", s.events.tear_triangle, Shape{Extent::none, 0});
  v("events/tear_body", s.events.tear_body, Shape{Extent::none, 0});
  v("events/dead", s.events.dead, Shape{Extent::none, 0});
  v("events/tri_broken", s.events.tri_broken, Shape{Extent::triangles, 0});
  v("supports/external_work", s.supports.external_work, Shape{Extent::supports, 0});
  v("supports/work_at_sample", s.supports.work_at_sample, Shape{Extent::supports, 0});
  v("slots/fx", s.slots.fx, Shape{Extent::slots, 0});
  v("slots/fy", s.slots.fy, Shape{Extent::slots, 0});
  v("contact/a", s.contact.a, Shape{Extent::none, 0});
  v("contact/b", s.contact.b, Shape{Extent::none, 0});
  v("contact/law", s.contact.law, Shape{Extent::none, 0});
  v("contact/fx", s.contact.fx, Shape{Extent::none, 0});
  v("contact/fy", s.contact.fy, Shape{Extent::none, 0});
  v("contact/ffx", s.contact.ffx, Shape{Extent::none, 0});
  v("contact/ffy", s.contact.ffy, Shape{Extent::none, 0});
  v("contact/slip", s.contact.slip, Shape{Extent::none, 0});
  v("contact/normal_work", s.contact.normal_work, Shape{Extent::none, 0});
  v("contact/friction_work", s.contact.friction_work, Shape{Extent::none, 0});
  v("contact/spring_energy", s.contact.spring_energy, Shape{Extent::none, 0});
  v("contact/touching", s.contact.touching, Shape{Extent::none, 0});
  v("contact/offsets", s.contact.offsets, Shape{Extent::nodes_and_one, 0});
  v("contact/slots", s.contact.slots, Shape{Extent::none, 0});
  v("contact/ref_x", s.contact.ref_x, Shape{Extent::nodes, 0});
  v("contact/ref_y", s.contact.ref_y, Shape{Extent::nodes, 0});
  v("contact/retired_normal_work", s.contact.retired_normal_work, Shape{Extent::none, 0});
  v("contact/retired_friction_work", s.contact.retired_friction_work, Shape{Extent::none, 0});
  v("contact/searches", s.contact.searches, Shape{Extent::none, 0});
  v("contact/refresh", s.contact.refresh, Shape{Extent::none, 1});  // search at the first step
  v("contact/probe_fx", s.contact.probe_fx, Shape{Extent::probes, 0});
  v("contact/probe_fy", s.contact.probe_fy, Shape{Extent::probes, 0});
  // Added 2026-12-25: an older checkpoint's first interval after its resume covers the steps
  // from the resume on (a result's earlier peaks are NaN, engine/io/output.cpp).
  v("contact/probe_peak_run", s.contact.probe_peak_run, Shape{Extent::probes, 0, true});
  v("contact/probe_peak", s.contact.probe_peak, Shape{Extent::probes, 0, true});
  v("release/watch", s.release, Shape{Extent::release_watch, kNaN});
  v("energy/kinetic", s.energy.kinetic, Shape{Extent::none, 0});
  v("energy/strain", s.energy.strain, Shape{Extent::none, 0});
  v("energy/dissipated_damping", s.energy.dissipated_damping, Shape{Extent::none, 0});
  v("energy/external_work", s.energy.external_work, Shape{Extent::none, 0});
  v("energy/joint_stored", s.energy.joint_stored, Shape{Extent::none, 0});
  v("energy/dissipated_fracture", s.energy.dissipated_fracture, Shape{Extent::none, 0});
  v("energy/unstable_elements", s.energy.unstable_elements, Shape{Extent::none, 0});
  v("energy/contact", s.energy.contact, Shape{Extent::none, 0});
  v("energy/dissipated_friction", s.energy.dissipated_friction, Shape{Extent::none, 0});
  v("energy/gravity_work", s.energy.gravity_work, Shape{Extent::none, 0});
  v("sensor_values", s.sensor_values, Shape{Extent::none, 0});
  v("section_filter", s.section_filter, Shape{Extent::section_filters, kNaN});
}

template <class V>
void visit_state(State& s, V&& v) {
  visit_state_shaped(s, [&](const std::string& name, auto& x, Shape) { v(name, x); });
}

// Every column of `s` sized for `model` and set to its initial value (Extent::none columns
// emptied), every scalar set to its initial value. What the setup then sets from the scene (positions, velocities,
// the contact reference positions, the initial kinetic energy) it sets after this.
void allocate_state(const Model& model, State& s);

}  // namespace shatter
