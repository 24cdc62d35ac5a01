// ThreadPool: runs one job over [0, n) on a fixed team of threads, for batch steps that take tens
// of microseconds.
//
// A pool of T threads is T - 1 workers plus the thread that calls run(). run(n, fn) splits [0, n)
// into T static chunks, chunk t = [n*t/T, n*(t+1)/T), calls fn(begin, end) once per non-empty
// chunk (the caller takes chunk 0) and returns when every chunk is done. Which thread runs which
// chunk is fixed, so work that writes only its own indices gives the same result for any T.
//
// Waking and finishing use a spin-then-park barrier: a waiting thread spins on an atomic counter
// for a bounded time (a batch step is shorter than a futex round trip), then parks on it with
// C++20 atomic wait/notify. Nothing allocates and no mutex or condition variable is touched per
// run, and an idle pool parks every worker, so it costs no CPU.
//
// An exception thrown by fn in any chunk is caught there; run() waits for every chunk, then
// rethrows the exception of the lowest-numbered failing chunk in the caller. run() is not
// reentrant: call it from one thread at a time, never from inside fn.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace covey {

class ThreadPool {
 public:
  // threads >= 1 (1: run() calls fn on the caller only, with no synchronisation).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return num_threads_; }

  // The chunk thread t of this pool gets for n items.
  std::pair<int64_t, int64_t> chunk(int64_t n, int t) const {
    return {n * t / num_threads_, n * (t + 1) / num_threads_};
  }

  // Calls fn(begin, end) over the static chunks of [0, n); see the header comment.
  template <class Fn>
  void run(int64_t n, Fn&& fn) {
    if (n <= 0) return;
    auto call = [](void* f, int64_t begin, int64_t end) { (*static_cast<std::remove_reference_t<Fn>*>(f))(begin, end); };
    dispatch(n, call, const_cast<void*>(static_cast<const void*>(&fn)));
  }

 private:
  using ChunkFn = void (*)(void*, int64_t, int64_t);

  void dispatch(int64_t n, ChunkFn call, void* context);
  void worker(int t);
  void run_chunk(int t);
  void stop_workers();

  // Spins until `value` differs from `old`, then parks until it does; returns the new value.
  static uint32_t await_change(std::atomic<uint32_t>& value, uint32_t old, std::atomic<int>& parked);

  int num_threads_;
  std::vector<std::thread> workers_;

  // The current job, published by a release increment of generation_.
  int64_t job_n_ = 0;
  ChunkFn job_call_ = nullptr;
  void* job_context_ = nullptr;
  std::vector<std::exception_ptr> errors_;  // [threads], one slot per chunk

  alignas(64) std::atomic<uint32_t> generation_{0};  // bumped once per job (and at shutdown)
  alignas(64) std::atomic<int> workers_parked_{0};
  alignas(64) std::atomic<uint32_t> pending_{0};     // workers still running the current job
  alignas(64) std::atomic<int> caller_parked_{0};
  bool stopping_ = false;
};

}  // namespace covey
