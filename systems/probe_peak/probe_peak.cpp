#include "systems/probe_peak/probe_peak.h"

#include <algorithm>
#include <cmath>

namespace shatter {

void contact_probe_force(const Model& model, const State& state, std::size_t p, double& fx, double& fy) {
  // Contactor side slots 0..2, target side 3..5; b = kAnyProbeBody: from every other body (a's
  // pairs with itself are internal and left out).
  const auto& L = model.contact;
  const auto& C = state.contact;
  const uint32_t pa = L.probe_a[p], pb = L.probe_b[p];
  const bool any = pb == kAnyProbeBody;
  fx = 0;
  fy = 0;
  for (std::size_t k = 0; k < C.a.size(); ++k) {
    const uint32_t ba = model.triangles.body[C.a[k]], bb = model.triangles.body[C.b[k]];
    int side = -1;
    if (ba == pa && (any ? bb != pa : bb == pb)) side = 0;
    else if (bb == pa && (any ? ba != pa : ba == pb)) side = 3;
    if (side < 0) continue;
    for (int i = 0; i < 3; ++i) {
      fx += C.fx[6 * k + side + i];
      fy += C.fy[6 * k + side + i];
    }
  }
}

void track_probe_peaks(const Model& model, State& state, const StepInfo& info) {
  auto& C = state.contact;
  const bool restart = info.sample && !info.end_only;
  for (std::size_t p = 0; p < model.contact.probe_name.size(); ++p) {
    double fx, fy;
    contact_probe_force(model, state, p, fx, fy);
    const double r = std::max(C.probe_peak_run[p], std::hypot(fx, fy));
    if (info.sample) C.probe_peak[p] = r;
    C.probe_peak_run[p] = restart ? 0.0 : r;
  }
}

}  // namespace shatter
