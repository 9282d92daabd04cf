#include "engine/setup/reorder.h"

#include <algorithm>
#include <numeric>

namespace shatter {

namespace {
uint64_t spread(uint32_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}
uint32_t quantise(double v, double lo, double hi) {
  const double span = hi > lo ? hi - lo : 1.0;
  double t = (v - lo) / span;
  t = std::clamp(t, 0.0, 1.0);
  return static_cast<uint32_t>(t * 4294967295.0);
}
}  // namespace

uint64_t morton_key(double x, double y, double x0, double y0, double x1, double y1) {
  return spread(quantise(x, x0, x1)) | (spread(quantise(y, y0, y1)) << 1);
}

std::vector<uint32_t> morton_order(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  const auto [xl, xh] = std::minmax_element(x.begin(), x.end());
  const auto [yl, yh] = std::minmax_element(y.begin(), y.end());
  std::vector<uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = morton_key(x[i], y[i], *xl, *yl, *xh, *yh);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  return order;
}

}  // namespace shatter
