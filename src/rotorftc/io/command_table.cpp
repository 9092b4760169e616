#include "rotorftc/io/command_table.hpp"

#include <array>
#include <sstream>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::io {

CommandTable load_command_table(const std::string& path, int n_rotors) {
  const std::string text = read_text_file(path, kMaxCsvBytes);
  // Lines one at a time (no index of every line: a file of newlines stays within its cap).
  std::string_view rest = text;
  bool more = true;
  long lineno = 0;
  auto next_line = [&](std::string_view* out) {
    if (!more) return false;
    const auto nl = rest.find('\n');
    *out = rest.substr(0, nl);
    if (nl == std::string_view::npos)
      more = false;
    else
      rest.remove_prefix(nl + 1);
    ++lineno;
    return true;
  };
  std::vector<std::string> kColumns = {"t_s"};
  for (int i = 1; i <= n_rotors; ++i) kColumns.push_back("omega" + std::to_string(i) + "_cmd_rpm");
  std::string expected_header;
  for (const auto& c : kColumns) expected_header += (expected_header.empty() ? "" : ",") + c;

  // Header: first non-blank line.
  std::string_view header_text;
  bool found = false;
  while (!found && next_line(&header_text)) found = !trim(header_text).empty();
  if (!found)
    throw InputError(located(
        path, 0, "empty file, expected the header " + expected_header + " and at least one row"));
  const long header_line = lineno;
  const auto header = split(header_text, ',');
  std::vector<int> col(kColumns.size(), -1);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string_view name = trim(header[c]);
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      if (name == kColumns[k]) {
        if (col[k] >= 0)
          throw InputError(
              located(path, header_line, "column '" + std::string(name) + "' appears twice"));
        col[k] = static_cast<int>(c);
      }
    }
  }
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    if (col[k] < 0) {
      std::ostringstream os;
      os << "missing column '" << kColumns[k] << "' in the header '" << trim(header_text)
         << "', expected " << expected_header << " (the vehicle has " << n_rotors << " rotors)";
      throw InputError(located(path, header_line, os.str()));
    }
  }

  CommandTable table;
  std::string_view raw;
  while (next_line(&raw)) {
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    const auto fields = split(line, ',');
    if (fields.size() != header.size()) {
      std::ostringstream os;
      os << "row has " << fields.size() << " fields, expected " << header.size()
         << " as in the header";
      throw InputError(located(path, lineno, os.str()));
    }
    std::array<double, kMaxRotors + 1> v{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      const std::string_view f = trim(fields[static_cast<std::size_t>(col[k])]);
      if (!parse_finite_double(f, &v[k])) {
        std::ostringstream os;
        os << "column '" << kColumns[k] << "' = '" << f << "': expected a finite number";
        throw InputError(located(path, lineno, os.str()));
      }
    }
    if (v[0] < 0) {
      std::ostringstream os;
      os << "t_s = " << v[0] << ": expected a time >= 0 s";
      throw InputError(located(path, lineno, os.str()));
    }
    if (!table.t_s.empty() && v[0] <= table.t_s.back()) {
      std::ostringstream os;
      os << "t_s = " << v[0] << " does not increase (previous row " << table.t_s.back()
         << " s): expected strictly increasing times";
      throw InputError(located(path, lineno, os.str()));
    }
    for (std::size_t k = 1; k < kColumns.size(); ++k) {
      if (v[k] < 0) {
        std::ostringstream os;
        os << "column '" << kColumns[k] << "' = " << v[k] << ": expected a speed >= 0 rpm";
        throw InputError(located(path, lineno, os.str()));
      }
    }
    table.t_s.push_back(v[0]);
    RotorVector cmd(n_rotors);
    for (int i = 0; i < n_rotors; ++i) cmd[i] = v[static_cast<std::size_t>(i) + 1];
    table.rotor_cmd_rpm.push_back(cmd);
  }
  if (table.t_s.empty())
    throw InputError(located(path, header_line, "header but no rows, expected at least one row"));
  return table;
}

}  // namespace rotorftc::io
