#pragma once
// Runs fn(i) for i in [0, n) on `jobs` threads. Work is handed out by an atomic counter; results
// must be stored by index, so the outcome never depends on the number of threads or the order.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "rotorftc/text/error.hpp"

namespace rotorftc::campaign {

template <class Fn>
void parallel_for(std::size_t n, unsigned jobs, Fn&& fn) {
  jobs = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(std::max<std::size_t>(n, 1))));
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;  // stop handing out work
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(jobs);
  for (unsigned t = 1; t < jobs; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      // Out of threads (ulimit -u, memory): the threads started so far and this one do the
      // work; results are stored by index, so they are the same.
      std::fprintf(stderr, "rotorftc: could start only %u of %u threads (%s); continuing\n", t,
                   jobs, e.what());
      break;
    }
  }
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// Default number of jobs: the machine's cores.
inline unsigned default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

/// --jobs is capped at this multiple of the hardware threads.
inline constexpr unsigned kMaxJobsPerHardwareThread = 4;
inline unsigned max_jobs() { return kMaxJobsPerHardwareThread * default_jobs(); }

/// --jobs N: 0 means default_jobs(); above max_jobs() throws text::InputError (exit 2).
inline unsigned checked_jobs(unsigned requested) {
  if (requested == 0) return default_jobs();
  if (requested > max_jobs())
    throw text::InputError("--jobs " + std::to_string(requested) + ": expected at most " +
                           std::to_string(max_jobs()) + " (" +
                           std::to_string(kMaxJobsPerHardwareThread) + " x the " +
                           std::to_string(default_jobs()) + " hardware threads of this machine)");
  return requested;
}

}  // namespace rotorftc::campaign
