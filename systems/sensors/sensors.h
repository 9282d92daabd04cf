#pragma once
// System `sensors` (sample steps only): values at the sensor points, stress quantities
// from the containing triangle and kinematic ones from its nearest node; and the section
// forces of the section probes: the sum of the nodal forces f = m (a - g) over a section's
// nodes (ascending), which is the force its part of the body gets from the rest across the
// section (the forces among its own nodes cancel) plus any contact on that part, as an
// instrumented drop weight measures it; where a cutoff is given, also that force through a
// second-order Butterworth low-pass (butterworth2), as the instrument's bandwidth sees it.
//
// Reads:  triangles.sxx/syy/sxy, sample.vx/vy/ax/ay, nodes.fx/fy, section_filter, sensors (Model).
// Writes: state.sensor_values, in the column order of sensor_columns(); section_filter.
// Serial (few sensors).
#include <string>
#include <vector>

#include "engine/core/world.h"

namespace shatter {

struct SeriesColumn {
  std::string path;   // below /series, e.g. "sensors/RF1/stress_xx"
  std::string units;
};

std::vector<SeriesColumn> sensor_columns(const Sensors& sensors);

// t: the sample's time t^n (the low-pass takes its step from the last sample's). advance: false
// for a sample taken only because the run ends (StepInfo::end_only): the filtered forces are
// written, but the filters' memory is left as it was, so that a run continued past this end
// filters the samples of the uninterrupted run.
void sample_sensors(const Model& model, State& state, double t, bool advance = true);

// One sample x of a second-order Butterworth low-pass with the given cutoff (Hz) on samples dt
// apart (the bilinear transform, the cutoff prewarped; needs cutoff dt < 1/2): returns y_n.
// m = {x_{n-1}, x_{n-2}, y_{n-1}, y_{n-2}}, updated in place; m NaN (no sample yet) starts the
// filter at rest at x (y = x).
double butterworth2(double x, double cutoff, double dt, double m[4]);

// In-plane maximum principal stress of (sxx, syy, sxy).
double max_principal(double sxx, double syy, double sxy);

}  // namespace shatter
