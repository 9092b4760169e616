// rotorftc plot --style paper end to end: vector PDFs at the journal column widths, 8 pt text,
// human titles from the scenario, the effectiveness figure, and the crash marker on a crashed run
// in both styles.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

// The page width of a PDF's first /MediaBox [x0 y0 x1 y1], in points (-1 when there is none).
// (Parsed by hand: GCC 12's -Wmaybe-uninitialized fires inside libstdc++'s <regex> at -O1, which
// the sanitizer build uses with -Werror.)
double media_box_width(const std::string& pdf) {
  const auto at = pdf.find("/MediaBox");
  if (at == std::string::npos) return -1.0;
  const auto open = pdf.find('[', at);
  if (open == std::string::npos) return -1.0;
  std::istringstream in(pdf.substr(open + 1, 200));
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (!(in >> x0 >> y0 >> x1 >> y1)) return -1.0;
  return x1 - x0;
}

// The printed font size the script sets (font_pt = N), -1 when absent.
double script_font_pt(const std::string& gp) {
  const std::string key = "exists(\"font_pt\")) font_pt = ";
  const auto at = gp.find(key);
  if (at == std::string::npos) return -1.0;
  std::istringstream in(gp.substr(at + key.size(), 32));
  double v = -1.0;
  return (in >> v) ? v : -1.0;
}

// A 3 s flight of the paper's fault scenario with `sets`, no figures yet.
void fly(const TempDir& d, const std::string& name, const std::string& sets) {
  const std::string scenario = std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/fault20.yaml";
  const CliResult r = run_cli("run " + scenario + " --set duration_s=3 " + sets + " --out " +
                              d / name + " --no-plot");
  ASSERT_TRUE(fs::exists(d.path() / name / "log.csv")) << r.output;
}

TEST(PlotStyleCli, PaperStyleWritesSingleColumnPdfsWithEightPointTextAndHumanTitles) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_paper");
  fly(d, "run", "--set faults.0.loss=0.4 --set faults.0.t_start_s=1");
  const CliResult r = run_cli("plot " + d / "run" + " --style paper --width single");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path figs = d.path() / "run" / "figures" / "paper";
  for (const char* name : {"rates", "euler", "rotors", "moments", "position", "path3d",
                           "position_error", "effectiveness", "adaptive"}) {
    const std::string pdf = read_file(figs / (std::string(name) + "_single.pdf"));
    ASSERT_FALSE(pdf.empty()) << name << ": no PDF\n" << r.output;
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u) << name << " is not a PDF";
    EXPECT_NEAR(media_box_width(pdf), 252.0, 0.5) << name << ": not 3.5 in wide";
    EXPECT_FALSE(fs::exists(figs / (std::string(name) + "_double.pdf"))) << name;
    const std::string gp = read_file(figs / (std::string(name) + ".gp"));
    EXPECT_GE(script_font_pt(gp), 8.0) << name;
    EXPECT_NE(gp.find("fontscale 0.75"), std::string::npos) << name;  // font_pt is the print size
    EXPECT_NE(gp.find("40% loss on rotor 1 at 1 s"), std::string::npos) << name;
    EXPECT_NE(gp.find("INDI + MRAC"), std::string::npos) << name;
    EXPECT_EQ(gp.find("fault20"), std::string::npos) << name;  // not the scenario's id
  }
  // The default style's files are not touched by the paper style.
  EXPECT_FALSE(fs::exists(d.path() / "run" / "figures" / "rates.png"));
  // One legend for the stacked panels: rates has three panels, one key.
  const std::string rates = read_file(figs / "rates.gp");
  std::size_t keys = 0;
  for (auto at = rates.find("set key "); at != std::string::npos;
       at = rates.find("set key ", at + 1))
    ++keys;
  EXPECT_EQ(keys, 1u) << rates;
}

TEST(PlotStyleCli, BothWidthsByDefaultAndBadValuesAreRefused) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_widths");
  fly(d, "run", "--set faults.0.loss=0.2 --set faults.0.t_start_s=1");
  const CliResult r = run_cli("plot " + d / "run" + " --style paper");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path figs = d.path() / "run" / "figures" / "paper";
  EXPECT_NEAR(media_box_width(read_file(figs / "rotors_single.pdf")), 252.0, 0.5);
  // cairo rounds the page to whole points: 7.16 in = 515.52 pt -> 515 pt.
  EXPECT_NEAR(media_box_width(read_file(figs / "rotors_double.pdf")), 7.16 * 72.0, 1.0);
  EXPECT_EQ(run_cli("plot " + d / "run" + " --style poster").exit_code, 2);
  EXPECT_EQ(run_cli("plot " + d / "run" + " --style paper --width triple").exit_code, 2);
}

TEST(PlotStyleCli, CrashedRunCarriesTheCrashMarkerInBothStyles) {
  TempDir d("plot_crash");
  // Rotor 1 lost at 1 s, the paper's controller: the vehicle reaches the ground.
  fly(d, "crash", "--set duration_s=6 --set faults.0.loss=1.0 --set faults.0.t_start_s=1");
  const std::string metrics = read_file(d.path() / "crash" / "metrics.json");
  ASSERT_NE(metrics.find("\"crashed\""), std::string::npos) << metrics;
  // Scripts are written even without gnuplot, so this test needs none.
  run_cli("plot " + d / "crash");
  run_cli("plot " + d / "crash" + " --style paper");
  for (const fs::path& folder :
       {d.path() / "crash" / "figures", d.path() / "crash" / "figures" / "paper"}) {
    for (const char* name : {"position_error", "rotors", "effectiveness"}) {
      const std::string gp = read_file(folder / (std::string(name) + ".gp"));
      EXPECT_NE(gp.find("'crashed' at"), std::string::npos) << folder / name;
      EXPECT_NE(gp.find("lc rgb '#A2142F' lw"), std::string::npos) << folder / name;
    }
    EXPECT_NE(read_file(folder / "path3d.gp").find("'crashed' at"), std::string::npos) << folder;
  }
  EXPECT_NE(
      read_file(d.path() / "crash" / "figures" / "paper" / "rotors.gp").find("rotor 1 lost at 1 s"),
      std::string::npos);
}

}  // namespace
}  // namespace rotorftc::testing
