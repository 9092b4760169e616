#pragma once
// Flying a campaign into an output directory: runs in parallel, one runs.csv row per finished
// run (appended as runs finish, sorted by index at the end), resume, shards, kept logs, summary.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/campaign/parallel.hpp"

namespace rotorftc::campaign {

/// Which runs keep a run directory (scenario.yaml, log.csv, metrics.json) under DIR/runs/.
/// failures: a run that did not succeed (status not completed, or not recovered) is flown again
/// with its log right after it finished (the same run: bit-identical), so the others pay nothing.
enum class KeepLogs { kNone, kFailures, kAll };
/// "none" | "failures" | "all"; throws text::InputError otherwise.
KeepLogs parse_keep_logs(const std::string& text);

struct CampaignOptions {
  std::string out_dir;
  unsigned jobs = 1;    // threads
  bool resume = false;  // finish the runs missing from out_dir/runs.csv
  bool force = false;   // start over in an existing directory
  KeepLogs keep_logs = KeepLogs::kNone;
  Shard shard;
  bool progress = true;        // progress on stderr
  bool plot = true;            // figures (gnuplot) with the summary
  bool paper_figures = false;  // also the paper-style figures (--style paper)
  /// Set from another thread to stop: no new run starts, the runs in flight finish and their
  /// rows are written, and run_campaign returns with `cancelled` (no sort, no summary), so
  /// resume finishes the campaign. Null: never cancelled (the CLI; Ctrl-C kills it, resume
  /// works the same).
  const std::atomic<bool>* cancel = nullptr;
};

struct CampaignResult {
  std::int64_t shard_runs = 0;  // runs of this shard
  std::int64_t resumed = 0;     // found finished in runs.csv
  std::int64_t flown = 0;       // flown by this call
  std::int64_t errors = 0;      // of those, status "error" (the run threw)
  std::int64_t dropped = 0;     // rows dropped from runs.csv on resume (cut short, repeated,
                                // contradicting their index)
  std::string first_dropped;    // "line N: why" of the first one
  double wall_s = 0.0;          // the whole command
  double fly_s = 0.0;           // flying the runs (the rate the command prints is flown / fly_s)
  std::vector<std::string> messages;  // summary and figure notes
  bool cancelled = false;             // stopped by CampaignOptions::cancel before the end
};

/// Refuses (text::InputError) kept logs larger than io::kMaxLogBytes in all unless `allow`
/// (--allow-large-log): the base scenario's log (100 Hz when it logs nothing), once per run that
/// may be kept (every run with kAll; one with kFailures, as a lower bound).
void check_kept_log_size(const CampaignSpec& c, KeepLogs keep_logs, bool allow);

/// The executor's loop over any list of flights (run_campaign's runs, `rotorftc paper`'s run
/// directories and seeds): fly(i) for every i in [0, n) on `jobs` threads (parallel_for), and
/// each result handed to finished(i, result) under one lock as soon as its flight ends, in the
/// order flights end (rows, progress lines). Results must be stored by index, so the outcome
/// never depends on the number of threads. An exception from fly or finished stops handing out
/// flights (those in the air finish) and the first one is rethrown.
template <class Fly, class Finished>
void fly_batch(std::size_t n, unsigned jobs, Fly&& fly, Finished&& finished) {
  std::mutex mutex;
  parallel_for(n, std::max(1u, jobs), [&](std::size_t i) {
    auto result = fly(i);
    std::lock_guard<std::mutex> lock(mutex);
    finished(i, std::move(result));
  });
}

/// Checks the output directory (resume identity, --force) before writing anything, then flies
/// every run of the shard not yet in runs.csv. Throws text::InputError for bad directories.
CampaignResult run_campaign(const CampaignSpec& c, const CampaignOptions& o);

/// "rotorftc run BASE --set k=v ... --out OUT": the command that flies run `r` alone (with a log).
std::string rerun_command(const std::string& base, const std::vector<std::string>& sets,
                          const std::string& out);

/// Quotes a word for a POSIX shell when it needs it.
std::string shell_quote(const std::string& word);

}  // namespace rotorftc::campaign
