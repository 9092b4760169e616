#include "rotorftc/report/log_table.hpp"

#include "rotorftc/text/text_file.hpp"

#include <fstream>
#include <stdexcept>

namespace rotorftc::report {
namespace {

using text::trim;

[[noreturn]] void fail(const std::filesystem::path& file, std::size_t line,
                       const std::string& what) {
  throw std::runtime_error(file.string() + " line " + std::to_string(line) + ": " + what);
}

}  // namespace

LogTable LogTable::read_csv(const std::filesystem::path& file) {
  // Bounded reads (docs/cli.md, "Input limits"): a log larger than kMaxCsvBytes, a line longer
  // than 1 MiB or an endless file is refused with text::InputError.
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw std::runtime_error(
        file.string() + ": cannot open (expected a CSV log with a header line and numeric rows)");
  text::LineReader in(file.string(), text::kMiB, text::kMaxCsvBytes);
  LogTable table;
  table.file_ = file;
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  bool terminated = false;
  while (in.next(&line, &terminated)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty()) continue;
    std::vector<std::string_view> fields = text::split(text, ',');
    for (auto& f : fields) f = trim(f);
    if (!have_header) {
      for (const auto field : fields) {
        std::string_view name = field;
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
          name = name.substr(1, name.size() - 2);
        }
        if (name.empty()) fail(file, line_no, "empty column name in the header");
        for (const auto& known : table.names_) {
          if (known == name) fail(file, line_no, "duplicate column '" + known + "' in the header");
        }
        table.names_.emplace_back(name);
      }
      table.columns_.resize(table.names_.size());
      have_header = true;
      continue;
    }
    if (fields.size() != table.names_.size()) {
      fail(file, line_no,
           "expected " + std::to_string(table.names_.size()) +
               " comma-separated fields (one per "
               "header column), got " +
               std::to_string(fields.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double value = 0.0;
      if (!text::parse_double(fields[c], &value)) {
        fail(file, line_no,
             "column " + std::to_string(c + 1) + " (" + table.names_[c] +
                 "): expected a number, got '" + std::string(fields[c]) + "'");
      }
      table.columns_[c].push_back(value);
    }
  }
  if (!have_header) fail(file, line_no + 1, "empty file, expected a header line of column names");
  if (table.rows() == 0)
    fail(file, line_no + 1, "no data rows after the header, expected numeric rows");
  return table;
}

const std::vector<double>* LogTable::column(std::string_view name) const {
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (names_[c] == name) return &columns_[c];
  }
  return nullptr;
}

const std::vector<double>& LogTable::require(std::string_view name) const {
  const auto* col = column(name);
  if (col == nullptr) {
    throw std::runtime_error(file_.string() + " line 1: no column '" + std::string(name) +
                             "' in the header (expected it among the column names)");
  }
  return *col;
}

}  // namespace rotorftc::report
