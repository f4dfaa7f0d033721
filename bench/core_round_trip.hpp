// The time for one cache line to go to another core and come back, measured with two
// threads passing a counter. On a virtual machine it depends on where the host places the
// vCPUs, and it can change within a session (50-80, 120-150 and 520-690 ns were all seen on
// one 2-vCPU VM in an hour); every two-thread row reports it next to its time.
#pragma once

#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace motif::bench {

/// Nanoseconds per round trip, the mean over `trips` of them.
inline double core_round_trip_ns(long trips = 20000) {
  struct alignas(64) Line {
    std::atomic<long> value{0};
  };
  Line ping, pong;
  std::thread partner([&] {
    for (long i = 1; i <= trips; ++i) {
      while (ping.value.load(std::memory_order_acquire) != i) {
      }
      pong.value.store(i, std::memory_order_release);
    }
  });
  const auto start = std::chrono::steady_clock::now();
  for (long i = 1; i <= trips; ++i) {
    ping.value.store(i, std::memory_order_release);
    while (pong.value.load(std::memory_order_acquire) != i) {
    }
  }
  const auto stop = std::chrono::steady_clock::now();
  partner.join();
  return std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(trips);
}

/// Records the round trip, measured now, as the counter "round_trip_ns": call it after a
/// row's timing loop (a version that also measured it before, with the loop in a lambda,
/// timed those rows 4-5% slower).
inline void record_round_trip(benchmark::State& state) {
  state.counters["round_trip_ns"] = core_round_trip_ns();
}

}  // namespace motif::bench
