#include "rotorftc/io/output_dir.hpp"

#include <dirent.h>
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
#include <optional>
#include <string_view>
#include <utility>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/format.hpp"

namespace rotorftc::io {
namespace {

namespace fs = std::filesystem;

// Removal never goes deeper than this (rotorftc writes at most runs/<name>/figures/paper).
constexpr int kMaxDepth = 32;
constexpr std::string_view kMarkerMagic = "rotorftc staging directory: ";

// What a staging directory holds, as its marker says: a new directory being written (all of it
// rotorftc's), or an old run directory or figures folder being replaced (rotorftc's files, and
// the user's until they are moved into the new one).
enum class StageKind { kNew, kOldRun, kOldFigures };
constexpr std::pair<StageKind, std::string_view> kKindNames[] = {
    {StageKind::kNew, "new"},
    {StageKind::kOldRun, "old run"},
    {StageKind::kOldFigures, "old figures"}};

std::string_view kind_name(StageKind k) {
  for (const auto& [kind, name] : kKindNames)
    if (kind == k) return name;
  return "new";
}

class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }

 private:
  int fd_;
};

fs::path folder_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void warn(const std::string& path, const std::string& what) {
  std::fprintf(stderr, "rotorftc: warning: %s: %s\n", path.c_str(), what.c_str());
}

bool is_staging_name(const std::string& name) { return name.rfind(kStagingPrefix, 0) == 0; }

bool is_owned(const std::string& name) {
  if (name.rfind(text::kTempPrefix, 0) == 0 || name == kStagingMarker) return true;
  const auto& names = owned_output_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// A directory in the directory open at `dirfd`, never through a symbolic link.
int open_dir_at(int dirfd, const std::string& name) {
  return ::openat(dirfd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

// Names in the directory open at `fd` (without . and ..).
std::vector<std::string> entries_of(int fd) {
  std::vector<std::string> out;
  const int copy = ::openat(fd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);  // own offset
  if (copy < 0) return out;
  DIR* d = ::fdopendir(copy);
  if (d == nullptr) {
    ::close(copy);
    return out;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  ::closedir(d);
  return out;
}

// Removes `name` from the directory open at `dirfd`: a file or a link is unlinked (a link is
// never followed), a directory on file system `dev` is emptied the same way and removed. False
// when something is left.
bool remove_at(int dirfd, const std::string& name, dev_t dev, int depth) {
  if (::unlinkat(dirfd, name.c_str(), 0) == 0 || errno == ENOENT) return true;
  if ((errno != EISDIR && errno != EPERM) || depth > kMaxDepth) return false;
  const Fd sub(open_dir_at(dirfd, name));
  struct stat st {};
  if (!sub || ::fstat(sub.get(), &st) != 0 || st.st_dev != dev) return false;  // not a mount
  bool ok = true;
  for (const auto& e : entries_of(sub.get())) ok = remove_at(sub.get(), e, dev, depth + 1) && ok;
  return ok && (::unlinkat(dirfd, name.c_str(), AT_REMOVEDIR) == 0 || errno == ENOENT);
}

bool write_marker(int dirfd, StageKind kind) {
  ::unlinkat(dirfd, kStagingMarker, 0);
  const Fd f(
      ::openat(dirfd, kStagingMarker, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644));
  if (!f) return false;
  const std::string text = std::string(kMarkerMagic) + std::string(kind_name(kind)) + "\n";
  return ::write(f.get(), text.data(), text.size()) == static_cast<ssize_t>(text.size());
}

// The marker of the directory open at `dirfd`: a regular file (not a link) saying what it holds.
std::optional<StageKind> read_marker(int dirfd) {
  const Fd f(::openat(dirfd, kStagingMarker, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  struct stat st {};
  if (!f || ::fstat(f.get(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > 64)
    return std::nullopt;
  char buf[65];
  const ssize_t n = ::read(f.get(), buf, sizeof buf);
  if (n <= 0) return std::nullopt;
  const std::string_view text(buf, static_cast<std::size_t>(n));
  for (const auto& [kind, name] : kKindNames)
    if (text == std::string(kMarkerMagic) + std::string(name) + "\n") return kind;
  return std::nullopt;
}

bool clear_staging(int parent, const std::string& name, const std::string& path);

// Removes from a staging directory (open at `fd`, on file system `dev`) what rotorftc wrote
// there: everything of a new one; of an old run directory its owned names; of an old figures
// folder all but paper/. Staging directories inside follow their own markers. The names left.
std::vector<std::string> clear_contents(int fd, StageKind kind, dev_t dev,
                                        const std::string& path) {
  std::vector<std::string> left;
  for (const auto& name : entries_of(fd)) {
    if (name == kStagingMarker) continue;
    if (is_staging_name(name)) {
      if (!clear_staging(fd, name, path + "/" + name)) left.push_back(name);
      continue;
    }
    const bool ours = kind == StageKind::kNew ||
                      (kind == StageKind::kOldFigures ? name != "paper" : is_owned(name));
    if (!ours || !remove_at(fd, name, dev, 1)) left.push_back(name);
  }
  return left;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 8; ++i) s += (i ? ", " : "") + names[i];
  return names.size() > 8 ? s + ", ..." : s;
}

// Removes the staging directory `name` of the directory open at `parent` when rotorftc can prove
// it made it: a real directory (not a link), owned by this user, holding rotorftc's marker.
// Otherwise, or when something it did not write is left in it, it stays and a warning says why.
bool clear_staging(int parent, const std::string& name, const std::string& path) {
  struct stat st {};
  if (::fstatat(parent, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return errno == ENOENT;
  if (S_ISLNK(st.st_mode)) {
    warn(path,
         "is a symbolic link, not a staging directory of rotorftc: left alone (rotorftc "
         "never removes anything through a link)");
    return false;
  }
  const Fd fd(S_ISDIR(st.st_mode) ? open_dir_at(parent, name) : -1);
  if (!fd || ::fstat(fd.get(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    warn(path, "is not a directory rotorftc can open: left alone");
    return false;
  }
  if (st.st_uid != ::geteuid()) {
    warn(path, "belongs to another user: not rotorftc's, left alone");
    return false;
  }
  const std::optional<StageKind> kind = read_marker(fd.get());
  // Without the marker only an empty one goes (a kill between its mkdir and its marker): rmdir
  // removes nothing else, atomically.
  if (!kind && ::unlinkat(parent, name.c_str(), AT_REMOVEDIR) == 0) return true;
  if (!kind) {
    warn(path, std::string("has no rotorftc marker (") + kStagingMarker +
                   "): not made by rotorftc, left alone; remove it yourself if it is yours");
    return false;
  }
  const std::vector<std::string> left = clear_contents(fd.get(), *kind, st.st_dev, path);
  if (!left.empty()) {
    warn(path, "holds files rotorftc did not write or could not remove (" + joined(left) +
                   "): left in place; move them back by hand");
    return false;
  }
  ::unlinkat(fd.get(), kStagingMarker, 0);  // last: an interrupted clean-up stays provable
  if (::unlinkat(parent, name.c_str(), AT_REMOVEDIR) == 0 || errno == ENOENT) return true;
  warn(path, std::string("cannot be removed: ") + std::strerror(errno));
  return false;
}

// Staging directories of processes of this host that are gone (killed runs), in the directory
// open at `parent` (`path`).
void clear_stale_staging(int parent, const std::string& path) {
  const std::string prefix = std::string(kStagingPrefix) + text::host_name() + "-";
  for (const auto& name : entries_of(parent)) {
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // PID-N
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash > 9 ||
        rest.find_first_not_of("0123456789") != dash)
      continue;
    const long pid = std::stol(rest.substr(0, dash));
    if (pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      clear_staging(parent, name, (fs::path(path) / name).string());
  }
}

// The first directory at or below `name` (in the directory open at `dirfd`) that this process
// cannot change, or "". Links are not followed.
std::string first_unwritable(int dirfd, const std::string& name, const std::string& path, bool deep,
                             int depth) {
  struct stat st {};
  if (::fstatat(dirfd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISDIR(st.st_mode))
    return "";
  if (::faccessat(dirfd, name.c_str(), W_OK | X_OK, AT_EACCESS) != 0) return path;
  if (!deep || depth > kMaxDepth) return "";
  const Fd sub(open_dir_at(dirfd, name));
  if (!sub) return path;
  for (const auto& e : entries_of(sub.get())) {
    std::string bad = first_unwritable(sub.get(), e, path + "/" + e, true, depth + 1);
    if (!bad.empty()) return bad;
  }
  return "";
}

// --force over the existing `name`: rotorftc must be able to take its own files out of it and
// move the user's into the new one, or the old directory would stay behind, hidden. Checked
// before anything is written.
void check_replaceable(int parent, const std::string& name, const std::string& path,
                       StagedDir::Kind kind) {
  std::string bad = first_unwritable(parent, name, path, false, 0);
  const Fd dir(bad.empty() ? open_dir_at(parent, name) : -1);
  if (dir)
    for (const auto& e : entries_of(dir.get())) {
      const bool ours = kind == StagedDir::Kind::kFigures ? e != "paper" : is_owned(e);
      bad = first_unwritable(dir.get(), e, path + "/" + e, ours, 1);  // the user's: moved whole
      if (!bad.empty()) break;
    }
  if (!bad.empty())
    text::throw_io_error(bad,
                         "--force cannot replace " + path +
                             ": this directory cannot be changed, so the old one would be left "
                             "behind; nothing was written",
                         EACCES);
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

void check_output_path(const std::string& dir) {
  if (dir.empty()) throw text::InputError("--out: expected a directory, got an empty path");
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw text::InputError(
        text::located(dir, 0, std::string("cannot be examined: ") + std::strerror(errno)));
  }
  if (S_ISLNK(st.st_mode))
    throw text::InputError(
        text::located(dir, 0,
                      "is a symbolic link: rotorftc never writes through one; give the "
                      "directory it points to"));
  if (!S_ISDIR(st.st_mode))
    throw text::InputError(
        text::located(dir, 0, "exists and is not a directory: --out must be a directory"));
}

void check_output_dir(const std::string& dir, bool force) {
  check_output_path(dir);
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return;
  std::error_code ec;
  if (!fs::is_empty(dir, ec) && !force)
    throw text::InputError(
        text::located(dir, 0,
                      "output directory exists and is not empty; choose another "
                      "--out or pass --force to replace what rotorftc wrote there"));
}

void prepare_output_dir(const std::string& dir, bool force) {
  check_output_dir(dir, force);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) text::throw_io_error(dir, "cannot create the directory", ec.value());
}

bool remove_staging_dir(const std::string& path) {
  fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const Fd parent(::open(folder_of(p).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  return parent && clear_staging(parent.get(), p.filename().string(), p.string());
}

bool remove_tree_no_follow(const std::string& path) {
  fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const Fd parent(::open(folder_of(p).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  struct stat st {};
  if (!parent || ::fstat(parent.get(), &st) != 0) return false;
  return remove_at(parent.get(), p.filename().string(), st.st_dev, 0);
}

StagedDir::StagedDir(std::string dir, bool force, Kind kind) : force_(force), kind_(kind) {
  check_output_dir(dir, force);
  fs::path p = fs::absolute(fs::path(dir)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  dir_ = p.string();
  name_ = p.filename().string();
  const fs::path parent = folder_of(p);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) text::throw_io_error(parent.string(), "cannot create the directory", ec.value());
  parent_fd_ = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (parent_fd_ < 0) text::throw_io_error(parent.string(), "cannot open the directory", errno);
  try {
    clear_stale_staging(parent_fd_, parent.string());
    if (const Fd old(open_dir_at(parent_fd_, name_)); old) {
      clear_stale_staging(old.get(), dir_);  // a killed `plot` stages figures/ in here
      check_replaceable(parent_fd_, name_, dir_, kind_);
    }
    stage_name_ = kStagingPrefix + text::unique_suffix();
    stage_ = (parent / stage_name_).string();
    if (::mkdirat(parent_fd_, stage_name_.c_str(), 0755) != 0)
      text::throw_io_error(stage_, "cannot create the staging directory", errno);
    const Fd stage(open_dir_at(parent_fd_, stage_name_));
    if (!stage || !write_marker(stage.get(), StageKind::kNew)) {
      const int err = errno;
      ::unlinkat(stage.get(), kStagingMarker, 0);
      ::unlinkat(parent_fd_, stage_name_.c_str(), AT_REMOVEDIR);
      text::throw_io_error(stage_, "cannot create the staging directory", err);
    }
  } catch (...) {
    ::close(parent_fd_);
    throw;
  }
}

StagedDir::~StagedDir() {
  if (!committed_) clear_staging(parent_fd_, stage_name_, stage_);
  ::close(parent_fd_);
}

void StagedDir::commit() {
  if (committed_) return;
  text::fsync_dir(stage_);
  struct stat st {};
  const bool exists = ::fstatat(parent_fd_, name_.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
  if (exists && !S_ISDIR(st.st_mode))
    throw text::InputError(text::located(dir_, 0, "exists and is not a directory"));
  if (exists && !force_) {
    std::error_code ec;
    if (!fs::is_empty(dir_, ec))  // it filled up while this run flew
      throw text::InputError(
          text::located(dir_, 0, "was filled while rotorftc ran; nothing written (pass --force)"));
  }
  const std::string parent = folder_of(fs::path(dir_)).string();
  if (!exists) {
    if (::renameat(parent_fd_, stage_name_.c_str(), parent_fd_, name_.c_str()) != 0)
      text::throw_io_error(dir_, "cannot be put in place (rename)", errno);
    committed_ = true;
    if (const Fd now(open_dir_at(parent_fd_, name_)); now) ::unlinkat(now.get(), kStagingMarker, 0);
    text::fsync_dir(parent);
    return;
  }
  // The old directory is marked as one being replaced, then the two swap places in one step;
  // the old one is then at stage_.
  const Fd old(open_dir_at(parent_fd_, name_));
  if (!old || !write_marker(old.get(),
                            kind_ == Kind::kFigures ? StageKind::kOldFigures : StageKind::kOldRun))
    text::throw_io_error(dir_, "cannot be replaced (--force)", errno);
  if (::renameat2(parent_fd_, stage_name_.c_str(), parent_fd_, name_.c_str(), RENAME_EXCHANGE) !=
      0) {
    const int err = errno;
    if (err != EINVAL && err != ENOSYS) {
      ::unlinkat(old.get(), kStagingMarker, 0);
      text::throw_io_error(dir_, "cannot be put in place (rename)", err);
    }
    // File systems without the exchange: move the old one aside, then the new one in.
    const std::string aside = kStagingPrefix + text::unique_suffix();
    if (::renameat(parent_fd_, name_.c_str(), parent_fd_, aside.c_str()) != 0) {
      const int e = errno;
      ::unlinkat(old.get(), kStagingMarker, 0);
      text::throw_io_error(dir_, "cannot be moved aside (rename)", e);
    }
    if (::renameat(parent_fd_, stage_name_.c_str(), parent_fd_, name_.c_str()) != 0) {
      const int e = errno;
      ::renameat(parent_fd_, aside.c_str(), parent_fd_, name_.c_str());
      ::unlinkat(old.get(), kStagingMarker, 0);
      text::throw_io_error(dir_, "cannot be put in place (rename)", e);
    }
    stage_name_ = aside;
    stage_ = (fs::path(parent) / aside).string();
  }
  committed_ = true;
  replace_old(old.get());
  text::fsync_dir(parent);
}

// After the exchange: the old directory's own files (not rotorftc's) move into the new one; the
// rest goes, and with it the old directory.
void StagedDir::replace_old(int old_fd) {
  const Fd now(open_dir_at(parent_fd_, name_));
  if (!now) return;
  ::unlinkat(now.get(), kStagingMarker, 0);
  for (const auto& name : entries_of(old_fd)) {
    // A killed `plot`'s stage was cleared when this run started; one rotorftc cannot prove it
    // made is the user's and moves too.
    const bool ours = kind_ == Kind::kFigures ? name != "paper" : is_owned(name);
    if (!ours)  // never over a file of the new run
      ::renameat2(old_fd, name.c_str(), now.get(), name.c_str(), RENAME_NOREPLACE);
  }
  clear_staging(parent_fd_, stage_name_, stage_);
}

// ---- sizes -----------------------------------------------------------------------------------

double estimated_log_bytes(double duration_s, double rate_hz, std::size_t columns, double dt_s) {
  if (!(rate_hz > 0) || !(duration_s > 0)) return 0.0;
  // A row is written at most once per physics step.
  const double rate = dt_s > 0 ? std::min(rate_hz, 1.0 / dt_s) : rate_hz;
  const double rows = std::floor(duration_s * rate) + 1.0;
  return rows * (static_cast<double>(columns) * 18.0 + 1.0);
}

void check_log_size(double bytes, bool allow, const std::string& what) {
  if (allow || !(bytes > kMaxLogBytes)) return;
  throw text::InputError(what + ": the log would be about " + text::fixed_text(bytes / 1e9, 1) +
                         " GB, more than the limit of 2 GB; lower log.rate_hz or the duration, or "
                         "pass --allow-large-log");
}

}  // namespace rotorftc::io
