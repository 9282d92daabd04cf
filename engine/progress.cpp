#include "engine/progress.h"

#include <cstdio>

namespace shatter {

Progress::Progress(double end_time, bool quiet)
    : end_(end_time), quiet_(quiet), start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double t, uint64_t step) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < 0.5) return;
  last_ = now;
  const double wall = elapsed();
  const double frac = end_ > 0 ? t / end_ : 1.0;
  const double eta = frac > 0 ? wall * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "\r[%5.1f%%] t = %.4e s  step %llu  %.3g steps/s  elapsed %.0f s  ETA %.0f s   ",
               100.0 * frac, t, static_cast<unsigned long long>(step), step / (wall > 0 ? wall : 1), wall, eta);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish(double t, uint64_t step) {
  if (quiet_) return;
  const double wall = elapsed();
  std::fprintf(stderr, "%s[100.0%%] t = %.4e s  %llu steps in %.2f s\n", printed_ ? "\r" : "", t,
               static_cast<unsigned long long>(step), wall);
}

}  // namespace shatter
