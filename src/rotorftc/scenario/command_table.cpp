#include "rotorftc/scenario/command_table.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::scenario {

namespace {

/// Lines one at a time (no index of every line: a file of newlines stays within its cap).
class Lines {
 public:
  explicit Lines(std::string_view text) : rest_(text) {}
  bool next(std::string_view* out) {
    if (!more_) return false;
    const auto nl = rest_.find('\n');
    *out = rest_.substr(0, nl);
    if (nl == std::string_view::npos)
      more_ = false;
    else
      rest_.remove_prefix(nl + 1);
    ++lineno_;
    return true;
  }
  long lineno() const { return lineno_; }

 private:
  std::string_view rest_;
  bool more_ = true;
  long lineno_ = 0;
};

/// The header's position of each expected column (t_s, omega1..N_cmd_rpm).
std::vector<int> header_positions(const std::string& path, long header_line,
                                  std::string_view header_text,
                                  const std::vector<std::string>& columns,
                                  const std::string& expected_header, int n_rotors) {
  const auto header = text::split(header_text, ',');
  std::vector<int> col(columns.size(), -1);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string_view name = text::trim(header[c]);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      if (name != columns[k]) continue;
      if (col[k] >= 0)
        throw text::InputError(
            text::located(path, header_line, "column '" + std::string(name) + "' appears twice"));
      col[k] = static_cast<int>(c);
    }
  }
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (col[k] >= 0) continue;
    std::ostringstream os;
    os << "missing column '" << columns[k] << "' in the header '" << text::trim(header_text)
       << "', expected " << expected_header << " (the vehicle has " << n_rotors << " rotors)";
    throw text::InputError(text::located(path, header_line, os.str()));
  }
  return col;
}

/// One row's time and speeds, checked; `prev_t` is the previous row's time (NaN: none).
std::array<double, kMaxRotors + 1> parse_row(const std::string& path, long lineno,
                                             const std::vector<std::string_view>& fields,
                                             const std::vector<std::string>& columns,
                                             const std::vector<int>& col, double prev_t) {
  std::array<double, kMaxRotors + 1> v{};
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const std::string_view f = text::trim(fields[static_cast<std::size_t>(col[k])]);
    if (text::parse_finite_double(f, &v[k])) continue;
    std::ostringstream os;
    os << "column '" << columns[k] << "' = '" << f << "': expected a finite number";
    throw text::InputError(text::located(path, lineno, os.str()));
  }
  std::ostringstream os;
  if (v[0] < 0) {
    os << "t_s = " << v[0] << ": expected a time >= 0 s";
    throw text::InputError(text::located(path, lineno, os.str()));
  }
  if (prev_t == prev_t && v[0] <= prev_t) {
    os << "t_s = " << v[0] << " does not increase (previous row " << prev_t
       << " s): expected strictly increasing times";
    throw text::InputError(text::located(path, lineno, os.str()));
  }
  for (std::size_t k = 1; k < columns.size(); ++k) {
    if (v[k] >= 0) continue;
    os << "column '" << columns[k] << "' = " << v[k] << ": expected a speed >= 0 rpm";
    throw text::InputError(text::located(path, lineno, os.str()));
  }
  return v;
}

}  // namespace

CommandTable load_command_table(const std::string& path, int n_rotors) {
  const std::string text = text::read_text_file(path, text::kMaxCsvBytes);
  Lines lines(text);
  std::vector<std::string> columns = {"t_s"};
  for (int i = 1; i <= n_rotors; ++i) columns.push_back("omega" + std::to_string(i) + "_cmd_rpm");
  std::string expected_header;
  for (const auto& c : columns) expected_header += (expected_header.empty() ? "" : ",") + c;

  // Header: first non-blank line.
  std::string_view header_text;
  bool found = false;
  while (!found && lines.next(&header_text)) found = !text::trim(header_text).empty();
  if (!found)
    throw text::InputError(text::located(
        path, 0, "empty file, expected the header " + expected_header + " and at least one row"));
  const long header_line = lines.lineno();
  const std::size_t n_fields = text::split(header_text, ',').size();
  const std::vector<int> col =
      header_positions(path, header_line, header_text, columns, expected_header, n_rotors);

  CommandTable table;
  std::string_view raw;
  while (lines.next(&raw)) {
    const std::string_view line = text::trim(raw);
    if (line.empty()) continue;
    const auto fields = text::split(line, ',');
    if (fields.size() != n_fields) {
      std::ostringstream os;
      os << "row has " << fields.size() << " fields, expected " << n_fields << " as in the header";
      throw text::InputError(text::located(path, lines.lineno(), os.str()));
    }
    const double prev_t = table.t_s.empty() ? std::nan("") : table.t_s.back();
    const auto v = parse_row(path, lines.lineno(), fields, columns, col, prev_t);
    table.t_s.push_back(v[0]);
    RotorVector cmd(n_rotors);
    for (int i = 0; i < n_rotors; ++i) cmd[i] = v[static_cast<std::size_t>(i) + 1];
    table.rotor_cmd_rpm.push_back(cmd);
  }
  if (table.t_s.empty())
    throw text::InputError(
        text::located(path, header_line, "header but no rows, expected at least one row"));
  return table;
}

}  // namespace rotorftc::scenario
