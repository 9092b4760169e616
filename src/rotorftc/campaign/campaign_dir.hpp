#pragma once
// A campaign's output directory: campaign.yaml (the resolved campaign, its id and shard),
// runs.csv, summary.md, figures/, runs/<index>/ (kept logs).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rotorftc/campaign/campaign.hpp"

namespace rotorftc::campaign {

inline constexpr const char* kCampaignFile = "campaign.yaml";
inline constexpr const char* kRunsFile = "runs.csv";
inline constexpr const char* kSummaryFile = "summary.md";
inline constexpr const char* kFiguresDir = "figures";
inline constexpr const char* kRunDirs = "runs";
inline constexpr const char* kLockFile = ".rotorftc.lock";

/// Runs index, index + count, index + 2 count, ... (0 <= index < count).
struct Shard {
  std::int64_t index = 0;
  std::int64_t count = 1;
  bool contains(std::int64_t run) const { return run % count == index; }
  /// Runs of this shard among `runs`.
  std::int64_t size(std::int64_t runs) const {
    return runs > index ? (runs - index + count - 1) / count : 0;
  }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};
/// Parses "K/N". Throws text::InputError "--shard TEXT: expected K/N with 0 <= K < N".
Shard parse_shard(const std::string& text);

/// What campaign.yaml says (enough to summarise and merge without the campaign file).
struct DirInfo {
  std::string id;
  std::string source;  // the campaign file it was run from
  Shard shard;
  std::string name;
  std::string base;               // base scenario (absolute)
  std::vector<std::string> sets;  // base overrides
  std::int64_t runs = 0;          // runs of the whole campaign
  /// The run layout read back from the identity (seed, seeds, grid, samples, distributions,
  /// rotor_columns; no base scenario): run_spec(layout, i) and runs_header(layout) are what the
  /// campaign that wrote the directory gives. layout.runs() == runs.
  CampaignSpec layout;
};

/// Text of campaign.yaml for this campaign and shard.
std::string campaign_file_text(const CampaignSpec& c, const Shard& shard);
/// Reads DIR/campaign.yaml. Throws text::InputError naming the file when missing or malformed, or
/// when its id is not the hash of what follows its shard line (the file was edited), or its
/// runs disagree with its grid, samples and seeds.
DirInfo read_dir_info(const std::filesystem::path& dir);

/// An advisory lock (flock(2)) on DIR/.rotorftc.lock for the life of the object. kExclusive (a
/// campaign, a resume, merge's --out) writes the holder into the file: pid, host, start time
/// and command line. A directory already locked is refused at once: text::InputError (exit 2)
/// naming the holder. kShared (merge's inputs) conflicts only with an exclusive holder; an input
/// directory that cannot hold a lock file (read-only) is read unlocked.
class DirLock {
 public:
  enum class Mode { kExclusive, kShared };
  DirLock(const std::filesystem::path& dir, Mode mode);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

/// Whether DIR holds nothing but its lock file and rotorftc's temporaries (regular files named
/// text::kTempPrefix*, left by a killed process).
bool empty_but_lock(const std::filesystem::path& dir);

/// Removes rotorftc's temporaries (regular files named text::kTempPrefix*, never through a link)
/// from DIR, DIR/figures and DIR/figures/paper: what a killed campaign, merge or summary left.
/// Call only while holding DIR's exclusive lock (every writer there holds it, so none is live).
void remove_stale_temporaries(const std::filesystem::path& dir);

/// Folder of a kept run log: DIR/runs/<index, zero-padded to the digits of runs - 1>.
std::filesystem::path run_dir(const std::filesystem::path& dir, std::int64_t index,
                              std::int64_t runs);

}  // namespace rotorftc::campaign
