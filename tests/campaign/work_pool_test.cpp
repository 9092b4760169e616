// campaign::WorkPool: every item handled exactly once, whatever the number of workers and items;
// results stored by index do not depend on the workers; threads are reused across calls; an
// exception in a job reaches the caller. Built in the sanitizer configuration too (ASan + UBSan).
#include "rotorftc/campaign/work_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace rotorftc::campaign {
namespace {

TEST(WorkPool, EveryItemExactlyOnceForAnyWorkerAndItemCount) {
  for (int workers : {0, 1, 2, 3, 7}) {
    WorkPool pool;
    ASSERT_EQ(pool.start(workers), workers);
    for (int n : {0, 1, 2, 15, 16, 17, 100, 1001}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
      pool.run(n, [&](int lo, int hi) {
        ASSERT_LE(0, lo);
        ASSERT_LT(lo, hi);
        ASSERT_LE(hi, n);
        ASSERT_LE(hi - lo, WorkPool::kChunk);
        for (int i = lo; i < hi; ++i) hits[static_cast<std::size_t>(i)].fetch_add(1);
      });
      for (int i = 0; i < n; ++i)
        EXPECT_EQ(hits[static_cast<std::size_t>(i)].load(), 1)
            << "item " << i << " of " << n << ", " << workers << " workers";
    }
  }
}

// A per-item computation (an LCG iterated i times, like a flight stepped from its own seed)
// stored by index gives the same vector with any worker count.
TEST(WorkPool, ResultsByIndexDoNotDependOnWorkers) {
  auto compute = [](int workers) {
    WorkPool pool;
    pool.start(workers);
    std::vector<std::uint64_t> out(513, 0);
    for (int call = 0; call < 5; ++call)
      pool.run(513, [&](int lo, int hi) {
        for (int i = lo; i < hi; ++i) {
          std::uint64_t x = out[static_cast<std::size_t>(i)] + static_cast<std::uint64_t>(i);
          for (int k = 0; k < i % 37; ++k) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
          out[static_cast<std::size_t>(i)] = x;
        }
      });
    return out;
  };
  const auto one = compute(0);
  EXPECT_EQ(compute(1), one);
  EXPECT_EQ(compute(3), one);
}

TEST(WorkPool, ThreadsAreKeptAcrossCalls) {
  WorkPool pool;
  pool.start(2);
  std::set<std::thread::id> seen;
  std::mutex m;
  for (int call = 0; call < 200; ++call)
    pool.run(64, [&](int, int) {
      std::lock_guard<std::mutex> lock(m);
      seen.insert(std::this_thread::get_id());
    });
  // The caller and at most the two workers: no thread is started per call.
  EXPECT_LE(seen.size(), 3u);
  EXPECT_GE(seen.size(), 1u);
  EXPECT_EQ(pool.workers(), 2);
}

TEST(WorkPool, AnExceptionInAJobReachesTheCallerAndThePoolStaysUsable) {
  WorkPool pool;
  pool.start(2);
  EXPECT_THROW(pool.run(1000,
                        [](int lo, int hi) {
                          for (int i = lo; i < hi; ++i)
                            if (i == 517) throw std::runtime_error("item 517");
                        }),
               std::runtime_error);
  std::atomic<int> total{0};
  pool.run(100, [&](int lo, int hi) { total += hi - lo; });
  EXPECT_EQ(total.load(), 100);
}

}  // namespace
}  // namespace rotorftc::campaign
