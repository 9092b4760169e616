#pragma once
// Progress of a campaign on stderr: a bar redrawn in place on a terminal, plain lines every few
// seconds otherwise (logs of batch jobs): runs done/total, runs per second, time left.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace rotorftc::campaign {

class Progress {
 public:
  /// total: runs of this invocation's shard; already: runs found done (resume).
  Progress(std::int64_t total, std::int64_t already, bool enabled, std::FILE* out = stderr);
  /// One more run finished (call under the caller's lock).
  void tick();
  /// Final line.
  void finish();

 private:
  void draw(bool final);

  std::int64_t total_, already_, done_ = 0;
  bool enabled_, tty_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// "1h02m", "3m07s", "12s".
std::string format_duration(double seconds);

}  // namespace rotorftc::campaign
