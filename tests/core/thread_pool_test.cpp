#include "covey/core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace covey {
namespace {

TEST(ThreadPool, ChunksCoverTheRangeOnceAndInOrder) {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    for (int64_t n : {0, 1, 2, 7, 64, 1000}) {
      std::vector<int> hits(n, 0);
      pool.run(n, [&](int64_t begin, int64_t end) {
        for (int64_t i = begin; i < end; ++i) ++hits[i];
      });
      for (int64_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << "threads " << threads << " n " << n << " i " << i;
      int64_t expected_begin = 0;
      for (int t = 0; t < threads; ++t) {
        const auto [begin, end] = pool.chunk(n, t);
        EXPECT_EQ(begin, expected_begin);
        EXPECT_LE(end - begin, n / threads + 1);
        expected_begin = end;
      }
      EXPECT_EQ(expected_begin, n);
    }
  }
}

TEST(ThreadPool, EachChunkRunsOnItsOwnThreadAndTheCallerTakesChunkZero) {
  ThreadPool pool(3);
  std::vector<std::thread::id> ids(3);
  pool.run(3, [&](int64_t begin, int64_t) { ids[begin] = std::this_thread::get_id(); });
  EXPECT_EQ(ids[0], std::this_thread::get_id());
  EXPECT_NE(ids[1], ids[0]);
  EXPECT_NE(ids[2], ids[0]);
  EXPECT_NE(ids[1], ids[2]);
}

TEST(ThreadPool, ManyShortJobsAllComplete) {
  ThreadPool pool(3);
  std::vector<int64_t> sums(30, 0);
  int64_t total = 0;
  for (int job = 0; job < 2000; ++job) {
    pool.run(30, [&](int64_t begin, int64_t end) {
      for (int64_t i = begin; i < end; ++i) sums[i] += i;
    });
  }
  for (int64_t i = 0; i < 30; ++i) total += sums[i];
  EXPECT_EQ(total, 2000 * (29 * 30 / 2));
}

TEST(ThreadPool, JobsAfterTheWorkersParkedStillRun) {
  ThreadPool pool(2);
  std::atomic<int> count{0};
  for (int job = 0; job < 3; ++job) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // far beyond the spin: workers park
    pool.run(2, [&](int64_t begin, int64_t end) { count += static_cast<int>(end - begin); });
  }
  EXPECT_EQ(count.load(), 6);
}

TEST(ThreadPool, ExceptionsReachTheCallerAfterEveryChunkFinished) {
  ThreadPool pool(3);
  std::atomic<int> finished{0};
  try {
    pool.run(3, [&](int64_t begin, int64_t) {
      if (begin >= 1) throw std::runtime_error("chunk " + std::to_string(begin));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "chunk 1");  // the lowest failing chunk
  }
  EXPECT_EQ(finished.load(), 1);
  // The pool stays usable, and a stale error never resurfaces.
  int64_t covered = 0;
  std::atomic<int64_t> sum{0};
  pool.run(9, [&](int64_t begin, int64_t end) { sum += end - begin; });
  covered = sum.load();
  EXPECT_EQ(covered, 9);
}

TEST(ThreadPool, CallerExceptionAlsoPropagates) {
  for (int threads : {1, 2}) {
    ThreadPool pool(threads);
    EXPECT_THROW(pool.run(4,
                          [&](int64_t begin, int64_t) {
                            if (begin == 0) throw std::logic_error("caller chunk");
                          }),
                 std::logic_error);
  }
}

TEST(ThreadPool, RejectsZeroThreads) { EXPECT_THROW(ThreadPool(0), std::invalid_argument); }

}  // namespace
}  // namespace covey
