// Executors run the independent pieces of an iteration (rollouts, runs). Sequential is the
// default; ThreadPool is opt-in. Both call f(index, worker) with worker < workers(), so
// that callers can keep one workspace per worker. Neither allocates per call.
#pragma once

#include <atomic>
#include <chrono>
#include <concepts>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "motif/core/check.hpp"

namespace motif {

/// What the optimisers ask of an executor: workers() (how many workspaces to keep) and
/// parallel_for(count, f) calling f(index, worker).
template <class E>
concept TaskExecutor = requires(E& e) {
  { e.workers() } -> std::convertible_to<std::size_t>;
};

class SequentialExecutor {
 public:
  static constexpr std::size_t workers() noexcept { return 1; }
  template <class F>
  void parallel_for(std::size_t count, F&& f) {
    for (std::size_t i = 0; i < count; ++i) f(i, std::size_t{0});
  }
};

/// A fixed pool of threads; the calling thread works too (it is worker 0).
/// Each worker starts on its own contiguous share of the indices and then helps with what is
/// left of the others', so uneven work balances itself. Exceptions thrown
/// by f are rethrown in the caller (the first one wins).
///
/// Workers spin for a short while (about spin_microseconds) after each job before they
/// sleep: STOMP iterations take tens of microseconds, about what a futex wake-up costs.
class ThreadPool {
 public:
  explicit ThreadPool(std::size_t threads, double spin_microseconds = 200.0)
      : spin_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double, std::micro>(spin_microseconds))) {
    detail::require_at_least("motif::ThreadPool", "threads", static_cast<long long>(threads), 1);
    detail::require_non_negative("motif::ThreadPool", "spin_microseconds", spin_microseconds);
    cursors_ = std::vector<Cursor>(threads);
    for (std::size_t w = 1; w < threads; ++w) threads_.emplace_back([this, w] { work_loop(w); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      std::lock_guard lock(mutex_);
      stopping_.store(true);
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  std::size_t workers() const noexcept { return threads_.size() + 1; }

  template <class F>
  void parallel_for(std::size_t count, F&& f) {
    if (count == 0) return;
    if (threads_.empty() || count == 1) {
      for (std::size_t i = 0; i < count; ++i) f(i, std::size_t{0});
      return;
    }
    detail::require_in_range("motif::ThreadPool::parallel_for", "count", static_cast<double>(count), 0.0,
                             static_cast<double>(taken_mask));
    using Fn = std::remove_reference_t<F>;
    std::size_t generation = 0;
    {
      std::lock_guard lock(mutex_);
      job_context_ = const_cast<void*>(static_cast<const void*>(&f));
      job_invoke_ = [](void* ctx, std::size_t i, std::size_t w) { (*static_cast<Fn*>(ctx))(i, w); };
      job_count_ = count;
      busy_.store(threads_.size(), std::memory_order_relaxed);
      error_ = nullptr;
      generation = generation_.fetch_add(1, std::memory_order_release) + 1;
    }
    wake_.notify_all();
    run_indices(0, generation);
    // The workers finish within the job's own time: spin for them, pausing rather than
    // yielding (a system call, which can outlast the wait it was meant to fill).
    for (int spins = 0; busy_.load(std::memory_order_acquire) != 0; ++spins) {
      if (spins < 4096)
        cpu_relax();
      else
        std::this_thread::yield();
    }
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
  }

  // Worker w owns the contiguous range w of the indices (w count / workers to the next) and
  // takes its indices in order; one that has finished its own takes what is left of the
  // others'. So a slab or a range of rollouts stays on the core that had it in the previous
  // job. A cursor holds the job's stamp and how many of its range's indices are taken, so
  // that nobody resets it per job: the caller writes no line of the workers' to start a job,
  // and a job of one index per worker (a STOMP iteration) shares no counter at all.
  static constexpr std::uint64_t taken_mask = 0xffffffffu;
  struct alignas(64) Cursor {
    std::atomic<std::uint64_t> state{0};  // stamp << 32 | indices taken
  };

  // The next index of `cursor`'s range in the job stamped `stamp`, if one is left.
  static bool claim(Cursor& cursor, std::uint64_t stamp, std::size_t length, std::size_t& taken) {
    std::uint64_t s = cursor.state.load(std::memory_order_relaxed);
    for (;;) {
      const bool current = (s & ~taken_mask) == stamp;
      const std::uint64_t done = current ? (s & taken_mask) : 0;
      if (done >= length) {
        // An owner with nothing to run still stamps its cursor, so that a stamp from 2^32
        // jobs ago cannot pass for the current one.
        if (!current) cursor.state.compare_exchange_strong(s, stamp, std::memory_order_relaxed);
        return false;
      }
      if (cursor.state.compare_exchange_weak(s, stamp | (done + 1), std::memory_order_relaxed)) {
        taken = static_cast<std::size_t>(done);
        return true;
      }
    }
  }

  void run_indices(std::size_t worker, std::size_t generation) {
    const std::uint64_t stamp = static_cast<std::uint64_t>(static_cast<std::uint32_t>(generation)) << 32;
    const std::size_t workers = cursors_.size(), count = job_count_;
    auto drain = [&](std::size_t r) {
      const std::size_t begin = r * count / workers, length = (r + 1) * count / workers - begin;
      std::size_t taken = 0;
      while (claim(cursors_[r], stamp, length, taken)) {
        try {
          job_invoke_(job_context_, begin + taken, worker);
        } catch (...) {
          std::lock_guard lock(mutex_);
          if (!error_) error_ = std::current_exception();
          for (Cursor& c : cursors_) c.state.store(stamp | taken_mask, std::memory_order_relaxed);  // no more
        }
      }
    };
    drain(worker);
    // With at most one index per worker there is nothing worth taking from another (and
    // looking would cost a cache line from its core).
    if (count <= workers) return;
    for (std::size_t v = 1; v < workers; ++v) drain((worker + v) % workers);
  }

  void work_loop(std::size_t worker) {
    std::size_t seen = 0;
    for (;;) {
      // Spin a little for the next job, then sleep.
      const auto until = std::chrono::steady_clock::now() + spin_;
      std::size_t g = seen;
      while ((g = generation_.load(std::memory_order_acquire)) == seen && !stopping_.load() &&
             std::chrono::steady_clock::now() < until) {
        cpu_relax();
      }
      if (stopping_.load()) return;
      // A job seen while spinning needs no lock: its fields were written before its
      // generation was released. Only a worker that is about to sleep takes the mutex.
      if (g == seen) {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stopping_.load() || generation_.load() != seen; });
        if (stopping_.load()) return;
        g = generation_.load();
      }
      seen = g;
      run_indices(worker, g);
      busy_.fetch_sub(1, std::memory_order_acq_rel);
    }
  }

  // Laid out by who writes what: a worker starting a job reads one line the caller wrote
  // (the job's), and the caller waiting reads one line the workers wrote (busy_).
  std::chrono::steady_clock::duration spin_;
  std::vector<std::thread> threads_;
  std::vector<Cursor> cursors_;  // one per worker
  std::mutex mutex_;
  std::condition_variable wake_;
  std::exception_ptr error_;
  alignas(64) std::atomic<std::size_t> generation_{0};
  std::atomic<bool> stopping_{false};
  std::size_t job_count_ = 0;
  void* job_context_ = nullptr;
  void (*job_invoke_)(void*, std::size_t, std::size_t) = nullptr;
  alignas(64) std::atomic<std::size_t> busy_{0};  // last: the object's size rounds its line up
};

}  // namespace motif
