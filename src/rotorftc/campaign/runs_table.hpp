#pragma once
// runs.csv: one row per run. Columns: index, point, replicate, seed, one per varied key (its
// value as applied), what the summary groups by (fault_rotor, fault_loss, turbulence), then the
// metrics of metrics.json (status ... control_steps) and a message. Numbers in shortest
// round-trip form, absent/NaN metrics as empty cells, RFC 4180 quoting; one line per row.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/scenario/metrics.hpp"

namespace rotorftc::campaign {

/// Metric columns after the varied keys, in order.
const std::vector<std::string>& metric_columns();

/// The header fields for these varied keys.
std::vector<std::string> runs_header(const std::vector<std::string>& varied_keys);

/// One row (with its trailing newline) of a finished run; message is the status reason or the
/// error text ("error" status: the run threw).
std::string format_row(const RunSpec& r, const scenario::Scenario& s, const scenario::Metrics& m);
/// A row for a run that threw before or while flying (status "error").
std::string error_row(const RunSpec& r, std::size_t n_varied, const std::string& message);

/// Reads the header line of a runs.csv (empty when the file is missing or empty).
std::vector<std::string> read_header(const std::filesystem::path& path);

/// Streams the complete rows of `in` (newline-terminated, right field count, index in [0, runs),
/// not yet in *done) to `append`, a callback taking (index, line with newline), and marks them
/// in *done (size runs). Returns the number of rows kept; *dropped counts the others (incomplete,
/// unreadable or repeated lines), *repeated those whose index was already done. Throws
/// io::InputError naming the file when its header is not `expected_header`.
std::int64_t scan_runs_file(const std::filesystem::path& in,
                            const std::vector<std::string>& expected_header, std::int64_t runs,
                            std::vector<bool>* done, std::size_t* dropped,
                            std::vector<std::int64_t>* repeated,
                            const std::function<void(std::int64_t, const std::string&)>& append);

/// Index of a row line (the first field), or -1 when it is not a whole number.
std::int64_t row_index(std::string_view line);
/// One field of a row line by position (quotes removed).
std::string row_field(std::string_view line, std::size_t field);

/// Rewrites runs.csv sorted by index, atomically (temporary file, rename). Memory: 16 bytes per
/// row plus one row.
void sort_runs_file(const std::filesystem::path& path);

}  // namespace rotorftc::campaign
