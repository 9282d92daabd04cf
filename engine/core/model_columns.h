#pragma once
// Every per-entity column of the constant Model, named once: the memory report and the setup's
// determinism test (Determinism.EveryModelColumnOfTwoBuilds) walk this list. The small
// per-material, per-body and per-law tables are left out (a few hundred bytes; the loader's
// tests check them). A visitor takes (name, const std::vector<T>&).
#include <string>

#include "engine/core/world.h"

namespace shatter {

template <class V>
void visit_model(const Model& m, V&& v) {
  const auto& N = m.nodes;
  v("nodes/x0", N.x0);
  v("nodes/y0", N.y0);
  v("nodes/mass", N.mass);
  v("nodes/inv_mass", N.inv_mass);
  v("nodes/body", N.body);
  v("nodes/constrained", N.constrained);
  v("nodes/level", N.level);
  const auto& T = m.triangles;
  v("triangles/n0", T.n0);
  v("triangles/n1", T.n1);
  v("triangles/n2", T.n2);
  v("triangles/material", T.material);
  v("triangles/body", T.body);
  v("triangles/dm00", T.dm00);
  v("triangles/dm01", T.dm01);
  v("triangles/dm10", T.dm10);
  v("triangles/dm11", T.dm11);
  v("triangles/area0", T.area0);
  v("triangles/h", T.h);
  v("triangles/s0xx", T.s0xx);
  v("triangles/mass_scale", T.mass_scale);
  v("triangles/step_gain", T.step_gain);
  v("triangles/level", T.level);
  const auto& J = m.joints;
  v("joints/i0", J.i0);
  v("joints/i1", J.i1);
  v("joints/j0", J.j0);
  v("joints/j1", J.j1);
  v("joints/tri_a", J.tri_a);
  v("joints/tri_b", J.tri_b);
  v("joints/material", J.material);
  v("joints/h0", J.h0);
  v("joints/f_t", J.f_t);
  v("joints/f_s", J.f_s);
  v("joints/flaw_share", J.flaw_share);
  v("joints/penalty", J.penalty);
  v("joints/o_p", J.o_p);
  v("joints/s_p", J.s_p);
  v("joints/o_t", J.o_t);
  v("joints/s_t", J.s_t);
  v("joints/o0", J.o0);
  v("joints/s0", J.s0);
  v("joints/flawless", J.flawless);
  v("joints/neighbours", J.neighbours);
  v("joints/level", J.level);
  v("incidence/offsets", m.incidence.offsets);
  v("incidence/slots", m.incidence.slots);
  const auto& C = m.contact;
  v("contact/capable", C.capable);
  v("contact/tri_joints", C.tri_joints);
  v("contact/law_of", C.law_of);
  v("contact/bonded", C.bonded);
  const auto& P = m.supports;
  v("supports/node", P.node);
  v("supports/row_begin", P.row_begin);
  v("supports/fix_x", P.fix_x);
  v("supports/fix_y", P.fix_y);
  v("supports/drive_x", P.drive_x);
  v("supports/drive_y", P.drive_y);
  v("supports/vx", P.vx);
  v("supports/vy", P.vy);
  v("supports/until", P.until);
}

}  // namespace shatter
