#include "systems/energy/energy.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <functional>

#include "engine/core/step.h"

namespace shatter {

double deterministic_sum(const std::vector<double>& v) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, v.size(), kReduceGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) acc += v[i];
        return acc;
      },
      std::plus<double>());
}

void sum_energy(const Model& model, State& state) {
  state.energy.kinetic = deterministic_sum(state.sample.kinetic);
  state.energy.strain = deterministic_sum(state.triangles.strain_energy);
  state.energy.dissipated_damping = deterministic_sum(state.triangles.damping_dissipated);
  state.energy.external_work = deterministic_sum(state.supports.work_at_sample);
  state.energy.joint_stored = deterministic_sum(state.joints.stored);
  state.energy.dissipated_fracture = deterministic_sum(state.joints.work) - state.energy.joint_stored;
  // Contact: normal work is stored while the bodies overlap (the potential force returns it
  // on separation); friction work less the springs' energy is dissipated.
  const auto& C = state.contact;
  const double springs = deterministic_sum(C.spring_energy);
  state.energy.contact = deterministic_sum(C.normal_work) + C.retired_normal_work + springs;
  state.energy.dissipated_friction = deterministic_sum(C.friction_work) + C.retired_friction_work - springs;
  // Gravity (constant): its work is m g . (x - X), exact for the scheme.
  if (model.gravity_x != 0 || model.gravity_y != 0) {
    const auto& N = model.nodes;
    const auto& P = state.sample;
    state.energy.gravity_work = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, N.size(), kReduceGrain), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double acc) {
          for (std::size_t i = r.begin(); i != r.end(); ++i)
            acc += N.mass[i] * (model.gravity_x * (P.x[i] - N.x0[i]) + model.gravity_y * (P.y[i] - N.y0[i]));
          return acc;
        },
        std::plus<double>());
  }
  uint64_t unstable = 0;
  for (uint32_t t = model.mr_begin; t < model.mr_end; ++t) unstable += state.triangles.unstable[t];
  state.energy.unstable_elements = unstable;
}

}  // namespace shatter
