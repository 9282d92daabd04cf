#include "systems/sensors/sensors.h"

#include <cmath>

namespace shatter {

double max_principal(double sxx, double syy, double sxy) {
  const double c = 0.5 * (sxx + syy), d = 0.5 * (sxx - syy);
  return c + std::sqrt(d * d + sxy * sxy);
}

std::vector<SeriesColumn> sensor_columns(const Sensors& S) {
  std::vector<SeriesColumn> cols;
  for (std::size_t i = 0; i < S.size(); ++i) {
    const std::string base = "sensors/" + S.name[i] + "/";
    const uint8_t q = S.quantities[i];
    if (q & kStress)
      for (const char* c : {"stress_xx", "stress_yy", "stress_xy"}) cols.push_back({base + c, "Pa"});
    if (q & kMaxPrincipalStress) cols.push_back({base + "max_principal_stress", "Pa"});
    if (q & kVelocity)
      for (const char* c : {"velocity_x", "velocity_y"}) cols.push_back({base + c, "m/s"});
    if (q & kAcceleration)
      for (const char* c : {"acceleration_x", "acceleration_y"}) cols.push_back({base + c, "m/s^2"});
  }
  return cols;
}

void sample_sensors(const Model& model, State& state) {
  const auto& S = model.sensors;
  const auto& T = state.triangles;
  const auto& P = state.sample;
  auto& out = state.sensor_values;
  out.clear();
  for (std::size_t i = 0; i < S.size(); ++i) {
    const uint32_t t = S.triangle[i], n = S.node[i];
    const uint8_t q = S.quantities[i];
    if (q & kStress) {
      out.push_back(T.sxx[t]);
      out.push_back(T.syy[t]);
      out.push_back(T.sxy[t]);
    }
    if (q & kMaxPrincipalStress) out.push_back(max_principal(T.sxx[t], T.syy[t], T.sxy[t]));
    if (q & kVelocity) {
      out.push_back(P.vx[n]);
      out.push_back(P.vy[n]);
    }
    if (q & kAcceleration) {
      out.push_back(P.ax[n]);
      out.push_back(P.ay[n]);
    }
  }
}

}  // namespace shatter
