#include "systems/probe_peak/probe_peak.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace shatter {

namespace {

// Which side of pair k probe p takes: 0 (a's slots 0..2), 3 (b's slots 3..5) or -1 (neither).
// b = kAnyProbeBody: from every other body (a's pairs with itself are internal and left out).
int probe_side(const ContactLaws& L, std::size_t p, uint32_t ba, uint32_t bb) {
  const uint32_t pa = L.probe_a[p], pb = L.probe_b[p];
  const bool any = pb == kAnyProbeBody;
  if (ba == pa && (any ? bb != pa : bb == pb)) return 0;
  if (bb == pa && (any ? ba != pa : ba == pb)) return 3;
  return -1;
}

}  // namespace

void contact_probe_forces(const Model& model, const State& state, std::size_t first, std::size_t count, double* fx,
                          double* fy) {
  const auto& C = state.contact;
  std::fill(fx, fx + count, 0.0);
  std::fill(fy, fy + count, 0.0);
  for (std::size_t k = 0; k < C.a.size(); ++k) {
    const uint32_t ba = model.triangles.body[C.a[k]], bb = model.triangles.body[C.b[k]];
    for (std::size_t q = 0; q < count; ++q) {
      const int side = probe_side(model.contact, first + q, ba, bb);
      if (side < 0) continue;
      for (int i = 0; i < 3; ++i) {
        fx[q] += C.fx[6 * k + side + i];
        fy[q] += C.fy[6 * k + side + i];
      }
    }
  }
}

void track_probe_peaks(const Model& model, State& state, const StepInfo& info) {
  auto& C = state.contact;
  const bool restart = info.sample && !info.end_only;
  // Probes in groups of kGroup, one pass over the pairs for each group (a scene has a few).
  constexpr std::size_t kGroup = 16;
  std::array<double, kGroup> fx, fy;
  const std::size_t n = model.contact.probe_name.size();
  for (std::size_t first = 0; first < n; first += kGroup) {
    const std::size_t count = std::min(kGroup, n - first);
    contact_probe_forces(model, state, first, count, fx.data(), fy.data());
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t p = first + q;
      const double r = std::max(C.probe_peak_run[p], std::hypot(fx[q], fy[q]));
      if (info.sample) {
        C.probe_peak[p] = r;
        C.probe_fx[p] = fx[q];  // the series' probes/NAME/fx, fy, and time.stop's force
        C.probe_fy[p] = fy[q];
      }
      C.probe_peak_run[p] = restart ? 0.0 : r;
    }
  }
}

}  // namespace shatter
