// SPDX-License-Identifier: GPL-3.0-or-later
//
// Work computed ahead of its turn on TBB's worker threads while the calling thread decides
// it in order. A decision waits only for the one result it needs, never for a whole batch
// (batches waited for their slowest member: two threads were no faster than one), and the
// deciding thread runs, itself, whatever no worker has started. Without TBB, or with one
// thread, every job runs on the deciding thread when its turn comes.
#pragma once

#include <plushseg/internal/parallel.h>

#include <boost/property_map/property_map.hpp>

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <thread>
#include <utility>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#endif

namespace plushseg::internal {

/// One piece of work and its result, run at most once, by whichever thread starts it first.
/// The work must not throw (keep an exception in the result instead).
template <class Result>
class Speculative_job {
 public:
  explicit Speculative_job(std::function<void(Result&)> work) : work_(std::move(work)) {}

  /// Runs the work unless it was started or cancelled already; true if this call ran it.
  bool try_run() {
    int expected = idle;
    if (!state_.compare_exchange_strong(expected, running, std::memory_order_acq_rel)) return false;
    work_(result_);
    state_.store(finished_state, std::memory_order_release);
    return true;
  }
  /// A job no longer wanted: it will not start (one already running still finishes).
  void cancel() {
    int expected = idle;
    state_.compare_exchange_strong(expected, cancelled, std::memory_order_acq_rel);
  }
  bool started() const { return state_.load(std::memory_order_acquire) != idle; }
  bool finished() const { return state_.load(std::memory_order_acquire) == finished_state; }
  /// \pre finished()
  Result& result() { return result_; }

 private:
  enum { idle, running, finished_state, cancelled };
  std::atomic<int> state_{idle};
  std::function<void(Result&)> work_;
  Result result_;
};

/// Hands jobs to worker threads and, on destruction, waits until none is running (jobs may
/// refer to the caller's data). Construct it inside run_with_threads().
class Speculation {
 public:
  /// `parallel`: whether workers may run jobs (false: jobs run only in finish()).
  explicit Speculation(bool parallel) : parallel_(parallel && has_parallelism()) {}
  Speculation(const Speculation&) = delete;
  Speculation& operator=(const Speculation&) = delete;
  ~Speculation() {
#ifdef CGAL_LINKED_WITH_TBB
    try {
      group_.wait();
    } catch (...) {  // jobs do not throw; nothing to report from a destructor
    }
#endif
  }

  bool parallel() const { return parallel_; }

  /// Offers `job` to the workers (oldest offered first); a no-op without them.
  template <class Result>
  void launch(const std::shared_ptr<Speculative_job<Result>>& job) {
#ifdef CGAL_LINKED_WITH_TBB
    if (parallel_) group_.run([job] { job->try_run(); });
#else
    (void)job;
#endif
  }

  /// Returns once `job` has finished: runs it here if nobody has started it, and otherwise,
  /// while a worker runs it, calls `help()` (run some other job; false when there is none).
  template <class Result, class Help>
  static void finish(Speculative_job<Result>& job, const Help& help) {
    if (job.try_run()) return;
    while (!job.finished())
      if (!help()) std::this_thread::yield();
  }

 private:
  bool parallel_;
#ifdef CGAL_LINKED_WITH_TBB
  tbb::task_group group_;
#endif
};

/// Calls f() with at most `threads` threads available to the parallel work it starts
/// (0: all; 1: f's own thread only).
template <class F>
void run_with_threads(std::size_t threads, const F& f) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threads > 1) {
    tbb::task_arena arena(static_cast<int>(threads));
    arena.execute(f);
    return;
  }
#endif
  f();
}

/// A readable property map of flags that one thread sets while others read it (relaxed
/// atomics: a reader racing a write sees the old or the new flag, never a torn word, and
/// callers discard what such a reader computed). Built from, and kept in step with, a map the
/// caller owns.
template <class Key>
class Shared_flags {
 public:
  template <class Range, class Map>
  Shared_flags(const Range& keys, std::size_t size, Map map) : flags_(new std::atomic<char>[size]) {
    for (std::size_t i = 0; i < size; ++i) flags_[i].store(0, std::memory_order_relaxed);
    for (Key k : keys) set(k, get(map, k));
  }
  void set(Key k, bool on) { flags_[static_cast<std::size_t>(k)].store(on, std::memory_order_relaxed); }
  bool operator[](Key k) const { return flags_[static_cast<std::size_t>(k)].load(std::memory_order_relaxed) != 0; }

  /// The flags as a readable property map (valid while this object lives).
  struct Map {
    using key_type = Key;
    using value_type = bool;
    using reference = bool;
    using category = boost::readable_property_map_tag;
    const Shared_flags* flags;
    friend bool get(const Map& m, Key k) { return (*m.flags)[k]; }
  };
  Map map() const { return {this}; }

 private:
  std::unique_ptr<std::atomic<char>[]> flags_;
};

}  // namespace plushseg::internal
