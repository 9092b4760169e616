// plot_run on a synthetic run directory: which figures exist, that the images are valid, that the
// scripts rerun, and what happens without gnuplot.
#include "rotorftc/report/plot.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>
#include <set>

#include "report_test_util.hpp"

namespace rotorftc::report {
namespace {

using namespace testing;

const std::vector<std::string> kClosedLoopFigures = {"rates",          "euler",         "rotors",
                                                     "moments",        "position",      "path3d",
                                                     "position_error", "effectiveness", "adaptive"};
const std::vector<std::string> kTimeFigures = {"rates",         "euler",    "rotors",
                                               "moments",       "position", "position_error",
                                               "effectiveness", "adaptive"};
constexpr int kWidth = 900;  // a size other than the default, to prove it is honoured
constexpr int kHeight = 600;

PlotOptions small_options() {
  PlotOptions o;
  o.width_px = kWidth;
  o.height_px = kHeight;
  return o;
}

void expect_figure_files(const fs::path& fig_dir, const std::string& name) {
  EXPECT_TRUE(fs::exists(fig_dir / (name + ".gp"))) << name;
  EXPECT_TRUE(fs::exists(fig_dir / (name + ".csv"))) << name;
  const auto png = read_png_size(fig_dir / (name + ".png"));
  EXPECT_TRUE(png.valid) << name << ".png is not a PNG";
  EXPECT_EQ(png.width, static_cast<std::uint32_t>(kWidth)) << name;
  EXPECT_EQ(png.height, static_cast<std::uint32_t>(kHeight)) << name;
  const auto svg = read_text(fig_dir / (name + ".svg"));
  EXPECT_EQ(svg_problem(svg), "") << name << ".svg";
}

class PlotRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  }
};

TEST_F(PlotRunTest, WritesEveryFigureAsValidPngSvgAndScriptForAClosedLoopRun) {
  TempDir dir("full");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix_loss40", "2.0");
  const auto result = plot_run(dir.path(), small_options());
  EXPECT_TRUE(result.ok()) << (result.errors.empty() ? "" : result.errors.front());
  EXPECT_TRUE(result.gnuplot_found);
  for (const auto& name : kClosedLoopFigures) expect_figure_files(dir.path() / "figures", name);
  EXPECT_EQ(result.figures.size(), 2 * kClosedLoopFigures.size());
  EXPECT_EQ(result.scripts.size(), kClosedLoopFigures.size());
  // Calm air: no wind figure.
  EXPECT_FALSE(fs::exists(dir.path() / "figures" / "wind.gp"));
  for (const auto& w : result.warnings) ADD_FAILURE() << "unexpected warning: " << w;
}

TEST_F(PlotRunTest, WritesNothingOutsideTheFiguresFolder) {
  TempDir dir("outside");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  const auto result = plot_run(dir.path(), small_options());
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(dir.path())) top.insert(e.path().filename().string());
  EXPECT_EQ(top, (std::set<std::string>{"figures", "log.csv", "metrics.json"}));
  for (const auto& f : result.figures)
    EXPECT_EQ(f.parent_path(), fs::absolute(dir.path() / "figures"));
  for (const auto& f : result.scripts)
    EXPECT_EQ(f.parent_path(), fs::absolute(dir.path() / "figures"));
}

TEST_F(PlotRunTest, OpenLoopLogSkipsControllerFiguresAndStillPlotsThePlant) {
  TempDir dir("openloop");
  write_log(dir.path(), plant_columns());
  write_metrics(dir.path(), "replay", "null");
  const auto result = plot_run(dir.path(), small_options());
  EXPECT_TRUE(result.ok());
  const auto figs = dir.path() / "figures";
  for (const auto& name : {"rates", "euler", "rotors", "moments", "position", "path3d"}) {
    expect_figure_files(figs, name);
  }
  EXPECT_FALSE(fs::exists(figs / "adaptive.gp"));
  EXPECT_FALSE(fs::exists(figs / "position_error.gp"));
  EXPECT_FALSE(fs::exists(figs / "adaptive.png"));
  // No command curves and no reference path; no fault mark for a null onset.
  EXPECT_EQ(read_text(figs / "rates.gp").find("title 'p command'"), std::string::npos);
  EXPECT_EQ(read_text(figs / "path3d.gp").find("title 'reference'"), std::string::npos);
  EXPECT_EQ(read_text(figs / "rates.gp").find("'fault'"), std::string::npos);
}

TEST_F(PlotRunTest, MarksTheFaultOnsetOnEveryTimeFigure) {
  TempDir dir("fault");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  plot_run(dir.path(), small_options());
  for (const auto& name : kTimeFigures) {
    const auto gp = read_text(dir.path() / "figures" / (name + ".gp"));
    EXPECT_NE(gp.find("set arrow 1 from 2.0, graph 0 to 2.0, graph 1"), std::string::npos) << name;
    EXPECT_NE(gp.find("set label 1 'fault' at 2.0"), std::string::npos) << name;
  }
  EXPECT_NE(read_text(dir.path() / "figures" / "path3d.gp").find("'fault' at"), std::string::npos);
}

TEST_F(PlotRunTest, TitlesCarryTheScenarioAndAxesCarryUnits) {
  TempDir dir("titles");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix_loss40", "2.0");
  plot_run(dir.path(), small_options());
  const auto figs = dir.path() / "figures";
  EXPECT_NE(read_text(figs / "rates.gp").find("'helix_loss40: body rates'"), std::string::npos);
  EXPECT_NE(read_text(figs / "rates.gp").find("(deg/s)"), std::string::npos);
  EXPECT_NE(read_text(figs / "euler.gp").find("roll phi (deg)"), std::string::npos);
  EXPECT_NE(read_text(figs / "rotors.gp").find("(rpm)"), std::string::npos);
  EXPECT_NE(read_text(figs / "position.gp").find("altitude -z (m)"), std::string::npos);
  EXPECT_NE(read_text(figs / "path3d.gp").find("altitude -z (m)"), std::string::npos);
  for (const auto& name : kTimeFigures) {
    EXPECT_NE(read_text(figs / (name + ".gp")).find("time t (s)"), std::string::npos) << name;
  }
}

TEST_F(PlotRunTest, DrawsActuatorLimitsFromMetrics) {
  TempDir dir("limits");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  plot_run(dir.path(), small_options());
  const auto rotors = read_text(dir.path() / "figures" / "rotors.gp");
  EXPECT_NE(rotors.find("6250.0 with lines ls 9 title 'limit 6250 rpm'"), std::string::npos);
  const auto moments = read_text(dir.path() / "figures" / "moments.gp");
  EXPECT_NE(moments.find("31.56 with lines ls 9"), std::string::npos);
  EXPECT_NE(moments.find("1.917 with lines ls 9"), std::string::npos);
  EXPECT_NE(moments.find("-1.917 with lines ls 9"), std::string::npos);
  EXPECT_NE(moments.find("0.3266 with lines ls 9"), std::string::npos);
  EXPECT_NE(moments.find("-0.3266 with lines ls 9"), std::string::npos);
}

TEST_F(PlotRunTest, WithoutMetricsTitlesWithTheDirectoryNameAndDrawsNoLimitsOrMarks) {
  TempDir parent("nometrics");
  const auto dir = parent.path() / "my_run";
  fs::create_directories(dir);
  write_log(dir, all_columns());
  const auto result = plot_run(dir, small_options());
  EXPECT_TRUE(result.ok());
  const auto rotors = read_text(dir / "figures" / "rotors.gp");
  EXPECT_NE(rotors.find("'my_run: rotor speeds'"), std::string::npos);
  EXPECT_EQ(rotors.find("title 'limit"), std::string::npos);
  EXPECT_EQ(rotors.find("set arrow"), std::string::npos);
}

TEST_F(PlotRunTest, DataFilesHoldTheLoggedValuesInThePlottedUnits) {
  TempDir dir("units");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  plot_run(dir.path(), small_options());
  const auto rates = read_numeric_csv(dir.path() / "figures" / "rates.csv");
  const auto& t = rates.at("t_s");
  ASSERT_EQ(t.size(), rates.at("p_degps").size());
  ASSERT_GT(t.size(), 100u);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(rates.at("p_degps")[k], signal("p_radps", t[k]) * 180.0 / std::numbers::pi, 1e-9);
  }
  const auto pos = read_numeric_csv(dir.path() / "figures" / "position.csv");
  for (std::size_t k = 0; k < pos.at("t_s").size(); ++k) {
    EXPECT_NEAR(pos.at("altitude_m")[k], -signal("z_m", pos.at("t_s")[k]), 1e-12);
  }
  const auto err = read_numeric_csv(dir.path() / "figures" / "position_error.csv");
  for (std::size_t k = 0; k < err.at("t_s").size(); ++k) {
    const double tk = err.at("t_s")[k];
    const double dx = signal("x_m", tk) - signal("x_ref_m", tk);
    const double dy = signal("y_m", tk) - signal("y_ref_m", tk);
    const double dz = signal("z_m", tk) - signal("z_ref_m", tk);
    EXPECT_NEAR(err.at("e_norm_m")[k], std::sqrt(dx * dx + dy * dy + dz * dz), 1e-12);
    EXPECT_NEAR(err.at("e_altitude_m")[k], -dz, 1e-12);
  }
}

TEST_F(PlotRunTest, DecimatesLongLogsToMaxPointsKeepingFirstAndLastRows) {
  TempDir dir("decimate");
  write_log(dir.path(), all_columns());
  auto options = small_options();
  options.max_points = 50;
  plot_run(dir.path(), options);
  const auto rates = read_numeric_csv(dir.path() / "figures" / "rates.csv");
  const auto& t = rates.at("t_s");
  EXPECT_LE(t.size(), 51u);
  EXPECT_GE(t.size(), 40u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), kDuration, 1e-12);
}

TEST_F(PlotRunTest, WindFigureAppearsOnlyWhenThereIsWind) {
  TempDir dir("wind");
  write_log(dir.path(), all_columns(), [](const std::string& c, double t) {
    return c == "wind_n_mps" ? 3.0 + std::sin(t) : signal(c, t);
  });
  const auto result = plot_run(dir.path(), small_options());
  EXPECT_TRUE(result.ok());
  expect_figure_files(dir.path() / "figures", "wind");
}

TEST_F(PlotRunTest, ScriptsRerunFromAnyWorkingDirectoryAfterTheFolderMoves) {
  TempDir dir("rerun");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  plot_run(dir.path(), small_options());
  // Move the figures elsewhere: the scripts find their data beside themselves, not at the old path.
  const auto moved = dir.path() / "elsewhere" / "figs";
  fs::create_directories(moved.parent_path());
  fs::rename(dir.path() / "figures", moved);
  fs::remove(moved / "rates.png");
  fs::remove(moved / "rates.svg");
  const auto exe = find_executable(gnuplot_command(""));
  ASSERT_TRUE(exe);
  const auto run = run_gnuplot(*exe, moved / "rates.gp");  // cwd is the test's, not the script's
  EXPECT_TRUE(run.ok()) << run.stderr_text;
  EXPECT_TRUE(read_png_size(moved / "rates.png").valid);
  EXPECT_EQ(svg_problem(read_text(moved / "rates.svg")), "");
}

TEST_F(PlotRunTest, QuotesNamesSoTheyCannotInjectGnuplotCommands) {
  TempDir dir("quoting");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "pilot's helix'; system 'touch INJECTED", "2.0");
  const auto result = plot_run(dir.path(), small_options());
  EXPECT_TRUE(result.ok()) << (result.errors.empty() ? "" : result.errors.front());
  EXPECT_NE(read_text(dir.path() / "figures" / "rates.gp")
                .find("'pilot''s helix''; system ''touch INJECTED: body rates'"),
            std::string::npos);
  EXPECT_FALSE(fs::exists("INJECTED"));
  EXPECT_FALSE(fs::exists(dir.path() / "figures" / "INJECTED"));
  expect_figure_files(dir.path() / "figures", "rates");
}

TEST_F(PlotRunTest, EffectivenessFigureShowsOneMinusTheLossOfEveryRotor) {
  TempDir dir("effectiveness");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  plot_run(dir.path(), small_options());
  const auto figs = dir.path() / "figures";
  const auto gp = read_text(figs / "effectiveness.gp");
  for (const char* title : {"'rotor 1'", "'rotor 2'", "'rotor 3'", "'rotor 4'"})
    EXPECT_NE(gp.find(title), std::string::npos) << title;
  EXPECT_NE(gp.find("rotor effectiveness 1 - f (1)"), std::string::npos);
  const auto csv = read_text(figs / "effectiveness.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t_s,effectiveness1,effectiveness2,effectiveness3,effectiveness4");
  const auto last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NE(last.find(",0.6,1,1,1\n"), std::string::npos) << last;  // 40% loss on rotor 1
}

TEST_F(PlotRunTest, AdaptiveEstimatesHaveUnits) {
  TempDir dir("adaptive_units");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  plot_run(dir.path(), small_options());
  const auto gp = read_text(dir.path() / "figures" / "adaptive.gp");
  EXPECT_NE(gp.find("theta_hat (1/s)"), std::string::npos);
  EXPECT_NE(gp.find("sigma_hat (rad/s^2)"), std::string::npos);
  EXPECT_NE(gp.find("omega_hat (1)"), std::string::npos);
}

TEST(PlotRunWithoutGnuplot, WritesDataAndScriptsAndSaysGnuplotIsNotFound) {
  TempDir dir("nognuplot");
  write_log(dir.path(), all_columns());
  write_metrics(dir.path(), "helix", "2.0");
  auto options = small_options();
  options.gnuplot = (dir.path() / "no" / "such" / "gnuplot").string();
  const auto result = plot_run(dir.path(), options);
  EXPECT_FALSE(result.gnuplot_found);
  EXPECT_FALSE(result.ok());
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_NE(result.errors.front().find(
                "gnuplot not found: install it with `sudo apt-get install gnuplot-nox`"),
            std::string::npos);
  EXPECT_TRUE(result.figures.empty());
  for (const auto& name : kClosedLoopFigures) {
    EXPECT_TRUE(fs::exists(dir.path() / "figures" / (name + ".gp"))) << name;
    EXPECT_TRUE(fs::exists(dir.path() / "figures" / (name + ".csv"))) << name;
    EXPECT_FALSE(fs::exists(dir.path() / "figures" / (name + ".png"))) << name;
  }
}

TEST(PlotRunWithoutGnuplot, MarksADivergenceAndWarnsOfAnOnsetOutsideTheLog) {
  TempDir dir("diverged");
  write_log(dir.path(), all_columns());
  std::ofstream(dir.path() / "metrics.json")
      << R"({"status": "diverged", "status_time_s": 3.5, "fault_onset_s": 99, "scenario": "s"})";
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  const auto result = plot_run(dir.path(), o);
  const auto gp = read_text(dir.path() / "figures" / "euler.gp");
  EXPECT_NE(gp.find("set label 1 'diverged' at 3.5"), std::string::npos);
  EXPECT_EQ(gp.find("'fault'"), std::string::npos);
  bool warned = false;
  for (const auto& w : result.warnings)
    warned = warned || w.find("fault at t = 99 s") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(PlotRunWithoutGnuplot, EnvironmentVariableNamesTheExecutableWhenNoOptionIsGiven) {
  TempDir dir("envvar");
  write_log(dir.path(), all_columns());
  const auto missing = (dir.path() / "missing-gnuplot").string();
  ::setenv(kGnuplotEnvVar, missing.c_str(), 1);
  const auto result = plot_run(dir.path(), small_options());
  ::unsetenv(kGnuplotEnvVar);
  EXPECT_FALSE(result.gnuplot_found);
  ASSERT_FALSE(result.errors.empty());
  EXPECT_NE(result.errors.front().find(missing), std::string::npos);
}

TEST(PlotRunWithoutGnuplot, AFailingGnuplotIsReportedWithTheScriptName) {
  TempDir dir("fakegnuplot");
  write_log(dir.path(), all_columns());
  // A stand-in gnuplot that fails the way gnuplot does: message on stderr, exit 1.
  const auto fake = dir.path() / "fake gnuplot";
  {
    std::ofstream out(fake);
    out << "#!/bin/sh\necho \"\\\"$1\\\" line 3: boom\" >&2\nexit 1\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  auto options = small_options();
  options.gnuplot = fake.string();
  const auto result = plot_run(dir.path(), options);
  EXPECT_TRUE(result.gnuplot_found);
  ASSERT_FALSE(result.errors.empty());
  EXPECT_NE(result.errors.front().find("rates.gp"), std::string::npos) << result.errors.front();
  EXPECT_NE(result.errors.front().find("line 3: boom"), std::string::npos) << result.errors.front();
  EXPECT_NE(result.errors.front().find("exit 1"), std::string::npos) << result.errors.front();
}

TEST(PlotOptions, RejectsNonPositiveSizeAndNoFormat) {
  PlotOptions o;
  o.width_px = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = PlotOptions{};
  o.png = false;
  o.svg = false;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::report
