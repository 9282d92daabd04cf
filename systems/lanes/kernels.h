#pragma once
// The W-lane kernels (systems/lanes/lanes.h) of discrete_crack, elastic_force and
// central_difference: their columns as plain pointers, and the kernel of each width,
// compiled for its instruction set in systems/lanes/kernels_w*.cpp. A kernel takes the entities of [begin, end) that its lanes
// can do in W at a time and writes every other id to `rest` (returning how many), for the
// one-entity code to take; entities are independent, so the order is free.
#include <cstdint>

#include "engine/core/step.h"

namespace shatter {

// discrete_crack's joints on a plain step: intact, undamaged and before both peaks at all
// three points (z = 1, nothing grows, nothing fails).
struct CrackColumns {
  const uint32_t *i0, *i1, *j0, *j1;
  const double *o_p, *s_p;  // per joint
  const double *f_t, *f_s;  // per joint
  const uint8_t* broken;
  const double *dmax0, *dmax1, *dmax2;
  uint8_t* failing;
  double* work;
  const double *x, *y, *vx, *vy;
  double *sfx, *sfy;
  uint32_t base;            // slot of joint 0
  const double *o0, *si0;   // initial opening and slip (engine/setup/prestress.h), or null
  // The Coulomb term (discrete_crack.h): the joints' materials and each material's
  // shear_friction, or null where no material has one.
  const uint32_t* material;
  const double* shear_friction;
  double dt;
};
using CrackKernel = uint32_t (*)(const CrackColumns&, uint32_t begin, uint32_t end, uint32_t* rest);

// elastic_force's triangles on a plain step: alive, without a tearing stress (damped or not).
struct ElasticColumns {
  const uint32_t *n0, *n1, *n2, *material;
  const double *dm00, *dm01, *dm10, *dm11, *area0, *h;  // per triangle
  const double *lambda, *mu, *viscous_per_h, *failure_stress;  // per material (viscous: the lagged part)
  const uint8_t* alive;
  double* damping_dissipated;
  const double *x, *y, *vx, *vy;
  double *sfx, *sfy;        // 3 slots per triangle from triangle 0
  const double* s0;         // residual stress S0_xx (engine/setup/prestress.h), or null
  double dt;
};
using ElasticKernel = uint32_t (*)(const ElasticColumns&, uint32_t begin, uint32_t end, uint32_t* rest);

// The lane width a request gets on this CPU: Lanes::widest the widest it has (8 with
// AVX-512 F and DQ, 4 with AVX2, else 2), a width it lacks the next narrower; 1 for Lanes::one.
int lane_width(Lanes lanes);

// central_difference's nodes on a plain step (a constrained node keeps its x and v).
struct IntegrateColumns {
  const double *fx, *fy, *inv_mass;
  const uint8_t* constrained;
  const uint8_t* skip;      // nodes another system integrates (NodeModel::midpoint), or null
  double *x, *y, *vx, *vy;
  double gx, gy, dt;
  double dt_v;  // the velocity update's step (StepInfo::velocity_dt)
};
using IntegrateKernel = uint32_t (*)(const IntegrateColumns&, uint32_t begin, uint32_t end, uint32_t* rest);

// viscous_midpoint's triangles on a plain step (a lane of a lagged material does nothing; a
// torn one goes to `rest`).
struct MidpointColumns {
  const uint32_t *n0, *n1, *n2, *material;
  const double* h;                 // per triangle
  const double* viscous_per_h;     // per material
  const uint8_t* midpoint;         // per material
  const uint8_t* alive;
  const double* mass;              // per node
  double* damping_dissipated;
  double *x, *y, *vx, *vy;  // x^n, v^{n-1/2}, then x^{n+1}, v^{n+1/2}
  double *fx, *fy;
  double dt, dt_v;
  double span;  // the interval the dissipated work stands for (StepInfo::span: dt outside subcycling)
  // The integrator's update of the three nodes (central_difference_law.h), once their forces
  // are whole: the nodes' inverse masses and flags, and gravity.
  const double* inv_mass;
  const uint8_t* constrained;
  double gx, gy;
};
using MidpointKernel = uint32_t (*)(const MidpointColumns&, uint32_t begin, uint32_t end, uint32_t* rest);

// The kernels of one width (systems/lanes/kernels_w*.cpp).
struct LaneKernels {
  CrackKernel crack;
  ElasticKernel elastic;
  IntegrateKernel integrate;
  MidpointKernel midpoint;
};

// The kernels of a width (2, 4 or 8 as lane_width gives); null for 1.
const LaneKernels* lane_kernels(int width);

// The kernels a request gets on this CPU (lane_width); null for Lanes::one.
inline const LaneKernels* lane_kernels(Lanes lanes) { return lane_kernels(lane_width(lanes)); }

// Entities a kernel call takes at most (the size of the caller's `rest` buffer).
constexpr uint32_t kLaneChunk = 512;

// The entities [begin, end) through `kernel`, in chunks, and one(id) for each it leaves.
template <class Columns, class One>
inline void through_lanes(uint32_t (*kernel)(const Columns&, uint32_t, uint32_t, uint32_t*), const Columns& c,
                          uint32_t begin, uint32_t end, One&& one) {
  uint32_t rest[kLaneChunk];
  for (uint32_t b = begin; b < end; b += kLaneChunk) {
    const uint32_t n = kernel(c, b, end - b < kLaneChunk ? end : b + kLaneChunk, rest);
    for (uint32_t r = 0; r != n; ++r) one(rest[r]);
  }
}

}  // namespace shatter
