#include "rotorftc/campaign/executor.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "rotorftc/campaign/parallel.hpp"
#include "rotorftc/campaign/progress.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/campaign/summary.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/scenario/run_dir.hpp"
#include "rotorftc/text/csv.hpp"
#include "rotorftc/text/error.hpp"

namespace rotorftc::campaign {
namespace {

namespace fs = std::filesystem;

constexpr double kDefaultLogRateHz = 100.0;  // kept logs when the base scenario logs nothing

// runs.csv opened for appending: one write(2) per row, so rows never interleave and a killed
// campaign leaves at most one row cut short (dropped on resume).
class RowWriter {
 public:
  explicit RowWriter(const fs::path& path) : path_(path.string()) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) text::throw_io_error(path_, "cannot be opened for appending", errno);
  }
  ~RowWriter() {
    if (fd_ >= 0) ::close(fd_);
  }
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;
  void write(const std::string& row) {
    std::size_t off = 0;
    while (off < row.size()) {
      const ssize_t n = ::write(fd_, row.data() + off, row.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) text::throw_io_error(path_, "write failed", n < 0 ? errno : ENOSPC);
      off += static_cast<std::size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// --force over an old campaign: its outputs move into a hidden folder (campaign.yaml first, so
// that an interrupted --force never leaves a directory that resumes into a mixture), which is
// then removed.
void remove_outputs(const fs::path& dir) {
  const fs::path trash = dir / (".rotorftc-staging-" + text::unique_suffix());
  std::error_code ec;
  fs::create_directory(trash, ec);
  if (ec) text::throw_io_error(trash.string(), "cannot create a folder", ec.value());
  // The marker proves rotorftc made it: a kill before the removal leaves a folder that the next
  // run beside it clears (io::remove_staging_dir), never one it must leave alone.
  text::write_text_file_atomic((trash / io::kStagingMarker).string(),
                               "campaign outputs moved aside by --force\n");
  for (const char* name : {kCampaignFile, kRunsFile, kSummaryFile, kFiguresDir, kRunDirs}) {
    fs::rename(dir / name, trash / name, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      text::throw_io_error((dir / name).string(), "cannot be removed", ec.value());
  }
  io::remove_tree_no_follow(trash.string());  // never through a link, even one swapped in
}

// Flies one run into a kept run directory: scenario.yaml, log.csv, metrics.json.
// The directory is staged (io::StagedDir) and put in place whole.
scenario::Metrics fly_with_log(const CampaignSpec& c, scenario::Scenario s, const RunSpec& r,
                               const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir.parent_path(), ec);
  if (ec) text::throw_io_error(dir.parent_path().string(), "cannot create the folder", ec.value());
  s.name = c.name + "_" + std::to_string(r.index);
  if (!(s.log_rate_hz > 0))
    s.log_rate_hz = c.base.log_rate_hz > 0 ? c.base.log_rate_hz : kDefaultLogRateHz;
  io::StagedDir staged(dir.string(), true);  // a run re-flown on --resume replaces its old one
  const scenario::Metrics m = scenario::fly_into_dir(s, staged.path()).metrics;
  staged.commit();
  return m;
}

bool success(const scenario::Metrics& m) { return m.status == "completed" && m.recovered; }

}  // namespace

KeepLogs parse_keep_logs(const std::string& text) {
  if (text == "none") return KeepLogs::kNone;
  if (text == "failures") return KeepLogs::kFailures;
  if (text == "all") return KeepLogs::kAll;
  throw text::InputError("--keep-logs " + text + ": expected none, failures or all");
}

std::string shell_quote(const std::string& w) {
  if (!w.empty() &&
      w.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.,/=:+@%") ==
          std::string::npos)
    return w;
  std::string q = "'";
  for (const char ch : w) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string rerun_command(const std::string& base, const std::vector<std::string>& sets,
                          const std::string& out) {
  std::string cmd = "rotorftc run " + shell_quote(base);
  for (const auto& s : sets) cmd += " --set " + shell_quote(s);
  return cmd + " --out " + shell_quote(out);
}

namespace {

// Checks the output directory before anything is written: a resume must find this campaign's
// own campaign.yaml, shard and runs.csv header; a fresh start needs an empty (or --force)
// directory. Returns whether the campaign resumes.
bool prepare_campaign_dir(const fs::path& dir, const std::string& id,
                          const std::vector<std::string>& header, const CampaignOptions& o) {
  std::error_code ec;
  const bool has_campaign = fs::is_regular_file(dir / kCampaignFile, ec);
  if (fs::is_symlink(dir, ec))
    throw text::InputError(
        text::located(o.out_dir, 0,
                      "is a symbolic link: rotorftc never writes through one; give "
                      "the directory it points to"));
  bool resuming = false;
  if (o.resume && has_campaign) {
    const DirInfo info = read_dir_info(dir);
    if (info.id != id)
      throw text::InputError(
          text::located((dir / kCampaignFile).string(), 0,
                        "written by another campaign (or the campaign or its base scenario changed "
                        "since; id " +
                            info.id + ", now " + id + "): nothing to resume"));
    if (info.shard.index != o.shard.index || info.shard.count != o.shard.count)
      throw text::InputError(
          text::located((dir / kCampaignFile).string(), 0,
                        "holds shard " + info.shard.text() + ", not --shard " + o.shard.text()));
    const auto h = read_header(dir / kRunsFile);
    if (!h.empty() && h != header)
      throw text::InputError(text::located((dir / kRunsFile).string(), 1,
                                           "the header differs from this campaign's columns"));
    resuming = true;
  } else if (o.resume && fs::exists(dir, ec) && !empty_but_lock(dir)) {
    throw text::InputError(text::located(
        o.out_dir, 0, "--resume: no campaign.yaml here, and the directory is not empty"));
  } else if (!o.resume) {
    if (!o.force && fs::exists(dir, ec) && !empty_but_lock(dir))
      throw text::InputError(
          text::located(o.out_dir, 0,
                        "output directory exists and is not empty; choose another "
                        "--out or pass --force to replace what rotorftc wrote "
                        "there"));
    if (has_campaign || o.force) remove_outputs(dir);  // --force: start over
  }
  return resuming;
}

// runs.csv and campaign.yaml: on a resume the finished runs of this shard are kept (rows cut
// short are dropped and counted) and marked done; otherwise both files start afresh.
std::vector<bool> start_runs_file(const fs::path& dir, const CampaignSpec& c,
                                  const std::vector<std::string>& header, bool resuming,
                                  const CampaignOptions& o, CampaignResult* result) {
  const std::int64_t runs = c.runs();
  std::vector<bool> done(static_cast<std::size_t>(runs), false);
  const fs::path runs_csv = dir / kRunsFile;
  if (resuming && fs::exists(runs_csv)) {
    // Rewritten by rename under the directory's lock: no other process appends meanwhile.
    text::AtomicFile out(runs_csv.string());
    out.write(text::join_csv(header));
    std::size_t dropped = 0;
    scan_runs_file(
        runs_csv, c, &done, &dropped, nullptr,
        [&](std::int64_t index, const std::string& line) {
          if (!o.shard.contains(index)) return;
          out.write(line);
          ++result->resumed;
        },
        &result->first_dropped);
    result->dropped = static_cast<std::int64_t>(dropped);
    out.commit();
  } else {
    text::write_text_file_atomic((dir / kCampaignFile).string(), campaign_file_text(c, o.shard));
    text::write_text_file_atomic(runs_csv.string(), text::join_csv(header));
  }
  if (resuming)
    text::write_text_file_atomic((dir / kCampaignFile).string(), campaign_file_text(c, o.shard));
  return done;
}

// One run's row of runs.csv (an error row if the run throws), keeping its log as asked.
std::string fly_run(const CampaignSpec& c, const RunSpec& r, const fs::path& dir,
                    const CampaignOptions& o, bool* is_error) {
  try {
    scenario::Scenario s = make_scenario(c, r);
    scenario::Metrics m;
    const std::int64_t runs = c.runs();
    if (o.keep_logs == KeepLogs::kAll) {
      m = fly_with_log(c, s, r, run_dir(dir, r.index, runs));
    } else {
      s.log_rate_hz = 0.0;  // metrics only
      m = scenario::run_scenario(s).metrics;
      if (o.keep_logs == KeepLogs::kFailures && !success(m))
        fly_with_log(c, s, r, run_dir(dir, r.index, runs));
    }
    *is_error = false;
    return format_row(r, s, m, c.rotor_columns);
  } catch (const std::exception& e) {
    *is_error = true;
    return error_row(r, c.varied_keys().size(), c.rotor_columns, e.what());
  }
}

// Flies the rest of the shard into runs.csv. This shard's runs are index = shard.index + j *
// shard.count; a run that throws becomes an error row; anything else (a failed write) stops the
// campaign and is rethrown. Sets result->flown, errors and fly_s.
void fly_shard(const CampaignSpec& c, const CampaignOptions& o, const fs::path& dir,
               const std::vector<bool>& done, CampaignResult* result) {
  const std::int64_t runs = c.runs();
  RowWriter writer(dir / kRunsFile);
  const auto t_fly = std::chrono::steady_clock::now();
  Progress progress(result->shard_runs, result->resumed, o.progress);
  const std::int64_t slots =
      runs > o.shard.index ? (runs - o.shard.index + o.shard.count - 1) / o.shard.count : 0;
  struct Row {
    bool flown = false;  // false: finished before (resume), or cancelled
    bool is_error = false;
    std::string text;
  };
  fly_batch(
      static_cast<std::size_t>(slots), o.jobs,
      [&](std::size_t j) {
        Row row;
        const std::int64_t index = o.shard.index + static_cast<std::int64_t>(j) * o.shard.count;
        if (index >= runs || done[static_cast<std::size_t>(index)]) return row;
        if (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed)) return row;
        row.text = fly_run(c, run_spec(c, index), dir, o, &row.is_error);
        row.flown = true;
        return row;
      },
      [&](std::size_t, Row row) {
        if (!row.flown) return;
        writer.write(row.text);
        ++result->flown;
        result->errors += row.is_error;
        progress.tick();
      });
  progress.finish();
  result->fly_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_fly).count();
}

}  // namespace

void check_kept_log_size(const CampaignSpec& c, KeepLogs keep_logs, bool allow) {
  if (keep_logs == KeepLogs::kNone) return;
  scenario::Scenario logged = c.base;
  if (!(logged.log_rate_hz > 0)) logged.log_rate_hz = 100.0;
  scenario::check_run_log_size(logged, allow,
                               keep_logs == KeepLogs::kAll ? static_cast<double>(c.runs()) : 1.0);
}

CampaignResult run_campaign(const CampaignSpec& c, const CampaignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir(o.out_dir);
  const std::int64_t runs = c.runs();
  const std::vector<std::string> header = runs_header(c);
  CampaignResult result;
  result.shard_runs = o.shard.size(runs);
  // Nothing is created in a directory that is not ours: a non-empty one without campaign.yaml
  // is refused before the lock file is made.
  std::error_code ec;
  if (!o.force && fs::exists(dir, ec) && !fs::is_regular_file(dir / kCampaignFile, ec) &&
      !empty_but_lock(dir) && !fs::is_symlink(dir, ec))
    throw text::InputError(text::located(
        o.out_dir, 0,
        std::string(o.resume ? "--resume: no campaign.yaml here, and the directory is not empty"
                             : "output directory exists and is not empty; choose another --out "
                               "or pass --force to replace what rotorftc wrote there")));
  if (fs::is_symlink(dir, ec))
    throw text::InputError(
        text::located(o.out_dir, 0,
                      "is a symbolic link: rotorftc never writes through one; give "
                      "the directory it points to"));
  fs::create_directories(dir, ec);
  if (ec) text::throw_io_error(o.out_dir, "cannot create the directory", ec.value());
  const DirLock dir_lock(dir, DirLock::Mode::kExclusive);  // held to the end: one per dir
  remove_stale_temporaries(dir);  // of a killed campaign: only we write here now
  const bool resuming = prepare_campaign_dir(dir, campaign_id(identity_yaml(c)), header, o);
  const std::vector<bool> done = start_runs_file(dir, c, header, resuming, o, &result);

  fly_shard(c, o, dir, done, &result);
  const fs::path runs_csv = dir / kRunsFile;
  if (o.cancel != nullptr && o.cancel->load() &&
      result.flown + result.resumed < result.shard_runs) {
    // Stopped early: the rows written so far stay (appended, unsorted: resume reads them).
    result.cancelled = true;
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

  // Sorted runs.csv, summary, figures.
  sort_runs_file(runs_csv);
  SummaryOptions so;
  so.plot = o.plot;
  so.paper = o.paper_figures;
  result.messages = write_summary(dir, so).messages;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace rotorftc::campaign
