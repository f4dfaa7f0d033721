// The executors' own cost, apart from any algorithm: one fork/join of an empty job, and the
// machine's floor for it, one cache line to the other core and back.
#include <benchmark/benchmark.h>

#include <atomic>
#include <motif/core/executor.hpp>
#include <thread>
#include <vector>

#include "core_round_trip.hpp"

namespace {

// What one parallel_for costs when the job is empty: the executor's own overhead, paid
// twice per STOMP iteration. Its floor is CoreRoundTrip below: the job's generation must
// reach the worker and the worker's "done" come back, one cache line each way.
void ThreadPoolForkJoin(benchmark::State& state) {
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(0)));
  std::vector<double> sink(pool.workers() * 8, 0.0);  // a cache line per worker
  for (auto _ : state) {
    pool.parallel_for(pool.workers(), [&](std::size_t i, std::size_t) { sink[i * 8] += 1.0; });
  }
  motif::bench::record_round_trip(state);
  benchmark::DoNotOptimize(sink.data());
}

// The physical floor of a fork/join on this machine: one iteration passes a counter to a
// partner thread and waits for its answer, one cache line to the other core and one back.
void CoreRoundTrip(benchmark::State& state) {
  struct alignas(64) Line {
    std::atomic<long> value{0};
  };
  Line ping, pong;
  std::atomic<bool> stop{false};
  std::thread partner([&] {
    long seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const long v = ping.value.load(std::memory_order_acquire);
      if (v != seen) pong.value.store(seen = v, std::memory_order_release);
    }
  });
  long i = 0;
  for (auto _ : state) {
    ping.value.store(++i, std::memory_order_release);
    while (pong.value.load(std::memory_order_acquire) != i) {
    }
  }
  stop.store(true);
  partner.join();
}

}  // namespace

BENCHMARK(ThreadPoolForkJoin)->ArgName("threads")->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(CoreRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();
