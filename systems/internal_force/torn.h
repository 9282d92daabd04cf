#pragma once
// The rule both internal-force laws share for a torn triangle (alive = 0): it carries no
// stress and puts no force on its nodes (its mass stays there).
#include <cstdint>

#include "engine/core/world.h"

namespace shatter {

// Returns true (and zeroes the triangle's slots, stress and energy) when t is torn.
inline bool skip_torn(State& state, uint32_t t, bool sample) {
  auto& TS = state.triangles;
  if (TS.alive[t]) return false;
  for (int k = 0; k < 3; ++k) state.slots.fx[3 * t + k] = state.slots.fy[3 * t + k] = 0.0;
  TS.sxx[t] = TS.syy[t] = TS.sxy[t] = 0.0;
  if (sample) TS.strain_energy[t] = 0.0;
  return true;
}

}  // namespace shatter
