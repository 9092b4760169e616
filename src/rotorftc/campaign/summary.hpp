#pragma once
// The summary of a campaign directory, from campaign.yaml and runs.csv alone (so shards, merged
// directories and interrupted campaigns all summarise the same way): summary.md and figures/
// (success rate and position RMSE against loss level per rotor, the fault-tolerance envelope),
// worst cases with the command that reruns each. Streams runs.csv: memory does not grow with
// the number of runs.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rotorftc::campaign {

struct SummaryOptions {
  bool plot = true;        // render the figures with gnuplot (scripts and data are always written)
  std::size_t worst = 10;  // worst cases listed
  bool paper = false;      // also the paper-style figures (PDF) into figures/paper/
  bool views = true;       // write view.html (3D replay) for kept logs that have none (up to 20)
};

struct SummaryResult {
  std::int64_t rows = 0;              // runs in runs.csv
  std::int64_t missing = 0;           // runs of the shard not in runs.csv
  std::vector<std::string> messages;  // figures not drawn and why
};

/// Writes DIR/summary.md and DIR/figures/ (and DIR/runs/<index>/view.html for kept logs, which
/// summary.md links). Throws text::InputError naming the file when
/// campaign.yaml or runs.csv is missing or malformed.
SummaryResult write_summary(const std::filesystem::path& dir, const SummaryOptions& options = {});

}  // namespace rotorftc::campaign
