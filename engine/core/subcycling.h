#pragma once
// Subcycling by power-of-two levels (time.subcycling = K; issue 32).
//
// A triangle whose stable limit (timestep.h: its element bound with its nodes' joint and contact
// stiffness, times its step gain under time.step_bound = "assembled") is at least 2^k times the
// run's stable estimate Model::dt_stable could step 2^k dt at the run's own margin dt / dt_stable.
// Its level is that k, at most K. Then:
//  - a node's level is the lowest level of the triangles it belongs to (a constrained node's is
//    0): its velocity is updated every 2^level steps, v += 2^level dt a^n, at the steps n that
//    are multiples of 2^level ("due");
//  - every node's position moves every step, x += dt v, so a position is always the linear path
//    between its node's updates, and every force reads current positions;
//  - a triangle's and a joint's level is the lowest level of its nodes: it is evaluated at the
//    steps it is due and stands for 2^level steps of work (StepInfo::level), so every node at its
//    due step reads only forces evaluated at that step. Contact pairs are evaluated every step.
//  - samples, frames and the run's last step fall on multiples of 2^K (engine/run/clock.h), where
//    every level is due, so the series see a complete state.
// With subcycling the step is fixed: dt = "auto" holds the setup's estimate (the levels are
// fixed by dt). The run's step check tests each triangle against its own level's step.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/core/world.h"

namespace shatter {

inline constexpr int kMaxSubcycling = 6;  // steps of at most 64 dt
// The levels are equal over aligned blocks of this many triangles and of joints (the lowest of
// the block; a block ends early where the body changes), so that the force systems' lane paths
// take whole vectors of one level.
inline constexpr std::size_t kLevelBlock = 8;

// Whether an entity of `level` is due at step n (its velocity update or its evaluation).
inline bool due(uint8_t level, uint64_t n) { return (n & ((uint64_t{1} << level) - 1)) == 0; }

// The highest level due at step n, at most `levels` (every level is due at step 0).
inline int due_levels(uint64_t n, int levels) { return n == 0 ? levels : std::min(levels, std::countr_zero(n)); }

// Fills nodes.level, triangles.level and joints.level for Model::subcycling levels, from the
// reference shape and Model::dt_stable (nothing where Model::subcycling is 0).
void assign_levels(Model& model);

// The triangles and joints at each level and the force evaluations per step against a step
// without subcycling, for `shatter check` and the run's log (empty without subcycling).
std::string subcycling_summary(const Model& model);

}  // namespace shatter
