#pragma once
// Joins the output directories of shards of one campaign (e.g. the tasks of a batch job array)
// into one directory, as if the campaign had run in one piece.
#include <cstdint>
#include <string>
#include <vector>

namespace rotorftc::campaign {

struct MergeResult {
  std::int64_t runs = 0;                    // runs of the campaign
  std::int64_t merged = 0;                  // rows in the merged runs.csv
  std::int64_t missing = 0;                 // runs in no input
  std::vector<std::int64_t> missing_first;  // the first few missing indices
  std::vector<std::string> messages;        // summary notes (figures)
  std::int64_t dropped = 0;                 // rows of the inputs not merged (cut short, repeated,
                                            // contradicting their index)
  std::string first_dropped;                // "INPUT/runs.csv line N: why" of the first one
};

/// Checks that every input is a campaign directory of the same campaign (same id) and that no
/// run is in two inputs, before writing anything; then writes out_dir (campaign.yaml as shard
/// 0/1, so a --resume there flies the missing runs; runs.csv sorted; kept run logs copied;
/// summary). Throws text::InputError naming the directory at fault.
MergeResult merge_campaigns(const std::vector<std::string>& inputs, const std::string& out_dir,
                            bool force, bool plot);

}  // namespace rotorftc::campaign
