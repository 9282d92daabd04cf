#include "systems/sensors/sensors.h"

#include <algorithm>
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
  for (std::size_t i = 0; i < S.sections(); ++i) {
    const std::string base = "probes/" + S.section_name[i] + "/";
    cols.push_back({base + "force_x", "N/m"});
    cols.push_back({base + "force_y", "N/m"});
    if (S.section_cutoff[i] > 0) {
      cols.push_back({base + "force_x_filtered", "N/m"});
      cols.push_back({base + "force_y_filtered", "N/m"});
    }
  }
  return cols;
}

double butterworth2(double x, double cutoff, double dt, double m[4]) {
  if (std::isnan(m[0])) {
    m[0] = m[1] = m[2] = m[3] = x;
    return x;
  }
  const double k = std::tan(M_PI * cutoff * dt), k2 = k * k, r2 = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + r2 * k + k2);
  const double b0 = k2 * norm, b1 = 2.0 * b0, a1 = 2.0 * (k2 - 1.0) * norm, a2 = (1.0 - r2 * k + k2) * norm;
  const double y = b0 * x + b1 * m[0] + b0 * m[1] - a1 * m[2] - a2 * m[3];
  m[1] = m[0];
  m[0] = x;
  m[3] = m[2];
  m[2] = y;
  return y;
}

namespace {
// The section probes' forces (and filtered forces), appended to `out` in sensor_columns' order.
void sample_sections(const Model& model, State& state, double t, bool advance, std::vector<double>& out) {
  const auto& S = model.sensors;
  const auto& N = state.nodes;
  for (std::size_t i = 0; i < S.sections(); ++i) {
    double fx = 0, fy = 0;
    for (uint32_t k = S.section_offsets[i]; k != S.section_offsets[i + 1]; ++k) {
      fx += N.fx[S.section_nodes[k]];
      fy += N.fy[S.section_nodes[k]];
    }
    out.push_back(fx);
    out.push_back(fy);
    double* kept = state.section_filter.data() + 9 * i;  // {x memory, y memory, last time}
    double scratch[9];
    double* f = kept;
    if (!advance) {  // the end-only sample: filter a copy
      std::copy(kept, kept + 9, scratch);
      f = scratch;
    }
    if (S.section_cutoff[i] > 0) {
      const double dt = t - f[8];  // NaN at the first sample: the filters start at rest there
      out.push_back(butterworth2(fx, S.section_cutoff[i], dt, f));
      out.push_back(butterworth2(fy, S.section_cutoff[i], dt, f + 4));
    }
    f[8] = t;
  }
}
}  // namespace

void sample_sensors(const Model& model, State& state, double t, bool advance) {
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
  sample_sections(model, state, t, advance, out);
}

}  // namespace shatter
