#pragma once
// What a caller sees of a long set-up and how it stops one: the static solve and the
// relaxation of a residual stress (engine/setup/prestress.h) take minutes on coarse beam
// meshes, where the relaxation runs to its step cap (FTG-FTG-rs at 2 mm: 200,000 steps).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

namespace shatter {

struct SetupWatch {
  bool quiet = true;                        // false: a progress line on stderr, at most twice a second
  const std::atomic<bool>* stop = nullptr;  // polled; once set, the set-up ends early (report.relax.stopped)
  bool stopped() const { return stop != nullptr && stop->load(); }
};

// The progress line of a set-up stage, rewritten in place (as the run's, engine/run/progress.h)
// and ended with a newline once the stage is over; silent when quiet.
class SetupProgress {
 public:
  explicit SetupProgress(const SetupWatch& watch) : quiet_(watch.quiet), start_(std::chrono::steady_clock::now()) {}
  ~SetupProgress() {
    if (printed_) std::fputc('\n', stderr);
  }
  SetupProgress(const SetupProgress&) = delete;
  SetupProgress& operator=(const SetupProgress&) = delete;
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  // True when a line is due (the first call, then every half second).
  bool due() {
    if (quiet_) return false;
    const auto now = std::chrono::steady_clock::now();
    if (printed_ && std::chrono::duration<double>(now - last_).count() < 0.5) return false;
    last_ = now;
    return true;
  }
  void show(const std::string& line) {
    std::fprintf(stderr, "\r%s   ", line.c_str());
    std::fflush(stderr);
    printed_ = true;
  }

 private:
  bool quiet_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace shatter
