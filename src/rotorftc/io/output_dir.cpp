#include "rotorftc/io/output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/format.hpp"

namespace rotorftc::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStagingPrefix = ".rotorftc-staging-";
fs::path folder_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

bool is_owned(const std::string& name) {
  if (name.rfind(kTempPrefix, 0) == 0) return true;
  const auto& names = owned_output_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Removes what rotorftc wrote in `dir` (only that), and `dir` if it is then empty.
void remove_owned(const fs::path& dir) noexcept {
  std::error_code ec;
  std::vector<fs::path> owned;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (is_owned(it->path().filename().string())) owned.push_back(it->path());
  for (const auto& p : owned) {
    std::error_code ignored;
    fs::remove_all(p, ignored);
  }
  ::rmdir(dir.c_str());
}

// Staging directories of processes of this host that are gone (killed runs).
void clear_stale_staging(const fs::path& parent) noexcept {
  const std::string prefix = std::string(kStagingPrefix) + host_name() + "-";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // PID-N
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash > 9 ||
        rest.find_first_not_of("0123456789") != dash)
      continue;
    const long pid = std::stol(rest.substr(0, dash));
    if (pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) stale.push_back(it->path());
  }
  for (const auto& s : stale) remove_owned(s);
}

}  // namespace

// ---- directories -----------------------------------------------------------------------------

const std::vector<std::string>& owned_output_names() {
  static const std::vector<std::string> names = {
      "scenario.yaml", "vehicle.yaml", "log.csv",    "events.csv", "metrics.json",
      "summary.json",  "figures",      "view.html",  "runs",       "comparison",
      "summary.md",    "summary.csv"};
  return names;
}

void check_output_dir(const std::string& dir, bool force) {
  if (dir.empty()) throw InputError("--out: expected a directory, got an empty path");
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw InputError(located(dir, 0, std::string("cannot be examined: ") + std::strerror(errno)));
  }
  if (S_ISLNK(st.st_mode))
    throw InputError(located(dir, 0,
                             "is a symbolic link: rotorftc never writes through one; give the "
                             "directory it points to"));
  if (!S_ISDIR(st.st_mode)) throw InputError(located(dir, 0, "exists and is not a directory"));
  std::error_code ec;
  if (!fs::is_empty(dir, ec) && !force)
    throw InputError(located(dir, 0,
                             "output directory exists and is not empty; choose another "
                             "--out or pass --force to replace what rotorftc wrote there"));
}

void prepare_output_dir(const std::string& dir, bool force) {
  check_output_dir(dir, force);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_io_error(dir, "cannot create the directory", ec.value());
}

StagedDir::StagedDir(std::string dir, bool force, Kind kind) : force_(force), kind_(kind) {
  check_output_dir(dir, force);
  fs::path p = fs::absolute(fs::path(dir)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  dir_ = p.string();
  const fs::path parent = folder_of(p);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw_io_error(parent.string(), "cannot create the directory", ec.value());
  clear_stale_staging(parent);
  stage_ = (parent / (kStagingPrefix + unique_suffix())).string();
  if (::mkdir(stage_.c_str(), 0755) != 0)
    throw_io_error(stage_, "cannot create the staging directory", errno);
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
}

void StagedDir::commit() {
  if (committed_) return;
  fsync_dir(stage_);
  struct stat st {};
  const bool exists = ::lstat(dir_.c_str(), &st) == 0;
  if (exists && !S_ISDIR(st.st_mode))
    throw InputError(located(dir_, 0, "exists and is not a directory"));
  if (exists && !force_) {
    std::error_code ec;
    if (!fs::is_empty(dir_, ec))  // it filled up while this run flew
      throw InputError(located(dir_, 0,
                               "was filled while rotorftc ran; nothing written (pass --force)"));
  }
  const fs::path parent = folder_of(fs::path(dir_));
  if (!exists) {
    if (::rename(stage_.c_str(), dir_.c_str()) != 0)
      throw_io_error(dir_, "cannot be put in place (rename)", errno);
    committed_ = true;
    fsync_dir(parent.string());
    return;
  }
  // The old directory and the new swap places in one step; the old one is then at stage_.
  if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS)
      throw_io_error(dir_, "cannot be put in place (rename)", errno);
    // File systems without the exchange: move the old one aside, then the new one in.
    const std::string aside = (parent / (kStagingPrefix + unique_suffix())).string();
    if (::rename(dir_.c_str(), aside.c_str()) != 0)
      throw_io_error(dir_, "cannot be moved aside (rename)", errno);
    if (::rename(stage_.c_str(), dir_.c_str()) != 0) {
      const int err = errno;
      ::rename(aside.c_str(), dir_.c_str());
      throw_io_error(dir_, "cannot be put in place (rename)", err);
    }
    stage_ = aside;
  }
  committed_ = true;
  // The old directory's own files (not rotorftc's) move into the new one; the rest goes.
  std::error_code ec;
  std::vector<std::string> keep;
  for (fs::directory_iterator it(stage_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (kind_ == Kind::kFigures ? name == "paper" : !is_owned(name)) keep.push_back(name);
  }
  for (const auto& name : keep)  // never over a file of the new run
    ::renameat2(AT_FDCWD, (fs::path(stage_) / name).c_str(), AT_FDCWD,
                (fs::path(dir_) / name).c_str(), RENAME_NOREPLACE);
  if (kind_ == Kind::kFigures) {
    fs::remove_all(stage_, ec);
  } else {
    remove_owned(stage_);
  }
  fsync_dir(parent.string());
}

// ---- sizes -----------------------------------------------------------------------------------

double estimated_log_bytes(double duration_s, double rate_hz, std::size_t columns) {
  if (!(rate_hz > 0) || !(duration_s > 0)) return 0.0;
  const double rows = std::floor(duration_s * rate_hz) + 1.0;
  return rows * (static_cast<double>(columns) * 18.0 + 1.0);
}

void check_log_size(double bytes, bool allow, const std::string& what) {
  if (allow || !(bytes > kMaxLogBytes)) return;
  throw InputError(what + ": the log would be about " + fixed_text(bytes / 1e9, 1) +
                   " GB, more than the limit of 2 GB; lower log.rate_hz or the duration, or "
                   "pass --allow-large-log");
}

}  // namespace rotorftc::io
