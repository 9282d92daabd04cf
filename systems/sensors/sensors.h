#pragma once
// System `sensors` (sample steps only): values at the sensor points, stress quantities
// from the containing triangle and kinematic ones from its nearest node.
//
// Reads:  triangles.sxx/syy/sxy, sample.vx/vy/ax/ay, sensors (Model).
// Writes: state.sensor_values, in the column order of sensor_columns(). Serial (few sensors).
#include <string>
#include <vector>

#include "engine/core/world.h"

namespace shatter {

struct SeriesColumn {
  std::string path;   // below /series, e.g. "sensors/RF1/stress_xx"
  std::string units;
};

std::vector<SeriesColumn> sensor_columns(const Sensors& sensors);

void sample_sensors(const Model& model, State& state);

// In-plane maximum principal stress of (sxx, syy, sxy).
double max_principal(double sxx, double syy, double sxy);

}  // namespace shatter
