#pragma once
// Summary table of runs' metrics.json files: summary.csv (exact values) and summary.md.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rotorftc::report {

/// `text` for Markdown (CommonMark) inline text: every character that could start markup or
/// raw HTML (backslash, backtick, * [ ] < > & | ! ~ and an underscore that is not inside a
/// word) is backslash-escaped, line breaks and other control characters become spaces. Rendered,
/// it is the text itself and creates no element.
std::string md_text(const std::string& text);
/// `text` as a Markdown code span: delimited by more backticks than any run in it (CommonMark),
/// control characters as spaces; rendered as <code> holding exactly the text.
std::string md_code(const std::string& text);
/// A fence for a code block holding `text`: more backticks than any run in it, at least three.
std::string md_fence(const std::string& text);

/// A list of (name, metrics.json path).
using MetricsList = std::vector<std::pair<std::string, std::filesystem::path>>;

/// One row per metrics file, first column "name", then one column per metric in order of first
/// appearance. Flattening: nested objects join keys with '.' ("limits.thrust_max_N"), arrays
/// number their elements from 1 with '_' ("rotor_speed_max_rpm_1".."_4"), recursively; empty
/// arrays and objects give no column. The CSV holds every number exactly (integers as integers,
/// reals in shortest round-trip form), strings RFC 4180-quoted when needed, booleans as
/// true/false; null and absent metrics are empty cells. The Markdown table rounds reals to 4
/// significant digits and shows absent/null as an empty cell.
/// Throws std::runtime_error naming the file for a missing file, invalid JSON or a non-object.
void write_summary(const MetricsList& metrics_files, const std::filesystem::path& csv_out,
                   const std::filesystem::path& md_out);

}  // namespace rotorftc::report
