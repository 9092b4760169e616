#pragma once
// Reading small user text files (CSV command tables, YAML) with clear errors.
#include <string>
#include <string_view>
#include <vector>

namespace rotorftc::io {

/// Whole file as text. Throws InputError when it is missing, unreadable, or binary (contains a
/// NUL byte or other control characters than tab, CR and LF).
std::string read_text_file(const std::string& path);

/// Trim ASCII blanks (space, tab, CR) at both ends.
std::string_view trim(std::string_view s);

/// Split on a delimiter (no quoting: rotorftc's CSV files hold numbers and names only).
std::vector<std::string_view> split(std::string_view s, char delim);

/// Parse a whole field (blanks trimmed, a leading '+' allowed) as a double; "inf" and "nan" are
/// accepted, trailing junk is not.
bool parse_double(std::string_view s, double* out);
/// Parse a whole field as a finite double ("nan", "inf" and trailing junk are rejected).
bool parse_finite_double(std::string_view s, double* out);

}  // namespace rotorftc::io
