#include "rotorftc/report/summary.hpp"

#include "rotorftc/text/atomic_file.hpp"
#include "rotorftc/text/format.hpp"
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rotorftc::report {
namespace {

using Json = nlohmann::ordered_json;  // keeps the files' key order for the columns

void flatten(const std::string& key, const Json& value,
             std::vector<std::pair<std::string, const Json*>>* out) {
  if (value.is_object()) {
    for (const auto& [k, v] : value.items()) flatten(key.empty() ? k : key + "." + k, v, out);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      flatten(key + "_" + std::to_string(i + 1), value[i], out);
  } else {
    out->emplace_back(key, &value);
  }
}

std::string exact(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) {
    return text::shortest_text(v.get<double>());
  }
  return v.get<std::string>();
}

std::string rounded(const Json& v) {
  if (v.is_number_float()) {
    return text::general_text(v.get<double>(), 4);
  }
  return exact(v);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"')
      out += "\"\"";
    else
      out += c;
  }
  return out + "\"";
}

std::string md_cell(const std::string& s) { return md_text(s); }

std::size_t longest_backtick_run(const std::string& s) {
  std::size_t best = 0, run = 0;
  for (const char c : s) {
    run = c == '`' ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

bool is_word(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || static_cast<unsigned char>(c) >= 0x80;
}

using Row = std::map<std::string, const Json*>;

// Flattened metrics: the columns in order of first appearance, one row per document.
struct Table {
  std::vector<std::string> columns;
  std::vector<Row> rows;

  std::string cell(std::size_t r, const std::string& col, bool exact_form) const {
    const auto it = rows[r].find(col);
    if (it == rows[r].end()) return "";
    return exact_form ? exact(*it->second) : rounded(*it->second);
  }
};

std::vector<Json> read_metrics_files(const MetricsList& metrics_files) {
  std::vector<Json> docs;
  docs.reserve(metrics_files.size());
  for (const auto& [name, file] : metrics_files) {
    std::ifstream in(file);
    if (!in)
      throw std::runtime_error(file.string() + ": cannot open (expected a metrics.json of run '" +
                               name + "')");
    try {
      docs.push_back(Json::parse(in));
    } catch (const Json::exception& e) {
      throw std::runtime_error(file.string() + ": invalid JSON (" + e.what() + ")");
    }
    if (!docs.back().is_object())
      throw std::runtime_error(file.string() + ": expected a JSON object at the top");
  }
  return docs;
}

// The table points into docs, which must outlive it.
Table flatten_all(const std::vector<Json>& docs) {
  Table t;
  std::map<std::string, std::size_t> column_index;
  for (const auto& doc : docs) {
    std::vector<std::pair<std::string, const Json*>> flat;
    flatten("", doc, &flat);
    Row row;
    for (const auto& [key, value] : flat) {
      if (column_index.emplace(key, t.columns.size()).second) t.columns.push_back(key);
      row[key] = value;
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

// Written whole or not at all (text::AtomicFile; throws text::IoError naming the file).
void write_output(const std::filesystem::path& file, const std::string& text) {
  std::error_code ec;
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path(), ec);
  text::write_text_file_atomic(file.string(), text);
}

void write_csv(const MetricsList& metrics_files, const Table& t,
               const std::filesystem::path& csv_out) {
  std::ostringstream csv;
  csv << "name";
  for (const auto& c : t.columns) csv << ',' << csv_field(c);
  csv << '\n';
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    csv << csv_field(metrics_files[r].first);
    for (const auto& c : t.columns) csv << ',' << csv_field(t.cell(r, c, true));
    csv << '\n';
  }
  write_output(csv_out, csv.str());
}

// A column is right-aligned when every value in it is a number (or null).
bool numeric_column(const Table& t, const std::string& c) {
  for (const auto& row : t.rows) {
    const auto it = row.find(c);
    if (it != row.end() && !it->second->is_number() && !it->second->is_null()) return false;
  }
  return true;
}

void write_markdown(const MetricsList& metrics_files, const Table& t,
                    const std::filesystem::path& md_out) {
  std::ostringstream md;
  md << "| name |";
  for (const auto& c : t.columns) md << ' ' << md_cell(c) << " |";
  md << "\n|:---|";
  for (const auto& c : t.columns) md << (numeric_column(t, c) ? "---:|" : ":---|");
  md << '\n';
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    md << "| " << md_cell(metrics_files[r].first) << " |";
    for (const auto& c : t.columns) md << ' ' << md_cell(t.cell(r, c, false)) << " |";
    md << '\n';
  }
  write_output(md_out, md.str());
}

}  // namespace

std::string md_text(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
      continue;
    }
    bool escape = std::strchr("\\`*[]<>&|!~", c) != nullptr;
    if (c == '_') {  // intraword underscores open no emphasis (CommonMark): left as they are
      const bool inside =
          i > 0 && i + 1 < text.size() && is_word(text[i - 1]) && is_word(text[i + 1]);
      escape = !inside;
    }
    if (escape) out += '\\';
    out += c;
  }
  return out;
}

std::string md_code(const std::string& text) {
  std::string body = text;
  for (auto& c : body)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  const std::string ticks(longest_backtick_run(body) + 1, '`');
  const bool pad = !body.empty() && (body.front() == '`' || body.back() == '`' ||
                                     (body.front() == ' ' && body.back() == ' '));
  return ticks + (pad ? " " : "") + body + (pad ? " " : "") + ticks;
}

std::string md_fence(const std::string& text) {
  return std::string(std::max<std::size_t>(3, longest_backtick_run(text) + 1), '`');
}

void write_summary(const MetricsList& metrics_files, const std::filesystem::path& csv_out,
                   const std::filesystem::path& md_out) {
  const std::vector<Json> docs = read_metrics_files(metrics_files);
  const Table table = flatten_all(docs);
  write_csv(metrics_files, table, csv_out);
  write_markdown(metrics_files, table, md_out);
}

}  // namespace rotorftc::report
