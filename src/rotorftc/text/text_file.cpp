#include "rotorftc/text/text_file.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <system_error>

#include "rotorftc/text/error.hpp"

namespace rotorftc::text {

std::string located(const std::string& file, long line, const std::string& message) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line;
  os << ": " << message;
  return os.str();
}

namespace {

std::string os_error(int err) { return std::error_code(err, std::generic_category()).message(); }

std::string mib_text(std::uint64_t bytes) {
  std::ostringstream os;
  if (bytes % kMiB == 0)
    os << bytes / kMiB << " MiB";
  else
    os << bytes << " bytes";
  return os.str();
}

/// Opens `path` for reading without blocking on a FIFO that has no writer yet. Sets *pipe for
/// anything that is not a regular file (pipes, FIFOs, character devices) and *size for regular
/// files.
int open_input(const std::string& path, bool* pipe, std::uint64_t* size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) throw InputError(located(path, 0, "no such file"));
    if (err == ELOOP)
      throw InputError(located(path, 0, "too many levels of symbolic links (a symlink loop?)"));
    throw InputError(located(path, 0, "cannot be opened for reading: " + os_error(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError(located(path, 0, "cannot be read: " + os_error(err)));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError(located(path, 0, "is a directory, expected a file"));
  }
  *pipe = !S_ISREG(st.st_mode);
  *size = S_ISREG(st.st_mode) ? static_cast<std::uint64_t>(st.st_size) : 0;
  return fd;
}

/// One read of at most `n` bytes; 0 at the end. A pipe is waited for at most
/// kPipeIdleTimeoutMs.
std::size_t read_chunk(int fd, bool pipe, char* out, std::size_t n, const std::string& path) {
  for (;;) {
    if (pipe) {
      pollfd p{fd, POLLIN, 0};
      const int r = ::poll(&p, 1, kPipeIdleTimeoutMs);
      if (r < 0 && errno == EINTR) continue;
      if (r == 0)
        throw InputError(located(path, 0,
                                 "a pipe that sent nothing for " +
                                     std::to_string(kPipeIdleTimeoutMs / 1000) +
                                     " s: refused (give a regular file, or a pipe that ends)"));
    }
    const ssize_t got = ::read(fd, out, n);
    if (got >= 0) return static_cast<std::size_t>(got);
    if (errno == EINTR || errno == EAGAIN) continue;
    throw InputError(located(path, 0, "read failed: " + os_error(errno)));
  }
}

struct FdCloser {
  int fd;
  ~FdCloser() {
    if (fd >= 0) ::close(fd);
  }
};

/// Throws for a control byte other than tab, CR and LF in `chunk`; `line` counts newlines.
void check_text_bytes(std::string_view chunk, const std::string& path, long* line) {
  for (char c : chunk) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') ++*line;
    if (u < 0x20 && c != '\n' && c != '\r' && c != '\t') {
      std::ostringstream os;
      os << "binary content (byte 0x" << std::hex << static_cast<int>(u)
         << "), expected a text file";
      throw InputError(located(path, *line, os.str()));
    }
  }
}

void check_utf8(const std::string& text, const std::string& path) {
  const std::size_t at = invalid_utf8_at(text);
  if (at == std::string::npos) return;
  const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() +
                                                     static_cast<std::ptrdiff_t>(at), '\n'));
  std::ostringstream os;
  os << "not valid UTF-8 (byte 0x" << std::hex
     << static_cast<int>(static_cast<unsigned char>(text[at]))
     << "): expected a UTF-8 text file";
  throw InputError(located(path, line, os.str()));
}

[[noreturn]] void too_large(const std::string& path, std::uint64_t cap, const std::string& size) {
  throw InputError(located(path, 0, "larger than the limit of " + mib_text(cap) + size +
                                        ": refused (docs/cli.md, \"Input limits\")"));
}

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  bool pipe = false;
  std::uint64_t size = 0;
  const FdCloser fd{open_input(path, &pipe, &size)};
  if (!pipe && size > max_bytes) too_large(path, max_bytes, " (" + std::to_string(size) + " bytes)");
  std::string text;
  long line = 1;
  constexpr std::size_t kChunk = 64 * 1024;
  for (;;) {
    const std::size_t old = text.size();
    text.resize(old + kChunk);
    const std::size_t got = read_chunk(fd.fd, pipe, text.data() + old, kChunk, path);
    text.resize(old + got);
    if (got == 0) break;
    check_text_bytes(std::string_view(text).substr(old), path, &line);
    if (text.size() > max_bytes) too_large(path, max_bytes, "");
  }
  check_utf8(text, path);
  return text;
}

LineReader::LineReader(const std::string& path, std::size_t max_line_bytes,
                       std::uint64_t max_total_bytes)
    : path_(path), max_line_(max_line_bytes), max_total_(max_total_bytes) {
  std::uint64_t size = 0;
  fd_ = open_input(path, &pipe_, &size);
  if (!pipe_ && size > max_total_) {
    ::close(fd_);
    fd_ = -1;
    too_large(path, max_total_, " (" + std::to_string(size) + " bytes)");
  }
}

LineReader::~LineReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool LineReader::fill() {
  if (eof_) return false;
  if (pos_ > 0) {
    buf_.erase(0, pos_);
    pos_ = 0;
  }
  constexpr std::size_t kChunk = 64 * 1024;
  const std::size_t old = buf_.size();
  buf_.resize(old + kChunk);
  const std::size_t got = read_chunk(fd_, pipe_, buf_.data() + old, kChunk, path_);
  buf_.resize(old + got);
  if (got == 0) {
    eof_ = true;
    return false;
  }
  total_ += got;
  if (total_ > max_total_) too_large(path_, max_total_, "");
  long line = line_ + 1;
  check_text_bytes(std::string_view(buf_).substr(old), path_, &line);
  return true;
}

bool LineReader::next(std::string* line, bool* terminated) {
  for (;;) {
    const std::size_t nl = buf_.find('\n', pos_);
    if (nl != std::string::npos) {
      if (nl - pos_ > max_line_) break;
      line->assign(buf_, pos_, nl - pos_);
      pos_ = nl + 1;
      *terminated = true;
      ++line_;
      return true;
    }
    if (buf_.size() - pos_ > max_line_) break;
    if (!fill()) {
      if (pos_ >= buf_.size()) return false;
      line->assign(buf_, pos_, std::string::npos);
      pos_ = buf_.size();
      *terminated = false;
      ++line_;
      return true;
    }
  }
  throw InputError(located(path_, line_ + 1,
                           "a line longer than " + std::to_string(max_line_) +
                               " bytes: refused (docs/cli.md, \"Input limits\")"));
}

std::size_t invalid_utf8_at(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;  // no overlong forms
      if (c == 0xED) hi = 0x9F;  // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;  // at most U+10FFFF
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (p[i + 1] < lo || p[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (p[i + k] < 0x80 || p[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string_view::npos;
}

bool valid_utf8(std::string_view s) { return invalid_utf8_at(s) == std::string_view::npos; }

void require_utf8(std::string_view s, const std::string& what) {
  const std::size_t at = invalid_utf8_at(s);
  if (at == std::string_view::npos) return;
  std::string shown;
  for (char c : s.substr(0, 60)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      shown += c;
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      shown += b;
    }
  }
  std::ostringstream os;
  os << what << " = '" << shown << (s.size() > 60 ? "..." : "") << "': not valid UTF-8 (byte 0x"
     << std::hex << static_cast<int>(static_cast<unsigned char>(s[at])) << std::dec
     << " at offset " << at << "); expected UTF-8 text";
  throw InputError(os.str());
}

std::string_view trim(std::string_view s) {
  const char* blanks = " \t\r";
  const auto b = s.find_first_not_of(blanks);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(blanks);
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split(std::string_view s, char delim) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const auto pos = s.find(delim, start);
    if (pos == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, pos - start));
    start = pos + 1;
  }
}

bool parse_double(std::string_view s, double* out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_finite_double(std::string_view s, double* out) {
  double v = 0.0;
  if (!parse_double(s, &v) || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace rotorftc::text
