#pragma once
// CSV lines (RFC 4180 quoting): the one splitter and joiner of the project. Command tables, logs,
// runs.csv and summaries all read and write through these.
#include <string>
#include <string_view>
#include <vector>

namespace rotorftc::io {

/// Splits one CSV line (no trailing newline; a trailing CR is dropped) into fields, RFC 4180
/// quotes removed.
std::vector<std::string> split_csv(std::string_view line);
/// Joins fields into a line (quoting where needed), with a trailing newline.
std::string join_csv(const std::vector<std::string>& fields);

}  // namespace rotorftc::io
