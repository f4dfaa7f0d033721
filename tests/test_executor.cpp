#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <motif/core/executor.hpp>
#include <stdexcept>
#include <thread>
#include <vector>

TEST(Executor, ThreadPoolVisitsEveryIndexOnce) {
  motif::ThreadPool pool(2);
  EXPECT_EQ(pool.workers(), 2u);
  for (std::size_t count : {0u, 1u, 2u, 17u, 1000u}) {
    std::vector<std::atomic<int>> hits(count);
    std::atomic<int> bad_worker{0};
    pool.parallel_for(count, [&](std::size_t i, std::size_t w) {
      hits[i].fetch_add(1);
      if (w >= pool.workers()) bad_worker = 1;
    });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
    EXPECT_EQ(bad_worker.load(), 0);
  }
}

TEST(Executor, ThreadPoolRethrows) {
  motif::ThreadPool pool(2);
  EXPECT_THROW(pool.parallel_for(100,
                                 [](std::size_t i, std::size_t) {
                                   if (i == 37) throw std::runtime_error("boom");
                                 }),
               std::runtime_error);
  // Still usable afterwards.
  std::atomic<int> n{0};
  pool.parallel_for(10, [&](std::size_t, std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 10);
}

TEST(Executor, ThreadPoolNeedsAThread) {
  EXPECT_THROW(motif::ThreadPool(0), std::invalid_argument);
}

TEST(Executor, Sequential) {
  motif::SequentialExecutor seq;
  std::vector<int> order;
  seq.parallel_for(5, [&](std::size_t i, std::size_t w) {
    EXPECT_EQ(w, 0u);
    order.push_back(static_cast<int>(i));
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

// Workers that spin pick a job up without the mutex; workers that do not spin (0 us) sleep
// between every two jobs and must still be woken for each, with every index run once and
// by a worker that exists. A lost wake-up hangs here (ctest's timeout reports it).
TEST(Executor, ThreadPoolRunsBackToBackJobsSpinningOrAsleep) {
  for (double spin_us : {0.0, 200.0}) {
    motif::ThreadPool pool(3, spin_us);
    std::vector<std::atomic<int>> hits(3);
    std::atomic<int> workers_seen{0};
    for (int job = 0; job < 3000; ++job) {
      std::atomic<int> mask{0};
      pool.parallel_for(3, [&](std::size_t i, std::size_t w) {
        hits[i].fetch_add(1);
        mask.fetch_or(1 << w);
      });
      workers_seen.fetch_or(mask.load());
      if (job % 500 == 0) std::this_thread::sleep_for(std::chrono::microseconds(500));  // let them sleep
    }
    for (auto& h : hits) EXPECT_EQ(h.load(), 3000) << "spin " << spin_us;
    EXPECT_EQ(workers_seen.load() & ~0b111, 0) << "a worker index out of range";
  }
}

// Worker 0 (the caller, which claims its own range first) owns indices 0-3 of 8 on two
// workers. It stays in index 0 until 1-3 have run, which only the other worker can do once
// its own 4-7 are done: without taking from another's range this would wait out the 10 s.
TEST(Executor, ThreadPoolTakesWhatAStuckWorkerHasLeft) {
  motif::ThreadPool pool(2);
  std::vector<std::atomic<int>> by(8);
  std::atomic<int> others_done{0};
  pool.parallel_for(8, [&](std::size_t i, std::size_t w) {
    by[i] = static_cast<int>(w) + 1;
    if (i >= 1 && i <= 3) ++others_done;
    if (i == 0) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (others_done.load() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    }
  });
  EXPECT_EQ(by[0].load(), 1);
  for (std::size_t i = 1; i < 8; ++i) EXPECT_EQ(by[i].load(), 2) << i;
}

TEST(Executor, ThreadPoolRefusesMoreIndicesThanItCounts) {
  motif::ThreadPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.parallel_for(std::size_t{1} << 33, [&](std::size_t, std::size_t) { ++ran; }),
               std::invalid_argument);
  EXPECT_EQ(ran.load(), 0);
}

// Each worker starts on its own contiguous share: of 8 indices on two workers the caller's
// first is 0 and the other worker's first is 4. Every worker's first index waits (up to 10 s)
// until both have started one, so neither can take the other's range first; a pool handing
// out indices one at a time from a shared counter gives the second worker index 1.
TEST(Executor, ThreadPoolStartsEachWorkerOnItsOwnRange) {
  motif::ThreadPool pool(2);
  for (int job = 0; job < 20; ++job) {
    std::vector<std::atomic<int>> first(2);
    for (auto& f : first) f = -1;
    std::atomic<int> started{0};
    pool.parallel_for(8, [&](std::size_t i, std::size_t w) {
      int none = -1;
      if (!first[w].compare_exchange_strong(none, static_cast<int>(i))) return;
      ++started;
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (started.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    });
    EXPECT_EQ(first[0].load(), 0);
    EXPECT_EQ(first[1].load(), 4);
  }
}
