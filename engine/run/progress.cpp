#include "engine/run/progress.h"

#include <cstdio>

namespace shatter {

Progress::Progress(double end_time, bool quiet, double t0, uint64_t step0)
    : end_(end_time), quiet_(quiet), t0_(t0), step0_(step0), start_(std::chrono::steady_clock::now()), last_(start_) {}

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
  const double done = end_ > t0_ ? (t - t0_) / (end_ - t0_) : 1.0;  // of this run's share
  const double eta = done > 0 ? wall * (1.0 - done) / done : 0.0;
  const double steps = static_cast<double>(step - step0_);
  std::fprintf(stderr, "\r[%5.1f%%] t = %.4e s  step %llu  %.3g steps/s  elapsed %.0f s  ETA %.0f s   ",
               100.0 * frac, t, static_cast<unsigned long long>(step), steps / (wall > 0 ? wall : 1), wall, eta);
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
