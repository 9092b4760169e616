#pragma once
// A simulator log (log.csv) in memory: one header line of column names, then numeric rows.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rotorftc::report {

class LogTable {
 public:
  /// Reads a CSV log. Fields are numbers as std::from_chars reads them (also nan, inf, a leading
  /// '+'); blank lines are skipped. Throws std::runtime_error naming the file, the line and what
  /// was expected (missing file, empty file, no data row, wrong field count, non-numeric field).
  static LogTable read_csv(const std::filesystem::path& file);

  /// The column named `name`, or nullptr when the header has none.
  const std::vector<double>* column(std::string_view name) const;
  bool has(std::string_view name) const { return column(name) != nullptr; }
  /// The column named `name`; throws std::runtime_error naming the file when it is missing.
  const std::vector<double>& require(std::string_view name) const;

  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

}  // namespace rotorftc::report
