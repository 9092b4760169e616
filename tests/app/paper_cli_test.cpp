// The run and paper commands end to end: figure files, summary tables against the metrics files,
// and output directories that are never overwritten without --force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "../report/report_test_util.hpp"
#include "cli_helpers.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;
constexpr std::uint32_t kWidthPx = 1200, kHeightPx = 800;  // report::PlotOptions defaults
const char* kRunFigures[] = {"rates",  "euler",          "rotors",  "moments",
                             "path3d", "position_error", "adaptive"};

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

void expect_valid_figure(const fs::path& stem) {
  const auto png = report::testing::read_png_size(stem.string() + ".png");
  EXPECT_TRUE(png.valid) << stem;
  EXPECT_EQ(png.width, kWidthPx) << stem;
  EXPECT_EQ(png.height, kHeightPx) << stem;
  EXPECT_EQ(report::testing::svg_problem(read_file(stem.string() + ".svg")), "") << stem;
  EXPECT_TRUE(fs::exists(stem.string() + ".gp")) << stem;
}

const std::string kShortFault =
    " --set duration_s=3 --set faults.0.loss=0.3 --set faults.0.t_start_s=1 ";

TEST(RunCli, WritesLogMetricsScenarioAndEveryFigure) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("run_figs");
  const CliResult r = run_cli("run" + kShortFault + "--out " + d / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"log.csv", "metrics.json", "scenario.yaml"})
    EXPECT_TRUE(fs::exists(d.path() / "out" / f)) << f;
  for (const char* f : kRunFigures) expect_valid_figure(d.path() / "out" / "figures" / f);
}

// A hexarotor's figures draw its six rotors: one speed panel each, and six effectiveness curves.
TEST(RunCli, HexarotorFiguresHaveAPanelForEachOfItsSixRotors) {
  TempDir d("run_hexa_figs");
  const CliResult r = run_cli("run" + kShortFault + "--set vehicle=" + ROTORFTC_SOURCE_DIR +
                              "/vehicles/hexa_x.yaml --out " + d / "out");
  ASSERT_LE(r.exit_code, 1) << r.output;  // figures are written whether or not gnuplot runs
  const fs::path figs = d.path() / "out" / "figures";
  const std::string gp = read_file(figs / "rotors.gp");
  for (int i = 1; i <= 6; ++i)
    EXPECT_NE(gp.find("rotor " + std::to_string(i) + " (rpm)"), std::string::npos) << i;
  EXPECT_EQ(gp.find("rotor 7 (rpm)"), std::string::npos);
  const std::string csv = read_file(figs / "rotors.csv");
  EXPECT_NE(csv.substr(0, csv.find('\n')).find("omega6_cmd_rpm"), std::string::npos);
  const std::string eff = read_file(figs / "effectiveness.csv");
  EXPECT_NE(eff.substr(0, eff.find('\n')).find("effectiveness6"), std::string::npos);
}

TEST(RunCli, WithoutGnuplotKeepsTheDataAndSaysHowToInstallIt) {
  TempDir d("run_nognuplot");
  ::setenv("ROTORFTC_GNUPLOT", "/nonexistent/gnuplot", 1);  // inherited by the child process
  const std::string out = run_cli("run" + kShortFault + "--out " + d / "out2").output;
  ::unsetenv("ROTORFTC_GNUPLOT");
  EXPECT_NE(out.find("gnuplot"), std::string::npos) << out;
  EXPECT_NE(out.find("apt-get install"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(d.path() / "out2" / "log.csv"));
  EXPECT_TRUE(fs::exists(d.path() / "out2" / "metrics.json"));
  EXPECT_TRUE(fs::exists(d.path() / "out2" / "figures" / "rotors.gp"));  // scripts kept for later
}

TEST(RunCli, MetricsOnlyWhenTheLogIsOff) {
  TempDir d("run_nolog");
  const CliResult r = run_cli("run" + kShortFault + "--set log.rate_hz=0 --out " + d / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d.path() / "out" / "metrics.json"));
  EXPECT_FALSE(fs::exists(d.path() / "out" / "log.csv"));
}

TEST(RunCli, BadScenarioNamesFileLineAndKey) {
  TempDir d("run_bad");
  write_file(d / "bad.yaml", "name: x\nfaults:\n  - {rotor: 7, loss: 0.2}\n");
  const CliResult r = run_cli("run " + d / "bad.yaml" + " --out " + d / "out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("faults.0.rotor = 7"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d.path() / "out"));
}

// A small "paper" folder: one faulty scenario, flown in the 4 variants.
void write_small_paper(const TempDir& d) {
  fs::create_directories(d.path() / "paper");
  write_file(d.path() / "paper" / "fault30.yaml",
             "name: fault30\nduration_s: 3\nfaults:\n  - {rotor: 1, loss: 0.3, t_start_s: 1}\n");
}

double as_double(std::string_view s) { return std::stod(std::string(s)); }

TEST(PaperCli, WritesRunsComparisonsAndASummaryThatMatchesTheMetricsFiles) {
  TempDir d("paper_ok");
  write_small_paper(d);
  const std::string args = "paper --scenarios " + d / "paper" + " --jobs 2 --out " + d / "out" +
                           (have_gnuplot() ? "" : " --no-plot");
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4/4] "), std::string::npos) << "progress lines: " << r.output;
  const std::vector<std::string> names = {"fault30_calm_mrac", "fault30_calm_indi",
                                          "fault30_turbulent_mrac", "fault30_turbulent_indi"};
  // summary.csv: header + one row per run, values equal to each metrics.json.
  std::istringstream csv(read_file(d.path() / "out" / "summary.csv"));
  std::string header_line, line;
  std::getline(csv, header_line);
  const std::vector<std::string_view> header = text::split(header_line, ',');
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string_view> cells = text::split(line, ',');
    ASSERT_EQ(cells.size(), header.size());
    const std::string name(cells[0]);
    EXPECT_EQ(name, names[static_cast<std::size_t>(rows)]);
    const auto metrics =
        nlohmann::json::parse(read_file(d.path() / "out" / "runs" / name / "metrics.json"));
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == "position_rmse_m" || header[c] == "position_rmse_after_fault_m" ||
          header[c] == "attitude_rmse_rad") {
        EXPECT_EQ(as_double(cells[c]), metrics[std::string(header[c])].get<double>())
            << name << " " << header[c];
      }
      if (header[c] == "rotor_speed_max_rpm_1") {
        EXPECT_EQ(as_double(cells[c]), metrics["rotor_speed_max_rpm"][0].get<double>()) << name;
      }
      if (header[c] == "status") {
        EXPECT_EQ(cells[c], metrics["status"].get<std::string>()) << name;
      }
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_NE(read_file(d.path() / "out" / "summary.md").find("fault30_turbulent_indi"),
            std::string::npos);
  if (have_gnuplot()) {
    for (const char* g : {"calm_mrac", "calm_indi", "turbulent_mrac", "turbulent_indi"})
      for (const char* f :
           {"compare_position_error", "compare_rotor1_speed", "compare_roll", "compare_yaw"})
        expect_valid_figure(d.path() / "out" / "comparison" / g / f);
    expect_valid_figure(d.path() / "out" / "runs" / "fault30_calm_mrac" / "figures" / "rotors");
  }
}

// --seeds N flies every run with the scenario's seed and the next N - 1: seeds.csv has a row per
// flight, each seed's row equals a separate `rotorftc run --set seed=k`, turbulence makes the
// seeds differ, and summary.md reports the mean and range of those rows.
TEST(PaperCli, SeedsFlyEveryRunOverConsecutiveSeedsAndTheSummaryIsTheirStatistic) {
  TempDir d("paper_seeds");
  write_small_paper(d);
  const CliResult r = run_cli("paper --no-plot --seeds 3 --scenarios " + d / "paper" +
                              " --jobs 2 --out " + d / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream csv(read_file(d.path() / "out" / "seeds.csv"));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string_view> header = text::split(line, ',');
  auto column = [&](std::string_view name) {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return c;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t c_run = column("run"), c_seed = column("seed"),
                    c_rmse = column("position_rmse_m");
  std::map<std::string, std::vector<double>> rmse;  // run -> RMSE by seed 1, 2, 3
  while (std::getline(csv, line)) {
    const std::vector<std::string_view> cells = text::split(line, ',');
    ASSERT_EQ(cells.size(), header.size()) << line;
    const std::string run(cells[c_run]);
    EXPECT_EQ(std::stoi(std::string(cells[c_seed])), static_cast<int>(rmse[run].size()) + 1)
        << line;
    rmse[run].push_back(as_double(cells[c_rmse]));
  }
  ASSERT_EQ(rmse.size(), 4u);
  for (const auto& [run, values] : rmse) ASSERT_EQ(values.size(), 3u) << run;

  // Seed 3 of the turbulent INDI + MRAC run, flown on its own by `rotorftc run`.
  const CliResult alone =
      run_cli("run " + (d.path() / "paper" / "fault30.yaml").string() +
              " --no-plot --set wind.dryden.enabled=true --set seed=3 --out " + d / "alone");
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const auto m = nlohmann::json::parse(read_file(d.path() / "alone" / "metrics.json"));
  EXPECT_EQ(rmse["fault30_turbulent_mrac"][2], m["position_rmse_m"].get<double>());
  // Seed 1 is the flight whose directory is under runs/.
  const auto first = nlohmann::json::parse(
      read_file(d.path() / "out" / "runs" / "fault30_turbulent_mrac" / "metrics.json"));
  EXPECT_EQ(rmse["fault30_turbulent_mrac"][0], first["position_rmse_m"].get<double>());
  // Turbulence differs between seeds.
  const auto& t = rmse["fault30_turbulent_indi"];
  EXPECT_NE(t[0], t[1]);
  EXPECT_NE(t[1], t[2]);

  // summary.md: "3/3 completed" and the mean [min, max] of the rows, to the table's 4 decimals.
  const std::string md = read_file(d.path() / "out" / "summary.md");
  const std::size_t row = md.find("| fault30_turbulent_indi |");
  ASSERT_NE(row, std::string::npos) << md;
  const std::string table_row = md.substr(row, md.find('\n', row) - row);
  EXPECT_NE(table_row.find("3/3 completed"), std::string::npos) << table_row;
  auto fixed4 = [](double v) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(4) << v;
    return os.str();
  };
  const double mean = (t[0] + t[1] + t[2]) / 3.0;
  const std::string expected = fixed4(mean) + " [" + fixed4(*std::min_element(t.begin(), t.end())) +
                               ", " + fixed4(*std::max_element(t.begin(), t.end())) + "]";
  EXPECT_NE(table_row.find(expected), std::string::npos) << table_row << "\nexpected " << expected;
}

TEST(PaperCli, RejectsZeroSeedsAsUsage) {
  TempDir d("paper_seeds0");
  write_small_paper(d);
  const CliResult r =
      run_cli("paper --no-plot --seeds 0 --scenarios " + d / "paper" + " --out " + d / "out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--seeds"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d.path() / "out"));
}

TEST(PaperCli, RefusesAnExistingDirectoryWithoutForceAndLosesNothing) {
  TempDir d("paper_force");
  write_small_paper(d);
  fs::create_directories(d.path() / "out");
  write_file(d.path() / "out" / "summary.md", "my notes");
  const CliResult r = run_cli("paper --no-plot --scenarios " + d / "paper" + " --out " + d / "out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(d.path() / "out" / "summary.md"), "my notes");
  EXPECT_FALSE(fs::exists(d.path() / "out" / "runs"));
}

TEST(PaperCli, RejectsABadScenarioBeforeAnyRun) {
  TempDir d("paper_bad");
  write_small_paper(d);
  write_file(d.path() / "paper" / "broken.yaml", "duration_s: -4\n");
  const CliResult r = run_cli("paper --no-plot --scenarios " + d / "paper" + " --out " + d / "out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.yaml:1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d.path() / "out"));
}

}  // namespace
}  // namespace rotorftc::testing

namespace rotorftc::testing {
namespace {

// A scenario file's name becomes a run's name in summary.md: Markdown and HTML in it are escaped
// in every table (the key table cmd_paper writes and the table of every metric), so a renderer
// shows the name and creates no element from it.
TEST(PaperCli, ScenarioNamesWithMarkupAreEscapedInTheSummary) {
  TempDir d("paper_markup");
  fs::create_directories(d.path() / "paper");
  write_file(d.path() / "paper" / "f*[a](javascript:x)<b>.yaml",
             "name: m\nduration_s: 2\nfaults:\n  - {rotor: 1, loss: 0.3, t_start_s: 1}\n");
  const CliResult r =
      run_cli("paper --scenarios " + d / "paper" + " --seeds 1 --no-plot --out " + d / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = read_file(d.path() / "out" / "summary.md");
  EXPECT_EQ(md.find("<b>"), std::string::npos) << md;
  EXPECT_EQ(md.find("[a](javascript"), std::string::npos) << md;
  EXPECT_NE(md.find("\\<b\\>"), std::string::npos) << md;
}

}  // namespace
}  // namespace rotorftc::testing
