// write_summary: summary.csv must hold exactly the values of the metrics files.
#include "rotorftc/report/summary.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "report_test_util.hpp"

namespace rotorftc::report {
namespace {

using namespace testing;
using nlohmann::json;

// RFC 4180 CSV: quoted fields may hold commas, quotes ("") and line breaks.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false, field_started = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      field_started = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
      field_started = true;
    }
  }
  (void)field_started;
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

Csv read_summary(const fs::path& file) {
  const auto rows = parse_csv(read_text(file));
  Csv csv;
  csv.header = rows.at(0);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), csv.header.size()) << "row " << r;
    std::map<std::string, std::string> m;
    for (std::size_t c = 0; c < rows[r].size() && c < csv.header.size(); ++c)
      m[csv.header[c]] = rows[r][c];
    csv.rows.push_back(m);
  }
  return csv;
}

const char* kHealthy = R"({
  "status": "completed", "status_time_s": 30.0, "fault_onset_s": null,
  "limits": {"rotor_speed_max_rpm": 6250, "thrust_max_N": 31.56, "moment_xy_max_Nm": 1.917,
             "moment_z_max_Nm": 0.3266},
  "scenario": "helix, healthy",
  "rms_position_error_m": 0.30000000000000004,
  "max_position_error_m": 1e-300,
  "rotor_speed_max_rpm": [4210.123456789012, 4200.5, 4199.25, 4205],
  "steps": 30000, "saturated": false
})";
const char* kLoss40 = R"({
  "status": "diverged", "status_time_s": 12.345678901234567, "fault_onset_s": 10,
  "limits": {"rotor_speed_max_rpm": 6250, "thrust_max_N": 31.56, "moment_xy_max_Nm": 1.917,
             "moment_z_max_Nm": 0.3266},
  "scenario": "helix \"40%\" loss",
  "rms_position_error_m": 2.5e-05,
  "rotor_speed_max_rpm": [6249.999999999999, 5100, 5000.000001, -0.0],
  "extra_only_here": -7
})";

class SummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    files_ = {{"healthy", dir_.path() / "healthy.json"}, {"40%", dir_.path() / "loss40.json"}};
    std::ofstream(files_[0].second) << kHealthy;
    std::ofstream(files_[1].second) << kLoss40;
    write_summary(files_, csv_path(), md_path());
  }
  fs::path csv_path() const { return dir_.path() / "out" / "summary.csv"; }
  fs::path md_path() const { return dir_.path() / "out" / "summary.md"; }

  TempDir dir_{"summary"};
  MetricsList files_;
};

// Checks one metric (scalar, array or object) against the row, by the documented flattening.
void expect_cell(const std::map<std::string, std::string>& row, const std::string& key,
                 const json& v) {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) expect_cell(row, key + "." + k, x);
    return;
  }
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i)
      expect_cell(row, key + "_" + std::to_string(i + 1), v[i]);
    return;
  }
  ASSERT_TRUE(row.count(key)) << "no column " << key;
  const auto& cell = row.at(key);
  if (v.is_null()) {
    EXPECT_EQ(cell, "") << key;
  } else if (v.is_boolean()) {
    EXPECT_EQ(cell, v.get<bool>() ? "true" : "false") << key;
  } else if (v.is_number()) {
    const double parsed = std::strtod(cell.c_str(), nullptr);
    EXPECT_EQ(parsed, v.get<double>()) << key << ": cell '" << cell << "'";  // exact, not near
    EXPECT_EQ(std::signbit(parsed), std::signbit(v.get<double>())) << key;
  } else {
    EXPECT_EQ(cell, v.get<std::string>()) << key;
  }
}

TEST_F(SummaryTest, CsvRowsEqualTheMetricsFilesExactly) {
  const auto csv = read_summary(csv_path());
  ASSERT_EQ(csv.rows.size(), files_.size());
  for (std::size_t r = 0; r < files_.size(); ++r) {
    EXPECT_EQ(csv.rows[r].at("name"), files_[r].first);
    const auto metrics = json::parse(read_text(files_[r].second));
    for (const auto& [key, value] : metrics.items()) expect_cell(csv.rows[r], key, value);
  }
}

TEST_F(SummaryTest, FlattensArraysFromOneAndNestedObjectsWithADot) {
  const auto csv = read_summary(csv_path());
  const auto& h = csv.header;
  for (const char* col : {"rotor_speed_max_rpm_1", "rotor_speed_max_rpm_4", "limits.thrust_max_N",
                          "limits.moment_z_max_Nm"}) {
    EXPECT_NE(std::find(h.begin(), h.end(), col), h.end()) << col;
  }
  EXPECT_EQ(std::find(h.begin(), h.end(), "limits"), h.end());
  EXPECT_EQ(std::find(h.begin(), h.end(), "rotor_speed_max_rpm"), h.end());
  EXPECT_EQ(h.front(), "name");
  EXPECT_EQ(h.at(1), "status");  // the files' key order, not alphabetical
}

TEST_F(SummaryTest, MetricAbsentFromARunIsAnEmptyCell) {
  const auto csv = read_summary(csv_path());
  EXPECT_EQ(csv.rows[0].at("extra_only_here"), "");
  EXPECT_EQ(csv.rows[1].at("extra_only_here"), "-7");
  EXPECT_EQ(csv.rows[1].at("steps"), "");
}

TEST_F(SummaryTest, MarkdownTableHasAHeaderAndOneRowPerRunWithRoundedNumbers) {
  const auto md = read_text(md_path());
  std::vector<std::string> lines;
  std::stringstream s(md);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2 + files_.size());
  EXPECT_EQ(lines[0].rfind("| name | status |", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("|:---|", 0), 0u);
  EXPECT_EQ(lines[2].rfind("| healthy |", 0), 0u);
  EXPECT_EQ(lines[3].rfind("| 40% |", 0), 0u);
  EXPECT_NE(lines[2].find("| 0.3 |"), std::string::npos) << lines[2];    // 0.30000000000000004
  EXPECT_NE(lines[3].find("| 12.35 |"), std::string::npos) << lines[3];  // status_time_s
  EXPECT_NE(lines[3].find("| 6250 |"), std::string::npos) << lines[3];
  const auto pipes = [](const std::string& l) { return std::count(l.begin(), l.end(), '|'); };
  for (const auto& l : lines) EXPECT_EQ(pipes(l), pipes(lines[0])) << l;
}

// Markdown escaping: what could start markup or raw HTML is backslash-escaped, intraword
// underscores (no emphasis in CommonMark) stay, line breaks become spaces; code spans take more
// backticks than the text holds.
TEST(MarkdownText, EscapesMarkupAndHtmlButKeepsPlainNames) {
  EXPECT_EQ(md_text("fault50_calm_mrac 40% 0.25 [x](y) <b>&amp; *e* _u_ a|b `c` !~\\"),
            "fault50_calm_mrac 40% 0.25 \\[x\\](y) \\<b\\>\\&amp; \\*e\\* \\_u\\_ "
            "a\\|b \\`c\\` \\!\\~\\\\");
  EXPECT_EQ(md_text("a\nb\x1b[1m"), "a b \\[1m");
  EXPECT_EQ(md_code("plain"), "`plain`");
  EXPECT_EQ(md_code("a `b` c"), "``a `b` c``");
  EXPECT_EQ(md_code("`x"), "`` `x ``");
  EXPECT_EQ(md_fence("a ``` b"), "````");
}

// summary.md of runs named with markup renders (cmark, raw HTML allowed) to no element but the
// paragraphs cmark makes of table lines: the names are text.
TEST(MarkdownText, SummaryOfHostileNamesRendersToNoElementItDidNotGenerate) {
  if (std::system("command -v cmark > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "cmark is missing: scripts/setup.sh installs it";
  TempDir dir("summary_markup");
  const auto m = dir.path() / "m.json";
  std::ofstream(m) << "{\"status\": \"<img src=x onerror=alert(1)>\", \"x\": 1}";
  write_summary({{"</script><script>alert(2)</script>[x](javascript:alert(3))", m}},
                dir.path() / "s.csv", dir.path() / "s.md");
  const std::string html_file = (dir.path() / "s.html").string();
  ASSERT_EQ(
      std::system(("cmark --unsafe '" + (dir.path() / "s.md").string() + "' > '" + html_file + "'")
                      .c_str()),
      0);
  const std::string html = read_text(html_file);
  std::size_t tags = 0;
  for (std::size_t at = html.find('<'); at != std::string::npos; at = html.find('<', at + 1)) {
    const std::string tag = html.substr(at, html.find('>', at) - at + 1);
    EXPECT_TRUE(tag == "<p>" || tag == "</p>") << tag << "\n" << html;
    ++tags;
  }
  EXPECT_GT(tags, 0u);
  EXPECT_NE(html.find("&lt;/script&gt;&lt;script&gt;alert(2)"), std::string::npos) << html;
}

TEST(SummaryErrors, MissingOrInvalidMetricsFileIsNamed) {
  TempDir dir("summary_errors");
  const auto missing = dir.path() / "nope.json";
  try {
    write_summary({{"a", missing}}, dir.path() / "s.csv", dir.path() / "s.md");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  const auto bad = dir.path() / "bad.json";
  std::ofstream(bad) << "{\n  \"status\": \"completed\",\n  oops\n}";
  try {
    write_summary({{"a", bad}}, dir.path() / "s.csv", dir.path() / "s.md");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rotorftc::report
