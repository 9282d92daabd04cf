#include "systems/integrator/central_difference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "engine/core/subcycling.h"
#include "systems/integrator/central_difference_law.h"
#include "systems/lanes/kernels.h"

namespace shatter {

// Node k: v^{n+1/2}, x^{n+1} (and on sample steps what the samples read).
void integrate_node(const Model& model, State& state, const StepInfo& step, std::size_t k) {
  const auto& N = model.nodes;
  auto& S = state.nodes;
  auto& P = state.sample;
  const double dt = step.dt, dt_v = step.velocity_dt();
  const bool sample = step.sample;
  const double gx = model.gravity_x, gy = model.gravity_y;
  if (N.constrained[k]) return;
  const double ux = S.vx[k], uy = S.vy[k];
  const auto u = cd::update(S.fx[k], S.fy[k], N.inv_mass[k], ux, uy, S.x[k], S.y[k], gx, gy, dt, dt_v);
  const double ax = u.ax, ay = u.ay, wx = u.wx, wy = u.wy;
  if (sample) {
    P.x[k] = S.x[k];
    P.y[k] = S.y[k];
    P.vx[k] = 0.5 * (ux + wx);
    P.vy[k] = 0.5 * (uy + wy);
    P.ax[k] = ax;
    P.ay[k] = ay;
    P.kinetic[k] = 0.5 * N.mass[k] * (ux * wx + uy * wy);
  }
  S.vx[k] = wx;
  S.vy[k] = wy;
  S.x[k] = u.x;
  S.y[k] = u.y;
}

namespace {

// Under subcycling (engine/core/subcycling.h) a node not due at this step is only moved,
// x += dt v (its velocity stays); the viscous_midpoint system's nodes too.
void advance_node(const Model& model, State& state, const StepInfo& step, std::size_t k) {
  if (model.nodes.constrained[k]) return;
  auto& S = state.nodes;
  if (step.sample) {  // not reached where the samples fall on whole cycles (engine/run/clock.h)
    auto& P = state.sample;
    P.x[k] = S.x[k];
    P.y[k] = S.y[k];
    P.vx[k] = S.vx[k];
    P.vy[k] = S.vy[k];
    P.ax[k] = 0;
    P.ay[k] = 0;
    P.kinetic[k] = 0.5 * model.nodes.mass[k] * (S.vx[k] * S.vx[k] + S.vy[k] * S.vy[k]);
  }
  S.x[k] += step.dt * S.vx[k];
  S.y[k] += step.dt * S.vy[k];
}

// The nodes [begin, end) but those another system integrates, at `step`: through the lanes
// where `kernels` are given (plain steps), else one at a time.
void integrate_range(const Model& model, State& state, const StepInfo& step, const LaneKernels* kernels,
                     const uint8_t* skip, std::size_t begin, std::size_t end) {
  auto one = [&](std::size_t k) {
    if (!skip || !skip[k]) integrate_node(model, state, step, k);
  };
  if (!kernels) {
    for (std::size_t k = begin; k != end; ++k) one(k);
    return;
  }
  auto& S = state.nodes;
  const IntegrateColumns c{.fx = S.fx.data(),
                           .fy = S.fy.data(),
                           .inv_mass = model.nodes.inv_mass.data(),
                           .constrained = model.nodes.constrained.data(),
                           .skip = skip,
                           .x = S.x.data(),
                           .y = S.y.data(),
                           .vx = S.vx.data(),
                           .vy = S.vy.data(),
                           .gx = model.gravity_x,
                           .gy = model.gravity_y,
                           .dt = step.dt,
                           .dt_v = step.velocity_dt()};
  through_lanes(kernels->integrate, c, static_cast<uint32_t>(begin), static_cast<uint32_t>(end),
                [&](uint32_t k) { one(k); });
}

// Subcycling: each run of consecutive nodes of one level is integrated at its level where it is
// due, else only moved (the nodes another system integrates too).
void subcycled_nodes(const Model& model, State& state, const StepInfo& step, const LaneKernels* kernels,
                     const uint8_t* skip, std::size_t begin, std::size_t end) {
  for (std::size_t b = begin; b < end;) {
    const uint8_t level = model.nodes.level[b];
    std::size_t e = b + 1;
    while (e != end && model.nodes.level[e] == level) ++e;
    if (due(level, step.n)) {
      StepInfo at = step;
      at.level = level;
      integrate_range(model, state, at, kernels, skip, b, e);
    } else {
      for (std::size_t k = b; k != e; ++k) advance_node(model, state, step, k);
    }
    b = e;
  }
}

}  // namespace

void central_difference_nodes(const Model& model, State& state, const StepInfo& step, Lanes lanes, std::size_t begin,
                              std::size_t end) {
  const LaneKernels* kernels = step.sample ? nullptr : lane_kernels(lanes);
  const uint8_t* skip = model.nodes.midpoint.empty() ? nullptr : model.nodes.midpoint.data();
  if (model.nodes.level.empty())
    integrate_range(model, state, step, kernels, skip, begin, end);
  else
    subcycled_nodes(model, state, step, kernels, skip, begin, end);
}

void central_difference(const Model& model, State& state, const StepInfo& step, Lanes lanes) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, model.nodes.size(), kNodeGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
    central_difference_nodes(model, state, step, lanes, r.begin(), r.end());
  });
}

}  // namespace shatter
