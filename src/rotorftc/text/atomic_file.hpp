#pragma once
// Files written whole or not at all, and IoError (exit code 4) for a failure to write. Every
// write(2), fsync(2) and close(2) is checked; the bytes go to a hidden temporary beside the final
// name and are renamed into place, so a failed write (a full disk) leaves what was there before.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rotorftc::text {

/// A file or directory that could not be written (disk full, permissions, ...): exit code 4.
/// The message is "PATH: what failed: OS error".
/// Prefix of AtomicFile's temporaries (.rotorftc-tmp-HOST-PID-N): rotorftc's own, --force removes
/// any left by a killed run.
inline constexpr const char* kTempPrefix = ".rotorftc-tmp-";

/// HOST-PID-N, unique among the threads and processes of all hosts sharing a folder.
std::string unique_suffix();
/// This host's name with anything but letters, digits and dots replaced by '_'.
std::string host_name();
/// fsync(2) of a directory (after a rename into it); best effort.
void fsync_dir(const std::string& dir);

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitIoError = 4;

/// Throws IoError "path: what: strerror(err)".
[[noreturn]] void throw_io_error(const std::string& path, const std::string& what, int err);

/// A file written whole or not at all. The bytes go to a hidden temporary in the same folder
/// (created with O_EXCL | O_NOFOLLOW); commit() flushes, fsyncs and closes it and renames it over
/// `path` (a symlink there is replaced, never written through). Destroyed without commit(), the
/// temporary is removed and `path` is untouched. write() never throws (the CSV log calls it
/// inside the step loop): the first error is kept, later writes are skipped, and commit() throws
/// it as an IoError.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws IoError if the temporary cannot be created
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool write(const char* data, std::size_t n) noexcept;
  bool write(std::string_view s) noexcept { return write(s.data(), s.size()); }
  bool ok() const { return error_ == 0; }
  void commit();
  const std::string& path() const { return path_; }

 private:
  bool drain() noexcept;
  std::string path_, tmp_;
  int fd_ = -1;
  int error_ = 0;
  std::string what_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
  bool committed_ = false;
};

/// create_directories(folder), throwing IoError naming it and the OS error.
void create_output_folder(const std::filesystem::path& folder);

/// Writes `text` to `path` through an AtomicFile.
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace rotorftc::text
