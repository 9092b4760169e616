// plot_comparison across runs of the paper's experiment (healthy and several losses).
#include <gtest/gtest.h>

#include "report_test_util.hpp"
#include "rotorftc/report/plot.hpp"

namespace rotorftc::report {
namespace {

using namespace testing;

const std::vector<std::string> kComparisonFigures = {
    "compare_position_error", "compare_rotor1_speed", "compare_roll", "compare_yaw"};

// Runs "healthy" (no fault) and "loss20".."loss60" (onset 2 s), each its own directory.
RunList make_runs(const fs::path& root) {
  RunList runs;
  for (const std::string label : {"healthy", "20%", "40%", "50%", "60%"}) {
    const auto dir = root / (label == "healthy" ? label : "loss" + label.substr(0, 2));
    fs::create_directories(dir);
    const double scale = label == "healthy" ? 0.0 : std::stod(label.substr(0, 2)) / 100.0;
    write_log(dir, all_columns(), [scale](const std::string& c, double t) {
      if (c == "omega1_rpm" && t >= kFaultOnset) return 4000.0 + 3000.0 * scale;
      return signal(c, t);
    });
    write_metrics(dir, label, label == "healthy" ? "null" : "2.0");
    runs.emplace_back(label, dir);
  }
  return runs;
}

TEST(PlotComparison, WritesFourFiguresWithOneCurvePerRun) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  TempDir root("compare");
  const auto runs = make_runs(root.path());
  const auto out = root.path() / "comparison";
  PlotOptions o;
  const auto result = plot_comparison(runs, out, "helix", o);
  EXPECT_TRUE(result.ok()) << (result.errors.empty() ? "" : result.errors.front());
  for (const auto& name : kComparisonFigures) {
    const auto png = read_png_size(out / (name + ".png"));
    EXPECT_TRUE(png.valid) << name;
    EXPECT_EQ(png.width, 1200u);
    EXPECT_EQ(png.height, 800u);
    EXPECT_EQ(svg_problem(read_text(out / (name + ".svg"))), "") << name;
    const auto gp = read_text(out / (name + ".gp"));
    for (const auto& [label, dir] : runs) {
      EXPECT_NE(gp.find("title '" + label + "'"), std::string::npos) << name << " lacks " << label;
    }
    EXPECT_NE(gp.find("set label 1 'fault' at 2.0"), std::string::npos) << name;
  }
  for (std::size_t k = 1; k <= runs.size(); ++k) {
    EXPECT_TRUE(fs::exists(out / ("compare_run" + std::to_string(k) + ".csv")));
  }
  const auto rotor = read_text(out / "compare_rotor1_speed.gp");
  EXPECT_NE(rotor.find("'limit 6250 rpm'"), std::string::npos);
  EXPECT_NE(rotor.find("'helix: rotor 1 speed'"), std::string::npos);
}

TEST(PlotComparison, RunDataHoldTheRotorSpeedOfEachRun) {
  TempDir root("compare_data");
  const auto runs = make_runs(root.path());
  const auto out = root.path() / "cmp";
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  const auto result = plot_comparison(runs, out, "", o);
  EXPECT_FALSE(result.gnuplot_found);
  EXPECT_EQ(result.scripts.size(), kComparisonFigures.size());
  const auto loss60 = read_numeric_csv(out / "compare_run5.csv");
  const auto& t = loss60.at("t_s");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= kFaultOnset) {
      EXPECT_DOUBLE_EQ(loss60.at("omega1_rpm")[k], 4000.0 + 3000.0 * 0.6);
    }
  }
}

TEST(PlotComparison, RunWithoutReferenceIsLeftOutOfThePositionErrorWithAWarning) {
  TempDir root("compare_openloop");
  auto runs = make_runs(root.path());
  const auto replay = root.path() / "replay";
  fs::create_directories(replay);
  write_log(replay, plant_columns());
  runs.emplace_back("replay", replay);
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  const auto result = plot_comparison(runs, root.path() / "cmp", "", o);
  const auto gp = read_text(root.path() / "cmp" / "compare_position_error.gp");
  EXPECT_EQ(gp.find("'replay'"), std::string::npos);
  EXPECT_NE(read_text(root.path() / "cmp" / "compare_roll.gp").find("'replay'"), std::string::npos);
  bool warned = false;
  for (const auto& w : result.warnings) warned = warned || w.find("replay") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(PlotComparison, NoRunsIsAnError) {
  TempDir root("compare_none");
  EXPECT_THROW(plot_comparison({}, root.path(), "", PlotOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::report
