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

/// Checks `dir` for output: throws InputError (exit 2) if it is a symbolic link, exists and is not
/// a directory, or is not empty and `force` is false. Creates nothing.
void check_output_dir(const std::string& dir, bool force);

/// Creates `dir` (and parents) after check_output_dir. For directories written in place (a
/// campaign's, which --resume continues).
void prepare_output_dir(const std::string& dir, bool force);

/// A run directory written whole: check_output_dir(dir, force), then a hidden staging directory
/// `.rotorftc-staging-HOST-PID-N` beside `dir` to write into (path()). commit() puts it in place:
/// a rename when `dir` does not exist, else an atomic exchange (renameat2 RENAME_EXCHANGE), after
/// which the files of the old directory that rotorftc did not write are moved into the new one
/// and the rest is removed. Destroyed without commit(), the staging directory is removed. Stale
/// staging directories of dead processes on this host are cleared by the next run beside them.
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
  std::string dir_, stage_;
  bool force_;
  Kind kind_;
  bool committed_ = false;
};

/// Estimated size in bytes of a CSV log of `columns` columns at `rate_hz` over `duration_s`
/// (rows at t = 0 and every period; 18 bytes per number, the shortest form of a typical value).
double estimated_log_bytes(double duration_s, double rate_hz, std::size_t columns);
/// The largest log a run writes without --allow-large-log (2 GB).
inline constexpr double kMaxLogBytes = 2e9;
/// Throws InputError (exit 2) naming `what`, the estimate and the flag when bytes > kMaxLogBytes
/// and not `allow`.
void check_log_size(double bytes, bool allow, const std::string& what);

}  // namespace rotorftc::io
