// runs.csv rows: CSV quoting round trip, scanning (incomplete and repeated rows dropped), sorting.
#include <gtest/gtest.h>

#include "cli_helpers.hpp"
#include "rotorftc/text/csv.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/text/error.hpp"

namespace rotorftc::testing {
namespace {

TEST(RunsTable, CsvFieldsWithCommasAndQuotesRoundTrip) {
  const std::vector<std::string> fields = {"1", "[0, 0, -2]", "say \"hi\"", "", "plain"};
  std::string line = io::join_csv(fields);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  EXPECT_EQ(io::split_csv(line), fields);
}

TEST(RunsTable, HeaderHasTheVariedKeysBetweenSeedAndTheMetrics) {
  const auto h = campaign::runs_header({"faults.0.loss"});
  ASSERT_GE(h.size(), 6u);
  EXPECT_EQ(h[0], "index");
  EXPECT_EQ(h[3], "seed");
  EXPECT_EQ(h[4], "faults.0.loss");
  EXPECT_EQ(h.back(), "message");
  EXPECT_EQ(h.size(), 4 + 1 + 3 + campaign::metric_columns().size());
}

TEST(RunsTable, ErrorRowsHaveEveryColumn) {
  campaign::RunSpec r;
  r.index = 3;
  r.values = {"0.5", "true"};
  std::string row = campaign::error_row(r, 2, "boom, \"bad\"\nsecond line");
  row.pop_back();
  const auto f = io::split_csv(row);
  const auto h = campaign::runs_header({"a", "b"});
  ASSERT_EQ(f.size(), h.size());
  EXPECT_EQ(f[static_cast<std::size_t>(std::find(h.begin(), h.end(), "status") - h.begin())],
            "error");
  EXPECT_EQ(f.back(), "boom, \"bad\" second line");
}

TEST(RunsTable, ScanKeepsCompleteRowsOnceAndSortRewritesByIndex) {
  TempDir d("runs_table");
  const std::vector<std::string> header = {"index", "x"};
  const auto path = d.path() / "runs.csv";
  // Out of order, a repeated index, an index out of range, a wrong field count, a row cut short.
  write_file(path, "index,x\n2,b\n0,a\n2,b\n9,z\n1,c,extra\n1,c");
  std::vector<bool> done(3, false);
  std::size_t dropped = 0;
  std::vector<std::int64_t> repeated;
  std::vector<std::int64_t> kept;
  const auto n =
      campaign::scan_runs_file(path, header, 3, &done, &dropped, &repeated,
                               [&](std::int64_t i, const std::string&) { kept.push_back(i); });
  EXPECT_EQ(n, 2);
  EXPECT_EQ(kept, (std::vector<std::int64_t>{2, 0}));
  EXPECT_EQ(dropped, 4u);
  EXPECT_EQ(repeated, (std::vector<std::int64_t>{2}));
  EXPECT_TRUE(done[0] && !done[1] && done[2]);

  write_file(path, "index,x\n2,b\n0,a\n1,c\n");
  campaign::sort_runs_file(path);
  EXPECT_EQ(read_file(path), "index,x\n0,a\n1,c\n2,b\n");
}

TEST(RunsTable, ScanRejectsAnotherHeader) {
  TempDir d("runs_table_header");
  write_file(d.path() / "runs.csv", "index,y\n0,a\n");
  std::vector<bool> done(1, false);
  std::size_t dropped = 0;
  EXPECT_THROW(campaign::scan_runs_file(d.path() / "runs.csv", {"index", "x"}, 1, &done, &dropped,
                                        nullptr, [](std::int64_t, const std::string&) {}),
               io::InputError);
}

}  // namespace
}  // namespace rotorftc::testing
