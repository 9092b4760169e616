#include "rotorftc/report/summary.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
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
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v.get<double>());
    return std::string(buf, res.ptr);
  }
  return v.get<std::string>();
}

std::string rounded(const Json& v) {
  if (v.is_number_float()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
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

std::string md_cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

}  // namespace

void write_summary(const MetricsList& metrics_files, const std::filesystem::path& csv_out,
                   const std::filesystem::path& md_out) {
  std::vector<Json> docs;
  docs.reserve(metrics_files.size());
  std::vector<std::string> columns;
  std::map<std::string, std::size_t> column_index;
  std::vector<std::map<std::string, const Json*>> rows;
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
  for (const auto& doc : docs) {
    std::vector<std::pair<std::string, const Json*>> flat;
    flatten("", doc, &flat);
    std::map<std::string, const Json*> row;
    for (const auto& [key, value] : flat) {
      if (column_index.emplace(key, columns.size()).second) columns.push_back(key);
      row[key] = value;
    }
    rows.push_back(std::move(row));
  }

  auto cell = [&](std::size_t r, const std::string& col, bool exact_form) -> std::string {
    const auto it = rows[r].find(col);
    if (it == rows[r].end()) return "";
    return exact_form ? exact(*it->second) : rounded(*it->second);
  };

  if (!csv_out.parent_path().empty()) std::filesystem::create_directories(csv_out.parent_path());
  std::ofstream csv(csv_out, std::ios::trunc);
  if (!csv) throw std::runtime_error(csv_out.string() + ": cannot write the summary");
  csv << "name";
  for (const auto& c : columns) csv << ',' << csv_field(c);
  csv << '\n';
  for (std::size_t r = 0; r < rows.size(); ++r) {
    csv << csv_field(metrics_files[r].first);
    for (const auto& c : columns) csv << ',' << csv_field(cell(r, c, true));
    csv << '\n';
  }
  if (!csv) throw std::runtime_error(csv_out.string() + ": error while writing the summary");

  if (!md_out.parent_path().empty()) std::filesystem::create_directories(md_out.parent_path());
  std::ofstream md(md_out, std::ios::trunc);
  if (!md) throw std::runtime_error(md_out.string() + ": cannot write the summary");
  md << "| name |";
  for (const auto& c : columns) md << ' ' << md_cell(c) << " |";
  md << "\n|:---|";
  for (const auto& c : columns) {
    bool numeric = true;
    for (const auto& row : rows) {
      const auto it = row.find(c);
      if (it != row.end() && !it->second->is_number() && !it->second->is_null()) numeric = false;
    }
    md << (numeric ? "---:|" : ":---|");
  }
  md << '\n';
  for (std::size_t r = 0; r < rows.size(); ++r) {
    md << "| " << md_cell(metrics_files[r].first) << " |";
    for (const auto& c : columns) md << ' ' << md_cell(cell(r, c, false)) << " |";
    md << '\n';
  }
  if (!md) throw std::runtime_error(md_out.string() + ": error while writing the summary");
}

}  // namespace rotorftc::report
