#pragma once
// Output files and directories that are whole or absent (docs/cli.md, "Output guarantees"):
// - every file is written to a hidden temporary beside its final name, every write(2), fsync(2)
//   and close(2) checked, then renamed into place: a failed write leaves what was there before;
// - a run directory is written into a hidden staging directory beside it and put in place by
//   one rename (an atomic exchange when it already exists): a killed or failed run leaves the
//   old directory as it was, never a mixture of two runs;
// - nothing is ever opened through a symbolic link (O_NOFOLLOW; --out itself must not be one).
// A failure to write is an IoError (exit code 4), naming the file and the OS error.
#include <cstddef>
#include <string>
#include <vector>

#include "rotorftc/text/atomic_file.hpp"  // IoError, AtomicFile, write_text_file_atomic

namespace rotorftc::io {

/// The names rotorftc writes into a run directory (run, replay, paper, kept campaign logs):
/// --force replaces these and keeps everything else.
const std::vector<std::string>& owned_output_names();

/// Checks that `dir` can be an output directory: throws InputError (exit 2) if it is empty, a
/// symbolic link, or exists and is not a directory. Creates nothing. Every command's --out
/// goes through it, so that they all answer a regular file with exit 2.
void check_output_path(const std::string& dir);

/// check_output_path(dir), and InputError (exit 2) if it is not empty and `force` is false.
void check_output_dir(const std::string& dir, bool force);

/// Creates `dir` (and parents) after check_output_dir. For directories written in place (a
/// campaign's, which --resume continues).
void prepare_output_dir(const std::string& dir, bool force);

/// A run directory written whole: check_output_dir(dir, force), then a hidden staging directory
/// `.rotorftc-staging-HOST-PID-N` beside `dir` to write into (path()), holding rotorftc's marker
/// file (kStagingMarker). commit() puts it in place: a rename when `dir` does not exist, else an
/// atomic exchange (renameat2 RENAME_EXCHANGE), after which the files of the old directory that
/// rotorftc did not write are moved into the new one and the rest is removed. With --force over
/// an existing directory, everything rotorftc would have to change in it is checked to be
/// writable before anything is written (IoError otherwise), so that the old directory is never
/// left behind. Destroyed without commit(), the staging directory is removed. Stale staging
/// directories of dead processes on this host, beside `dir` and inside it, are cleared by the
/// next run, but only when rotorftc can prove it made them: a real directory (never a symbolic
/// link), owned by this user, with the marker; anything else is left alone with a warning on
/// stderr. Nothing is ever removed through a link (openat/unlinkat with O_NOFOLLOW relative to
/// a directory descriptor, on the same file system only).
class StagedDir {
 public:
  /// kRun: a run directory (rotorftc owns owned_output_names()); kFigures: a figures folder
  /// (rotorftc owns everything in it but paper/, the other style's folder).
  enum class Kind { kRun, kFigures };
  StagedDir(std::string dir, bool force, Kind kind = Kind::kRun);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  const std::string& path() const { return stage_; }
  const std::string& final_path() const { return dir_; }
  void commit();

 private:
  void replace_old(int old_fd);
  std::string dir_, stage_;
  std::string name_, stage_name_;  // names in the parent folder
  int parent_fd_ = -1;
  bool force_;
  Kind kind_;
  bool committed_ = false;
};

/// The marker file rotorftc writes into each staging directory it creates (and into an old
/// directory it is about to replace): its first line says what the directory holds.
inline constexpr const char* kStagingMarker = ".rotorftc-staging";
/// Prefix of staging directories: `.rotorftc-staging-HOST-PID-N`.
inline constexpr const char* kStagingPrefix = ".rotorftc-staging-";

/// Removes the staging directory `path` if rotorftc made it (a directory, not a link, owned by
/// this user, with kStagingMarker), never following a link. Otherwise it is left alone and a
/// warning is printed. True when it is gone.
bool remove_staging_dir(const std::string& path);

/// Removes `path` (a file, a link or a whole directory tree) without ever following a symbolic
/// link: a link is unlinked itself, directories are opened with O_NOFOLLOW relative to their
/// parent's descriptor, and nothing on another file system is touched. False when something
/// stays. For what rotorftc made itself (fs::remove_all follows no link either, but walks by
/// path names another process can swap).
bool remove_tree_no_follow(const std::string& path);

/// Estimated size in bytes of a CSV log of `columns` columns at `rate_hz` over `duration_s` with
/// a physics step of `dt_s` (rows at t = 0 and every period, at most one per physics step: the
/// rate is min(rate_hz, 1 / dt_s); 18 bytes per number, the shortest form of a typical value).
double estimated_log_bytes(double duration_s, double rate_hz, std::size_t columns, double dt_s);
/// The largest log a run writes without --allow-large-log (2 GB).
inline constexpr double kMaxLogBytes = 2e9;
/// Throws InputError (exit 2) naming `what`, the estimate and the flag when bytes > kMaxLogBytes
/// and not `allow`.
void check_log_size(double bytes, bool allow, const std::string& what);

}  // namespace rotorftc::io
