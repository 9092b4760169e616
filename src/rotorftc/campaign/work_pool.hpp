#pragma once
// Persistent worker threads for stepping many flights together (the Python module's
// BatchSimulation; docs/python.md). Unlike parallel_for (parallel.hpp), which starts threads for
// one call, a WorkPool keeps its threads across calls: run(n, fn) is called at every batch step.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rotorftc::campaign {

/// run(n, fn) splits [0, n) into one contiguous range per thread (the calling thread takes the
/// first), so that an item stays on the same core from call to call (a flight's few kB stay in
/// that core's cache); a thread that finishes its range takes kChunk-item chunks from the
/// others', so a worker the OS schedules late costs only its share. fn(lo, hi) handles items
/// [lo, hi); which thread handles an item must never change a result (items share nothing
/// mutable), so the outcome does not depend on the number of threads. An exception thrown by
/// fn stops handing out work and the first one is rethrown by run() on the calling thread.
class WorkPool {
 public:
  using Job = std::function<void(int, int)>;
  static constexpr int kChunk = 16;

  WorkPool() = default;
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;
  ~WorkPool() { stop(); }

  /// Starts `workers` threads beside the caller's (0: run() works on the calling thread alone).
  /// Threads that cannot be started (out of threads or memory) are left out: the others do
  /// their share. Returns the number of workers running. Call once, before run().
  int start(int workers) {
    stop();
    ranges_ = std::vector<Range>(static_cast<std::size_t>(std::max(0, workers) + 1));
    for (int t = 1; t <= workers; ++t) {
      try {
        threads_.emplace_back([this, t] { loop(t); });
      } catch (const std::system_error&) {
        break;
      }
    }
    ranges_.resize(threads_.size() + 1);
    return static_cast<int>(threads_.size());
  }
  int workers() const { return static_cast<int>(threads_.size()); }

  void run(int n, const Job& fn) {
    const int parts = static_cast<int>(ranges_.size());
    {
      std::lock_guard<std::mutex> lock(m_);
      for (int r = 0; r < parts; ++r) {
        auto& g = ranges_[static_cast<std::size_t>(r)];
        g.next.store(static_cast<int>(static_cast<long long>(n) * r / parts));
        g.end = static_cast<int>(static_cast<long long>(n) * (r + 1) / parts);
      }
      job_ = &fn;
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    work(fn, 0);
    std::unique_lock<std::mutex> lock(m_);
    idle_.wait(lock, [this] { return active_ == 0; });
    job_ = nullptr;
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }

 private:
  struct Range {
    alignas(64) std::atomic<int> next{0};
    int end = 0;
    Range() = default;
    Range(const Range& o) : next(o.next.load()), end(o.end) {}
  };
  void work(const Job& fn, int self) {
    const int parts = static_cast<int>(ranges_.size());
    for (int k = 0; k < parts; ++k) {
      Range& g = ranges_[static_cast<std::size_t>((self + k) % parts)];
      for (int lo; (lo = g.next.fetch_add(kChunk)) < g.end;) {
        try {
          fn(lo, std::min(g.end, lo + kChunk));
        } catch (...) {
          std::lock_guard<std::mutex> lock(m_);
          if (!error_) error_ = std::current_exception();
          for (auto& r : ranges_) r.next.store(r.end);  // stop handing out work
        }
      }
    }
  }
  bool finished() const {
    for (const auto& g : ranges_)
      if (g.next.load() < g.end) return false;
    return true;
  }
  void loop(int self) {
    std::uint64_t seen = 0;
    for (;;) {
      const Job* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        if (job_ == nullptr || finished()) continue;  // done without us
        job = job_;
        ++active_;
      }
      work(*job, self);
      {
        std::lock_guard<std::mutex> lock(m_);
        --active_;
      }
      idle_.notify_all();
    }
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
    threads_.clear();
    stop_ = false;
  }

  std::vector<std::thread> threads_;
  std::vector<Range> ranges_ = std::vector<Range>(1);
  std::mutex m_;
  std::condition_variable wake_, idle_;
  const Job* job_ = nullptr;
  std::exception_ptr error_;
  std::uint64_t generation_ = 0;
  int active_ = 0;
  bool stop_ = false;
};

}  // namespace rotorftc::campaign
