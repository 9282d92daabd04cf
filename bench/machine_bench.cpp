// What the machine charges for sharing: BM_CacheLineRoundTrip passes one cache line back and
// forth between two threads (each waits for the other's write, then writes), the cost that
// the schedule's fixed parts avoid (engine/core/parts.h). Reported per round trip (`round_trip`).
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

static void BM_CacheLineRoundTrip(benchmark::State& st) {
  alignas(64) std::atomic<uint64_t> turn{0};
  constexpr uint64_t kTrips = 20000;
  for (auto _ : st) {
    turn.store(0);
    std::thread other([&] {
      for (uint64_t i = 0; i < kTrips; ++i) {
        while (turn.load(std::memory_order_acquire) != 2 * i + 1) {
        }
        turn.store(2 * i + 2, std::memory_order_release);
      }
    });
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t i = 0; i < kTrips; ++i) {
      turn.store(2 * i + 1, std::memory_order_release);
      while (turn.load(std::memory_order_acquire) != 2 * i + 2) {
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    other.join();
    st.SetIterationTime(s);
  }
  // Seconds per round trip (an iteration is kTrips of them).
  st.counters["round_trip"] = benchmark::Counter(static_cast<double>(st.iterations() * kTrips),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CacheLineRoundTrip)->UseManualTime()->Unit(benchmark::kMillisecond);
