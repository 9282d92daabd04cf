#pragma once
// Progress on stderr with an ETA, at most twice a second; silent when quiet.
#include <chrono>
#include <cstdint>

namespace shatter {

class Progress {
 public:
  Progress(double end_time, bool quiet);
  void update(double t, uint64_t step);
  void finish(double t, uint64_t step);
  double elapsed() const;

 private:
  double end_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace shatter
