// runs.csv rows: CSV quoting round trip, scanning (incomplete and repeated rows dropped), sorting.
#include <gtest/gtest.h>

#include "cli_helpers.hpp"
#include "rotorftc/text/csv.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/campaign/sampler.hpp"

#include <algorithm>
#include <stdexcept>

namespace rotorftc::testing {
namespace {

TEST(RunsTable, CsvFieldsWithCommasAndQuotesRoundTrip) {
  const std::vector<std::string> fields = {"1", "[0, 0, -2]", "say \"hi\"", "", "plain"};
  std::string line = text::join_csv(fields);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  EXPECT_EQ(text::split_csv(line), fields);
}

TEST(RunsTable, CsvLineBreaksCrAndQuotesRoundTripPerRfc4180) {
  const std::vector<std::string> fields = {"a\nb", "c\r\nd", "\"", ",", "", " x ", "\r"};
  std::string line = text::join_csv(fields);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  EXPECT_EQ(text::split_csv(line), fields) << line;
  // Quoted per RFC 4180: a field with a line break is quoted, a quote doubled.
  EXPECT_EQ(text::join_csv({"a\nb", "q\"", "plain"}), "\"a\nb\",\"q\"\"\",plain\n");
}

// Metrics of a flight with n rotors, with distinct per-rotor values (rotor i: 1000 i rpm).
scenario::Metrics metrics_of(int n) {
  scenario::Metrics m;
  m.status = "completed";
  for (int i = 1; i <= n; ++i) {
    m.rotor_speed_max_rpm.push_back(1000.0 * i);
    m.rotor_speed_mean_rpm.push_back(900.0 * i);
    m.rotor_saturation_fraction.push_back(0.0);
  }
  return m;
}

// The header and every row have one field per column whatever the rotor count (a header with
// four rotor columns over six-rotor rows was 42 fields under 36 headers), and rotor i's value
// sits under its own column.
TEST(RunsTable, HeaderAndRowsAgreeForFourSixAndEightRotors) {
  for (const int n : {4, 6, 8}) {
    const auto h = campaign::runs_header({"faults.0.loss"}, n);
    campaign::RunSpec r;
    r.values = {"0.5"};
    scenario::Scenario s;
    std::string row = campaign::format_row(r, s, metrics_of(n), n);
    row.pop_back();
    const auto f = text::split_csv(row);
    ASSERT_EQ(f.size(), h.size()) << n << " rotors";
    for (int i = 1; i <= n; ++i) {
      const auto c = std::find(h.begin(), h.end(), "rotor_speed_max_rpm_" + std::to_string(i));
      ASSERT_NE(c, h.end()) << i;
      EXPECT_EQ(f[static_cast<std::size_t>(c - h.begin())], std::to_string(1000 * i));
    }
    EXPECT_EQ(std::find(h.begin(), h.end(), "rotor_speed_max_rpm_" + std::to_string(n + 1)),
              h.end());
    std::string err = campaign::error_row(r, 1, n, "boom");
    err.pop_back();
    EXPECT_EQ(text::split_csv(err).size(), h.size());
  }
  // A four-rotor run in an eight-column table leaves rotors 5..8 empty; more rotors than
  // columns is refused, never a row longer than its header.
  campaign::RunSpec r;
  scenario::Scenario s;
  std::string row = campaign::format_row(r, s, metrics_of(4), 8);
  row.pop_back();
  const auto h = campaign::runs_header({}, 8);
  const auto f = text::split_csv(row);
  ASSERT_EQ(f.size(), h.size());
  EXPECT_EQ(f[static_cast<std::size_t>(std::find(h.begin(), h.end(), "rotor_speed_max_rpm_5") -
                                       h.begin())],
            "");
  EXPECT_THROW(campaign::format_row(r, s, metrics_of(6), 4), std::invalid_argument);
}

TEST(RunsTable, HeaderHasTheVariedKeysBetweenSeedAndTheMetrics) {
  const auto h = campaign::runs_header({"faults.0.loss"}, 4);
  ASSERT_GE(h.size(), 6u);
  EXPECT_EQ(h[0], "index");
  EXPECT_EQ(h[3], "seed");
  EXPECT_EQ(h[4], "faults.0.loss");
  EXPECT_EQ(h.back(), "message");
  EXPECT_EQ(h.size(), 4 + 1 + campaign::result_columns(4).size());
}

TEST(RunsTable, ErrorRowsHaveEveryColumn) {
  campaign::RunSpec r;
  r.index = 3;
  r.values = {"0.5", "true"};
  std::string row = campaign::error_row(r, 2, 4, "boom, \"bad\"\nsecond\x1b[31m line");
  row.pop_back();
  const auto f = text::split_csv(row);
  const auto h = campaign::runs_header({"a", "b"}, 4);
  ASSERT_EQ(f.size(), h.size());
  EXPECT_EQ(f[static_cast<std::size_t>(std::find(h.begin(), h.end(), "status") - h.begin())],
            "error");
  EXPECT_EQ(f.back(), "boom, \"bad\" second [31m line");
}

// A campaign of 3 runs with 2 seeds over one grid key: the layout the scans check rows against.
campaign::CampaignSpec two_point_campaign() {
  campaign::CampaignSpec c;
  c.seed = 7;
  c.seeds = 2;
  c.grid.push_back({"faults.0.loss", {"0.25", "0.5"}, 1});
  c.rotor_columns = 4;
  return c;
}

// The row run_spec implies for index i, with status `status`.
std::vector<std::string> row_for(const campaign::CampaignSpec& c, std::int64_t i,
                                 const std::string& status = "completed") {
  const campaign::RunSpec r = campaign::run_spec(c, i);
  std::vector<std::string> f = {std::to_string(i), std::to_string(r.point),
                                std::to_string(r.replicate), std::to_string(r.seed)};
  f.insert(f.end(), r.values.begin(), r.values.end());
  f.resize(campaign::runs_header(c).size());
  f[4 + r.values.size() + 3] = status;
  return f;
}

TEST(RunsTable, ScanKeepsCompleteRowsOnceAndSortRewritesByIndex) {
  TempDir d("runs_table");
  const campaign::CampaignSpec c = two_point_campaign();
  const auto path = d.path() / "runs.csv";
  const std::string head = text::join_csv(campaign::runs_header(c));
  const std::string r0 = text::join_csv(row_for(c, 0)), r1 = text::join_csv(row_for(c, 1)),
                    r2 = text::join_csv(row_for(c, 2));
  std::string extra = r1;
  extra.insert(extra.size() - 1, ",extra");
  std::string cut = r1;
  cut.pop_back();
  // Out of order, a repeated index, an index out of range, a wrong field count, a row cut short.
  write_file(path, head + r2 + r0 + r2 + "9,z\n" + extra + cut);
  std::vector<bool> done(4, false);
  std::size_t dropped = 0;
  std::vector<std::int64_t> repeated;
  std::vector<std::int64_t> kept;
  const auto n =
      campaign::scan_runs_file(path, c, &done, &dropped, &repeated,
                               [&](std::int64_t i, const std::string&) { kept.push_back(i); });
  EXPECT_EQ(n, 2);
  EXPECT_EQ(kept, (std::vector<std::int64_t>{2, 0}));
  EXPECT_EQ(dropped, 4u);
  EXPECT_EQ(repeated, (std::vector<std::int64_t>{2}));
  EXPECT_TRUE(done[0] && !done[1] && done[2]);

  write_file(path, head + r2 + r0 + r1);
  campaign::sort_runs_file(path);
  EXPECT_EQ(read_file(path), head + r0 + r1 + r2);
}

// Rows that contradict their index (another campaign's seed, a point or replicate that index
// does not have, another grid value, a padded index, an unknown status) are dropped, each
// with its reason; a CRLF row is kept without its CR.
TEST(RunsTable, ScanDropsRowsThatContradictTheirIndexAndStripsCr) {
  TempDir d("runs_table_index");
  const campaign::CampaignSpec c = two_point_campaign();
  const auto path = d.path() / "runs.csv";
  const std::string head = text::join_csv(campaign::runs_header(c));
  auto with = [&](std::int64_t i, std::size_t field, const std::string& v) {
    auto f = row_for(c, i);
    f[field] = v;
    return text::join_csv(f);
  };
  struct Case {
    std::string row, why;
  };
  const std::vector<Case> bad = {
      {with(1, 3, std::to_string(campaign::run_spec(c, 1).seed + 1)), "seed"},
      {with(1, 1, "99"), "point"},
      {with(1, 2, "0"), "replicate"},
      {with(1, 4, "0.75"), "faults.0.loss"},
      {"0" + text::join_csv(row_for(c, 1)), "canonical"},
      {text::join_csv(row_for(c, 1, "exploded")), "status"},
  };
  for (const auto& b : bad) {
    write_file(path, head + b.row);
    std::vector<bool> done(4, false);
    std::size_t dropped = 0;
    std::string why;
    const auto n = campaign::scan_runs_file(
        path, c, &done, &dropped, nullptr, [](std::int64_t, const std::string&) {}, &why);
    EXPECT_EQ(n, 0) << b.row;
    EXPECT_EQ(dropped, 1u) << b.row;
    EXPECT_NE(why.find(b.why), std::string::npos) << why;
  }
  std::string crlf = text::join_csv(row_for(c, 3));
  crlf.insert(crlf.size() - 1, "\r");
  std::string head_crlf = head;
  head_crlf.insert(head_crlf.size() - 1, "\r");
  write_file(path, head_crlf + crlf);
  std::vector<bool> done(4, false);
  std::size_t dropped = 0;
  std::string line;
  EXPECT_EQ(campaign::scan_runs_file(path, c, &done, &dropped, nullptr,
                                     [&](std::int64_t, const std::string& l) { line = l; }),
            1);
  EXPECT_EQ(line, text::join_csv(row_for(c, 3)));
}

TEST(RunsTable, ScanRejectsAnotherHeader) {
  TempDir d("runs_table_header");
  write_file(d.path() / "runs.csv", "index,y\n0,a\n");
  std::vector<bool> done(4, false);
  std::size_t dropped = 0;
  EXPECT_THROW(campaign::scan_runs_file(d.path() / "runs.csv", two_point_campaign(), &done,
                                        &dropped, nullptr, [](std::int64_t, const std::string&) {}),
               text::InputError);
}

// The character set of campaign names and values, and what a terminal line shows of the rest.
TEST(CampaignText, ControlCharactersAndBrokenUtf8AreNamedAndShownEscaped) {
  EXPECT_EQ(campaign::text_problem("rotor_loss \xc3\xa9t\xc3\xa9 [0, 1] <b>"), "");
  EXPECT_NE(campaign::text_problem("a\nb").find("control character at byte 2"), std::string::npos);
  EXPECT_NE(campaign::text_problem("a\x1b[31mred").find("control"), std::string::npos);
  EXPECT_NE(campaign::text_problem("x\x7f").find("control"), std::string::npos);
  EXPECT_NE(campaign::text_problem("x\xc2\x9b"
                                   "31m")
                .find("C1"),
            std::string::npos);
  EXPECT_NE(campaign::text_problem("x\xff").find("not UTF-8"), std::string::npos);
  EXPECT_NE(campaign::text_problem("x\xc3").find("not UTF-8"), std::string::npos);
  EXPECT_EQ(campaign::display_text("a\x1b[31mred\n\xc2\x9b"), "a\\x1b[31mred\\x0a\\u009b");
}

}  // namespace
}  // namespace rotorftc::testing
