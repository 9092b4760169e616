// Reading log.csv: columns by name, and errors that name the file, the line and what was expected.
#include "rotorftc/report/log_table.hpp"

#include <gtest/gtest.h>

#include "report_test_util.hpp"
#include "rotorftc/report/plot.hpp"

namespace rotorftc::report {
namespace {

using namespace testing;

fs::path write_file(const fs::path& dir, const std::string& text) {
  const auto file = dir / "log.csv";
  std::ofstream(file) << text;
  return file;
}

std::string error_of(const fs::path& run_dir) {
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  try {
    plot_run(run_dir, o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LogTable, LooksColumnsUpByNameWhateverTheirOrder) {
  TempDir dir("names");
  write_file(dir.path(), "b,t_s,a\n1,0,-1.5e-05\n2,0.001,+3\n\n");
  const auto log = LogTable::read_csv(dir.path() / "log.csv");
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.require("t_s"), (std::vector<double>{0.0, 0.001}));
  EXPECT_EQ(log.require("a"), (std::vector<double>{-1.5e-05, 3.0}));
  EXPECT_EQ(log.column("missing"), nullptr);
}

TEST(LogTable, ReadsNanAndCrlfLines) {
  TempDir dir("nan");
  write_file(dir.path(), "t_s,x\r\n0,nan\r\n1,2\r\n");
  const auto log = LogTable::read_csv(dir.path() / "log.csv");
  EXPECT_TRUE(std::isnan(log.require("x")[0]));
  EXPECT_EQ(log.require("x")[1], 2.0);
}

TEST(LogTableErrors, MissingLogNamesTheFile) {
  TempDir dir("missing");
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find((dir.path() / "log.csv").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST(LogTableErrors, EmptyFileNamesTheFileAndLine) {
  TempDir dir("empty");
  write_file(dir.path(), "");
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find((dir.path() / "log.csv").string() + " line 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a header"), std::string::npos) << msg;
}

TEST(LogTableErrors, HeaderWithoutRowsSaysRowsWereExpected) {
  TempDir dir("header_only");
  write_file(dir.path(), "t_s,x_m\n");
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no data rows"), std::string::npos) << msg;
}

TEST(LogTableErrors, NoTimeColumnNamesTheFileAndTheHeaderLine) {
  TempDir dir("no_t");
  write_file(dir.path(), "time,x_m\n0,1\n");
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find((dir.path() / "log.csv").string() + " line 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'t_s'"), std::string::npos) << msg;
}

TEST(LogTableErrors, NonNumericFieldNamesLineColumnAndValue) {
  TempDir dir("nonnumeric");
  write_file(dir.path(), "t_s,x_m\n0,1\n0.1,2\n0.2,abc\n");
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find((dir.path() / "log.csv").string() + " line 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number, got 'abc'"), std::string::npos) << msg;
}

TEST(LogTableErrors, ShortRowNamesTheExpectedFieldCount) {
  TempDir dir("short");
  write_file(dir.path(), "t_s,x_m,y_m\n0,1,2\n0.1,2\n");
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 2"), std::string::npos) << msg;
}

TEST(LogTableErrors, InvalidMetricsJsonNamesTheFile) {
  TempDir dir("badjson");
  write_log(dir.path(), all_columns());
  std::ofstream(dir.path() / "metrics.json") << "{\"fault_onset_s\": ";
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find((dir.path() / "metrics.json").string()), std::string::npos) << msg;
}

TEST(LogTableErrors, WrongTypeInMetricsNamesTheKey) {
  TempDir dir("badtype");
  write_log(dir.path(), all_columns());
  std::ofstream(dir.path() / "metrics.json") << "{\"fault_onset_s\": \"soon\"}";
  const auto msg = error_of(dir.path());
  EXPECT_NE(msg.find("fault_onset_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find((dir.path() / "metrics.json").string()), std::string::npos) << msg;
}

}  // namespace
}  // namespace rotorftc::report
