#pragma once
// System `probe_peak` (every step): each contact probe's largest force between two samples.
// A result keeps one sample every series_every, many steps apart, and a contact force pulse can
// be shorter than that (the beam's peak under the impactor falls by 28-44 kN/m within 0.125 us,
// README "The ensembles v10"), so the largest sample is not the largest force. This keeps, for
// the series' probes/NAME/peak, the largest |F| over every step since the previous sample on
// the output's cadence.
//
// Reads:  contact pairs and their slot forces (contact/a, contact/b, contact/fx, contact/fy).
// Writes: contact/probe_peak_run, contact/probe_peak, and at a sample contact/probe_fx and
// contact/probe_fy (the series' probes/NAME/fx, fy: the force is summed once a step, here).
// Parallel shape: one serial pass over the pairs for up to 16 probes (a max is exact in any
// order; each probe's sum runs over the pairs in their order, so it is the same bits as one
// pass per probe; the loop is a small part of a step).
#include <cstddef>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

// The force on each of probes first .. first + count - 1, on its body a from its body b (or from
// every other body), over the contact pairs now: the sum of their slot forces on a's side, N/m,
// into fx[q], fy[q] for probe first + q.
void contact_probe_forces(const Model& model, const State& state, std::size_t first, std::size_t count, double* fx,
                          double* fy);

// probe_peak_run: max |F| since the last cadence sample (that sample left out); at a sample,
// probe_peak takes the max with this step's |F|, and a cadence sample starts the run again. A
// sample taken only because the run ends there (info.end_only) does not start it again, so a
// continued run's next sample covers every step since the last cadence sample, as an
// uninterrupted run's does.
void track_probe_peaks(const Model& model, State& state, const StepInfo& info);

}  // namespace shatter
