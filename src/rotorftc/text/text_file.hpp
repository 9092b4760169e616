#pragma once
// Reading user text files (YAML, CSV command tables, runs.csv) with clear errors and bounded
// resources: every input is read in chunks up to a documented cap (docs/cli.md, "Input limits"),
// so an endless (/dev/zero, a FIFO) or oversized file is refused without being read whole.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <system_error>
#include <string_view>
#include <vector>

namespace rotorftc::text {

/// Caps on input files (docs/cli.md, "Input limits").
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
/// Scenario, vehicle and campaign YAML files (the largest shipped is a few KiB; yaml-cpp needs
/// about 250 MB and 10 s for 1 MiB of one flow list, so the cap stays at that).
inline constexpr std::size_t kMaxYamlBytes = 1 * kMiB;
/// Replay command tables and run logs read back (log.csv for `view`).
inline constexpr std::size_t kMaxCsvBytes = 512 * kMiB;
/// runs.csv: streamed line by line, each line at most kMaxRunsLineBytes, the file at most
/// kMaxRunsCsvBytes (10 million runs of about 1 KiB).
inline constexpr std::size_t kMaxRunsLineBytes = 64 * 1024;
inline constexpr std::uint64_t kMaxRunsCsvBytes = std::uint64_t{16} << 30;
/// A pipe or FIFO that sends nothing for this long is refused (it never hangs the tool).
inline constexpr int kPipeIdleTimeoutMs = 10'000;

/// Whole file as text, at most `max_bytes`. Pipes and FIFOs (`rotorftc run <(...)`,
/// /dev/stdin) are read to their end. Throws InputError when it is missing, a directory,
/// unreadable, larger than `max_bytes` (refused after reading at most max_bytes + 1 bytes, or at
/// once from the size of a regular file), a pipe idle for kPipeIdleTimeoutMs, binary (a NUL
/// byte or other control characters than tab, CR and LF) or not valid UTF-8.
std::string read_text_file(const std::string& path, std::size_t max_bytes = kMaxYamlBytes);

/// Reads a text file line by line in bounded chunks (runs.csv). Lines longer than
/// `max_line_bytes`, a file longer than `max_total_bytes`, binary bytes or a pipe idle for
/// kPipeIdleTimeoutMs throw InputError naming the file and line.
class LineReader {
 public:
  LineReader(const std::string& path, std::size_t max_line_bytes, std::uint64_t max_total_bytes);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  /// The next line without its '\n'; false at the end. `*terminated` tells whether the line
  /// ended with '\n' (false only for a last line cut short).
  bool next(std::string* line, bool* terminated);
  /// 1-based number of the line last returned.
  long line_number() const { return line_; }

 private:
  bool fill();
  std::string path_;
  std::size_t max_line_;
  std::uint64_t max_total_;
  int fd_ = -1;
  bool pipe_ = false;
  bool eof_ = false;
  std::string buf_;
  std::size_t pos_ = 0;
  std::uint64_t total_ = 0;
  long line_ = 0;
};

/// True when `s` is valid UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool valid_utf8(std::string_view s);
/// Byte offset of the first invalid UTF-8 sequence, or npos.
std::size_t invalid_utf8_at(std::string_view s);
/// Throws InputError "`what` = '...': not valid UTF-8 (byte 0x.. at offset N); ..." unless valid.
void require_utf8(std::string_view s, const std::string& what);

/// Trim ASCII blanks (space, tab, CR) at both ends.
std::string_view trim(std::string_view s);

/// Split on a delimiter (no quoting: rotorftc's CSV files hold numbers and names only).
std::vector<std::string_view> split(std::string_view s, char delim);

/// Parse a whole field (blanks trimmed, a leading '+' allowed) as a double; "inf" and "nan" are
/// accepted, trailing junk is not.
bool parse_double(std::string_view s, double* out);
/// Parse a whole field as a finite double ("nan", "inf" and trailing junk are rejected).
bool parse_finite_double(std::string_view s, double* out);

/// Parse a whole field (blanks trimmed, a leading '+' allowed) as an integer of type T in
/// [lo, hi], with std::from_chars: no overflow, no trailing junk, no fraction or exponent.
template <class T>
bool parse_integer(std::string_view s, T* out, T lo = std::numeric_limits<T>::min(),
                   T hi = std::numeric_limits<T>::max()) {
  s = trim(s);
  const bool plus = !s.empty() && s.front() == '+';
  if (plus) s.remove_prefix(1);
  if (s.empty() || s.front() == '+' || (plus && s.front() == '-')) return false;
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace rotorftc::text
