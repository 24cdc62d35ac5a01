#include "covey/core/thread_pool.h"

#include <chrono>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace covey {

namespace {

// How long a waiting thread spins before parking. Back-to-back batch steps arrive well inside it,
// so a busy pool never pays a futex wake; a pool left idle longer parks and stops costing CPU.
constexpr auto kSpinTime = std::chrono::microseconds(100);

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Spins until done() or kSpinTime has passed; true if done() became true. After a short burst of
// pauses it yields between checks: on a machine with more runnable threads than cores, the thread
// being waited for may be the one this core should run.
template <class Done>
bool spin(Done done) {
  constexpr int kPauses = 1024;
  auto deadline = std::chrono::steady_clock::time_point::min();
  for (int i = 0;; ++i) {
    if (done()) return true;
    if (i < kPauses) {
      cpu_relax();
      continue;
    }
    std::this_thread::yield();
    const auto now = std::chrono::steady_clock::now();
    if (deadline == std::chrono::steady_clock::time_point::min()) {
      deadline = now + kSpinTime;
    } else if (now > deadline) {
      return false;
    }
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) : num_threads_(threads) {
  if (threads < 1) throw std::invalid_argument("ThreadPool needs at least one thread");
  errors_.resize(threads);
  workers_.reserve(threads - 1);
  try {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker(t); });
  } catch (...) {
    // The system refused a thread: stop the ones already started before reporting it.
    stop_workers();
    throw;
  }
}

ThreadPool::~ThreadPool() { stop_workers(); }

void ThreadPool::stop_workers() {
  stopping_ = true;
  generation_.fetch_add(1);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
  workers_.clear();
}

void ThreadPool::run_chunk(int t) {
  const auto [begin, end] = chunk(job_n_, t);
  if (begin == end) return;
  try {
    job_call_(job_context_, begin, end);
  } catch (...) {
    errors_[t] = std::current_exception();
  }
}

void ThreadPool::worker(int t) {
  uint32_t seen = 0;
  for (;;) {
    if (!spin([&] { return generation_.load(std::memory_order_acquire) != seen; })) {
      // Announce the park before re-checking (both seq_cst): either dispatch() sees the count and
      // notifies, or the wait below sees the new generation. No wake is ever lost.
      workers_parked_.fetch_add(1);
      while (generation_.load() == seen) generation_.wait(seen);
      workers_parked_.fetch_sub(1);
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stopping_) return;
    run_chunk(t);
    // The last worker to finish wakes the caller if it parked (same handshake as above).
    if (pending_.fetch_sub(1) == 1 && caller_parked_.load()) pending_.notify_one();
  }
}

void ThreadPool::dispatch(int64_t n, ChunkFn call, void* context) {
  if (num_threads_ == 1) {
    call(context, 0, n);
    return;
  }
  job_n_ = n;
  job_call_ = call;
  job_context_ = context;
  pending_.store(static_cast<uint32_t>(num_threads_ - 1), std::memory_order_relaxed);
  generation_.fetch_add(1);  // publishes the job
  if (workers_parked_.load() > 0) generation_.notify_all();

  run_chunk(0);

  if (!spin([&] { return pending_.load(std::memory_order_acquire) == 0; })) {
    caller_parked_.store(1);
    for (uint32_t left; (left = pending_.load()) != 0;) pending_.wait(left);
    caller_parked_.store(0);
  }
  for (auto& error : errors_) {
    if (error) {
      std::exception_ptr first = std::move(error);
      for (auto& e : errors_) e = nullptr;
      std::rethrow_exception(first);
    }
  }
}

}  // namespace covey
