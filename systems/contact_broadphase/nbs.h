#pragma once
// System `nbs`: contact broadphase by Munjiza and Andrews' No Binary Search (1998).
//
// Reads:  nodes.x/y, triangles, contact laws, joints.broken, events.tri_broken.
// Writes: the contact pair list and everything keyed to it (slots, friction slip, work),
//         the contact incidence list, the reference positions of the last search.
// Runs at the start of a step, and searches only when the largest travel of a node since
// the last search exceeds half the buffer (or a joint broke or a triangle died, or at the
// start), so most steps pay one max-reduction over the nodes. Only the nodes of alive
// contact-capable triangles count (ContactState::watch): the boxes are theirs alone. Before,
// a node left by torn elements alone (ANG-FTG at 1 mm: one flying off at 915 m/s at 5 ms)
// triggered a search every 38 steps of the late phase. The search itself is serial and O(N) per size
// class:
//   - the triangles are split into classes by extent (factors of 2 from the smallest); each
//     class is searched in square cells of its own largest extent plus the buffer, against
//     itself and against every smaller class placed in the same cells (a pair of different
//     classes is met at the larger one's level, in the nine cells around it). On a uniform
//     mesh this is one class, the plain search; on a graded mesh fine triangles never fill a
//     cell sized for the coarse ones;
//   - triangles in singly linked lists by row, then by cell within the row being processed;
//   - each cell tested against itself and four neighbours (left, lower-left, below,
//     lower-right), so every neighbouring pair is met once;
//   - column heads reset by walking the row's triangles again, never by looping over cells;
//   memory O(N + n_x + n_y) integers per level, independent of the number of cells.
// Candidates are pairs whose bounding boxes, grown by the buffer, overlap; they are kept when
// a contact law joins their bodies and they are not excluded (sharing a node; joined by an
// intact joint; in one cracking body with no broken joint around either triangle). The list
// is sorted by (a, b), so it is the same for any thread count; pairs that persist keep their
// friction slip and work.
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void nbs_broadphase(const Model& model, State& state, const StepInfo& step);

// The search alone: candidate pairs (a < b, sorted) among the given triangles, for tests.
std::vector<std::pair<uint32_t, uint32_t>> nbs_candidates(const std::vector<double>& xmin,
                                                          const std::vector<double>& xmax,
                                                          const std::vector<double>& ymin,
                                                          const std::vector<double>& ymax, double buffer);

// Whether contact between triangles a and b is processed now (the exclusion rule above).
bool contact_active(const Model& model, const State& state, uint32_t a, uint32_t b);

}  // namespace shatter
