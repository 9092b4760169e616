#pragma once
// runs.csv: one row per run. Columns: index, point, replicate, seed, one per varied key (its
// value as applied), what the summary groups by (fault_rotor, fault_loss, turbulence), then the
// metric columns of scenario::metric_specs() (one per rotor for per-rotor metrics, as many as
// the campaign's largest vehicle has rotors) and a message. Numbers in shortest round-trip form,
// absent/NaN metrics as empty cells, RFC 4180 quoting; one line per row (campaign values
// cannot hold line breaks or control characters: load_campaign refuses them; messages are
// flattened to one line).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/scenario/metrics.hpp"

namespace rotorftc::campaign {

/// The columns after the varied keys: the derived ones, the metrics, message.
std::vector<std::string> result_columns(int rotor_columns);

/// The header fields for these varied keys and rotor columns.
std::vector<std::string> runs_header(const std::vector<std::string>& varied_keys,
                                     int rotor_columns);
/// The header of this campaign's runs.csv.
std::vector<std::string> runs_header(const CampaignSpec& c);

/// One row (with its trailing newline) of a finished run; message is the status reason or the
/// error text ("error" status: the run threw). Throws std::invalid_argument when the run's
/// vehicle has more rotors than rotor_columns.
std::string format_row(const RunSpec& r, const scenario::Scenario& s, const scenario::Metrics& m,
                       int rotor_columns);
/// A row for a run that threw before or while flying (status "error").
std::string error_row(const RunSpec& r, std::size_t n_varied, int rotor_columns,
                      const std::string& message);

/// The statuses a row may hold: scenario::flight_statuses() and "error".
bool known_row_status(const std::string& status);

/// Whether a row's fields are what its index implies: the field count of `header`, the index in
/// canonical form (no sign, no leading zeros), its point, replicate, seed and varied values as
/// run_spec(c, index) gives them, and a known status. *why says what differs.
bool row_matches_index(const std::vector<std::string>& fields, const CampaignSpec& c,
                       std::int64_t index, std::size_t header_size, std::string* why);

/// Reads the header line of a runs.csv (empty when the file is missing or empty).
std::vector<std::string> read_header(const std::filesystem::path& path);

/// Streams the complete rows of `in` (newline-terminated, a trailing CR removed, index in
/// [0, c.runs()), not yet in *done, and row_matches_index) to `append`, a callback taking (index,
/// the row rewritten in canonical form with its newline), and marks them in *done (size runs).
/// Returns the number of rows kept; *dropped counts the others (incomplete, unreadable,
/// contradicting their index, or repeated lines), *repeated those whose index was already done,
/// and *first_bad (when given) the first reason a row was dropped, "LINE: why". Throws
/// text::InputError naming the file when its header is not runs_header(c).
std::int64_t scan_runs_file(const std::filesystem::path& in, const CampaignSpec& c,
                            std::vector<bool>* done, std::size_t* dropped,
                            std::vector<std::int64_t>* repeated,
                            const std::function<void(std::int64_t, const std::string&)>& append,
                            std::string* first_bad = nullptr);

/// Index of a row line (the first field), or -1 when it is not a whole number.
std::int64_t row_index(std::string_view line);
/// One field of a row line by position (quotes removed).
std::string row_field(std::string_view line, std::size_t field);

/// Rewrites runs.csv sorted by index, atomically (temporary file, rename). Memory: 16 bytes per
/// row plus one row.
void sort_runs_file(const std::filesystem::path& path);

}  // namespace rotorftc::campaign
