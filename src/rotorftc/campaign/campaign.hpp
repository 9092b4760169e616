#pragma once
// A campaign: one base scenario flown many times over a grid (cartesian product of value lists)
// and/or random samples of any scenario keys, with replicates. Every run is a pure function of
// the campaign and its index (values, seed), so results do not depend on threads or order.
// File format and semantics: docs/campaigns.md.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::campaign {

/// Upper limit of runs (and of `samples:`) in one campaign.
inline constexpr std::int64_t kMaxRuns = 10'000'000;

/// One grid axis: a scenario key and the values it takes (YAML text, as for --set).
struct GridAxis {
  std::string key;                  // concrete key path, e.g. "faults.0.loss"
  std::vector<std::string> values;  // e.g. "0.25", "true", "[0, 0, -2]"
  long line = 0;                    // line in the campaign file
};

enum class Distribution { kUniform, kNormal, kInteger, kChoice };

/// One randomly sampled key.
struct SampledKey {
  std::string key;
  Distribution dist = Distribution::kUniform;
  double lo = 0.0, hi = 0.0;         // uniform [lo, hi); integer [lo, hi]; normal: clip bounds
  double mean = 0.0, sd = 0.0;       // normal
  std::vector<std::string> choices;  // choice (YAML text)
  long line = 0;
};

struct CampaignSpec {
  std::string file;                    // the campaign file as given
  std::string name;                    // default: the file's stem
  std::string base_path;               // base scenario, absolute and normalised
  std::vector<std::string> base_sets;  // "key=value", applied to every run before its own values
  std::uint64_t seed = 1;              // campaign seed
  std::int64_t seeds = 1;              // replicates per point (each with its own scenario seed)
  std::vector<GridAxis> grid;
  std::int64_t samples = 0;  // random points per grid point; 0: no random sampling
  std::vector<SampledKey> sampled;
  scenario::Scenario base;  // the base scenario with base_sets applied, validated
  /// Rotor columns of runs.csv: the most rotors of any run's vehicle (the base's, and every
  /// `vehicle` value of the grid or a choice).
  int rotor_columns = 4;
  /// Every vehicle file a `vehicle` value of the grid or a choice names, with its content's
  /// FNV-1a hash (what the identity holds of files outside the base scenario).
  std::vector<std::pair<std::string, std::string>> vehicle_files;

  std::int64_t grid_size() const;  // product of the axes' sizes (1 without a grid)
  std::int64_t points() const;     // grid_size() * max(samples, 1)
  std::int64_t runs() const;       // points() * seeds
  /// Grid keys in file order, then sampled keys in file order: the value columns of runs.csv.
  std::vector<std::string> varied_keys() const;
};

/// Reads and validates a campaign file: every key against the scenario registry, every grid
/// value and sampling bound against the key's range, counts against kMaxRuns. Runs nothing,
/// writes nothing. Throws text::InputError "FILE:LINE: key: what is wrong".
CampaignSpec load_campaign(const std::string& path);

/// Run `index` (0 <= index < runs()): its point, replicate, seed and varied values.
/// Order: index = (grid_index * max(samples, 1) + sample) * seeds + replicate, the last grid axis
/// varying fastest among the axes.
struct RunSpec {
  std::int64_t index = 0;
  std::int64_t point = 0;           // index / seeds
  std::int64_t replicate = 0;       // index % seeds
  std::uint64_t seed = 0;           // the run's scenario seed
  std::vector<std::string> values;  // one per varied_keys() entry
};
RunSpec run_spec(const CampaignSpec& c, std::int64_t index);

/// The --set overrides that turn the base scenario file into this run (base sets, varied
/// values, seed): `rotorftc run BASE --set ...` flies the same run.
std::vector<std::string> run_overrides(const CampaignSpec& c, const RunSpec& r);

/// The run's scenario (base + values + seed), validated. Throws text::InputError.
scenario::Scenario make_scenario(const CampaignSpec& c, const RunSpec& r);

/// The resolved campaign as YAML without its shard (what resume and merge compare), and its id
/// (64-bit FNV-1a of that text, in hex). It holds everything that decides the runs and their
/// rows: name, base (path and resolved scenario), set, seed, seeds, the grid values, the
/// distributions, samples, runs, rotor_columns, and the content hash of every vehicle file a
/// `vehicle` value names.
std::string identity_yaml(const CampaignSpec& c);
std::string campaign_id(const std::string& identity);

/// Why `text` may not be a campaign name or value: "" when it is printable UTF-8 without
/// control characters (C0, DEL, C1), else what is wrong and where.
std::string text_problem(const std::string& text);
/// `text` for a terminal line or message: control characters (C0, DEL, C1) as \xHH or \u00HH;
/// everything else as it is.
std::string display_text(const std::string& text);

}  // namespace rotorftc::campaign
