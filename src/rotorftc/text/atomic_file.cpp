#include "rotorftc/text/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "rotorftc/text/error.hpp"

namespace rotorftc::text {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBufferBytes = 1 << 16;
std::atomic<unsigned> g_counter{0};

fs::path folder_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string h(buf);
  for (char& c : h)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.') c = '_';
  return h.empty() ? "host" : h;
}

std::string unique_suffix() {
  return host_name() + "-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++);
}

void fsync_dir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);  // best effort: some file systems refuse fsync on a directory
  ::close(fd);
}

void throw_io_error(const std::string& path, const std::string& what, int err) {
  throw IoError(located(path, 0, what + ": " + std::strerror(err)));
}

// ---- AtomicFile ------------------------------------------------------------------------------

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const fs::path p(path_);
  tmp_ = (folder_of(p) / (kTempPrefix + unique_suffix())).string();
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_io_error(path_, "cannot be created (temporary " + tmp_ + ")", errno);
  buf_.resize(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

bool AtomicFile::drain() noexcept {
  std::size_t off = 0;
  while (off < used_) {
    const ssize_t n = ::write(fd_, buf_.data() + off, used_ - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = n < 0 ? errno : ENOSPC;
      what_ = "write failed";
      used_ = 0;
      return false;
    }
    off += static_cast<std::size_t>(n);
  }
  used_ = 0;
  return true;
}

bool AtomicFile::write(const char* data, std::size_t n) noexcept {
  if (error_ != 0 || fd_ < 0) return false;
  while (n > 0) {
    if (used_ == buf_.size() && !drain()) return false;
    const std::size_t k = std::min(n, buf_.size() - used_);
    std::memcpy(buf_.data() + used_, data, k);
    used_ += k;
    data += k;
    n -= k;
  }
  return true;
}

void AtomicFile::commit() {
  if (committed_) return;
  if (error_ == 0) drain();
  if (error_ == 0 && ::fsync(fd_) != 0 && errno != EINVAL) {
    error_ = errno;
    what_ = "fsync failed";
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && error_ == 0) {
    error_ = errno;
    what_ = "close failed";
  }
  if (error_ != 0) throw_io_error(path_, what_ + " (what was there before is kept)", error_);
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw_io_error(path_, "cannot be put in place (rename)", errno);
  committed_ = true;
  fsync_dir(folder_of(fs::path(path_)).string());
}

void create_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw_io_error(folder.string(), "cannot create the folder", ec.value());
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

}  // namespace rotorftc::text
