#pragma once
// CSV lines (RFC 4180 quoting): the one splitter and joiner of the project. Command tables, logs,
// runs.csv and summaries all read and write through these.
#include <string>
#include <string_view>
#include <vector>

namespace rotorftc::text {

/// Splits one CSV record (no trailing newline; CRs outside quotes are dropped) into fields, RFC
/// 4180 quotes removed; a quoted field may hold commas, doubled quotes and line breaks.
std::vector<std::string> split_csv(std::string_view line);
/// Joins fields into a record, with a trailing newline: a field holding a comma, quote, CR or
/// LF is quoted (RFC 4180), quotes doubled; split_csv of the record without its newline gives
/// the fields back. (rotorftc's own tables hold no line breaks: their readers go line by line;
/// docs/campaigns.md, "Names and values".)
std::string join_csv(const std::vector<std::string>& fields);

}  // namespace rotorftc::text
