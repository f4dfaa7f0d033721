// Executors run the independent pieces of an iteration (rollouts, runs). Sequential is the
// default; ThreadPool is opt-in. Both call f(index, worker) with worker < workers(), so
// that callers can keep one workspace per worker. Neither allocates per call.
#pragma once

#include <atomic>
#include <chrono>
#include <concepts>
#include <condition_variable>
#include <cstddef>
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
/// Indices are handed out dynamically, so uneven work balances itself. Exceptions thrown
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
    using Fn = std::remove_reference_t<F>;
    {
      std::lock_guard lock(mutex_);
      job_context_ = const_cast<void*>(static_cast<const void*>(&f));
      job_invoke_ = [](void* ctx, std::size_t i, std::size_t w) { (*static_cast<Fn*>(ctx))(i, w); };
      job_count_ = count;
      next_.store(0, std::memory_order_relaxed);
      busy_.store(threads_.size(), std::memory_order_relaxed);
      error_ = nullptr;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    run_indices(0);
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
  void run_indices(std::size_t worker) {
    for (;;) {
      const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
      if (i >= job_count_) return;
      try {
        job_invoke_(job_context_, i, worker);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
        next_.store(job_count_, std::memory_order_relaxed);
      }
    }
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
      run_indices(worker);
      busy_.fetch_sub(1, std::memory_order_acq_rel);
    }
  }

  std::chrono::steady_clock::duration spin_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::size_t> generation_{0}, busy_{0}, next_{0};
  std::size_t job_count_ = 0;
  void* job_context_ = nullptr;
  void (*job_invoke_)(void*, std::size_t, std::size_t) = nullptr;
  std::exception_ptr error_;
};

}  // namespace motif
