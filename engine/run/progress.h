#pragma once
// Progress on stderr with an ETA, at most twice a second; silent when quiet.
#include <chrono>
#include <cstdint>

namespace shatter {

class Progress {
 public:
  // t0, step0: where the run starts (a resumed run: the checkpoint's), so that the rate and
  // the ETA count this run's steps only.
  Progress(double end_time, bool quiet, double t0 = 0.0, uint64_t step0 = 0);
  void update(double t, uint64_t step);
  void finish(double t, uint64_t step);
  double elapsed() const;

 private:
  double end_;
  bool quiet_;
  double t0_;
  uint64_t step0_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace shatter
