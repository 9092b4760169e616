// What campaigns write, end to end: runs.csv consistent for any rotor count (resume and merge
// included), rows read back checked against their index, campaign.yaml checked against its id,
// names and values limited to printable text, summary.md that renders to no element it did not
// generate, interrupted outputs that a rerun accepts, and the metric declaration that
// metrics.json, runs.csv and docs/file-formats.md come from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/text/csv.hpp"
#include "test_campaigns.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

CliResult campaign_cli(const std::string& args) {
  return run_cli("campaign " + args + " --quiet --no-plot");
}

// An eight-rotor vehicle: hexa_x.yaml with its rotors replaced by eight on a 0.3 m circle,
// spins alternating (a flat octorotor, yaw-balanced).
std::string octo_vehicle(const fs::path& dir) {
  std::string text = read_file(std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/hexa_x.yaml");
  const auto a = text.find("rotors:\n  value:\n");
  const auto b = text.find("  unit: m", a);
  std::string rotors = "rotors:\n  value:\n";
  for (int i = 0; i < 8; ++i) {
    const double ang = M_PI / 8.0 + i * M_PI / 4.0;
    rotors += "    - {position_m: [" + std::to_string(0.3 * std::cos(ang)) + ", " +
              std::to_string(0.3 * std::sin(ang)) + ", 0.0], spin: " + (i % 2 ? "cw" : "ccw") +
              "}\n";
  }
  text = text.substr(0, a) + rotors + text.substr(b);
  const auto n = text.find("name: hexa_x");
  text.replace(n, 12, "name: octo_test");
  const fs::path p = dir / "octo.yaml";
  write_file(p, text);
  return p.string();
}

class RotorCount : public ::testing::TestWithParam<int> {};

// A campaign on a 4-, 6- and 8-rotor vehicle: every row has the header's field count with one
// column per rotor, the summary finds every run, --resume flies nothing more, and two shards
// merge into the whole (on main a hexarotor wrote 42 fields under 36 headers, resumed for ever
// and merged into "runs in no input").
TEST_P(RotorCount, RunsCsvResumesAndMergesWithOneColumnPerRotor) {
  const int n = GetParam();
  TempDir d("outputs_rotors_" + std::to_string(n));
  const std::string vehicle = n == 4   ? std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/s500.yaml"
                              : n == 6 ? std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/hexa_x.yaml"
                                       : octo_vehicle(d.path());
  write_text(d.path() / "c.yaml", "name: r" + std::to_string(n) + "\nbase: " + base_scenario() +
                                      "\nseed: 3\nseeds: 2\nset:\n  vehicle: " + vehicle +
                                      "\n  duration_s: 1.0\n  faults.0.t_start_s: 0.5\ngrid:\n"
                                      "  faults.0.loss: [0.0, 0.5]\n");
  const CliResult r = campaign_cli(d / "c.yaml" + " --out " + d / "whole" + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ls = lines_of(read_file(d.path() / "whole" / "runs.csv"));
  ASSERT_EQ(ls.size(), 5u);
  const auto h = text::split_csv(ls[0]);
  EXPECT_NE(std::find(h.begin(), h.end(), "rotor_speed_max_rpm_" + std::to_string(n)), h.end());
  EXPECT_EQ(std::find(h.begin(), h.end(), "rotor_speed_max_rpm_" + std::to_string(n + 1)), h.end());
  const auto c_n = static_cast<std::size_t>(
      std::find(h.begin(), h.end(), "rotor_speed_mean_rpm_" + std::to_string(n)) - h.begin());
  for (std::size_t i = 1; i < ls.size(); ++i) {
    const auto f = text::split_csv(ls[i]);
    ASSERT_EQ(f.size(), h.size()) << ls[i];
    EXPECT_GT(std::stod(f.at(c_n)), 0.0) << "rotor " << n << " spins: " << ls[i];
  }
  const std::string md = read_file(d.path() / "whole" / "summary.md");
  EXPECT_NE(md.find("4 in runs.csv."), std::string::npos) << md;

  const CliResult again =
      campaign_cli(d / "c.yaml" + " --out " + d / "whole" + " --resume --jobs 2");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("flew 0 runs"), std::string::npos) << again.output;

  for (const char* s : {"0/2", "1/2"}) {
    const CliResult sh =
        campaign_cli(d / "c.yaml" + " --out " + d / ("s" + std::string(1, s[0])) + " --shard " + s);
    ASSERT_EQ(sh.exit_code, 0) << sh.output;
  }
  const CliResult m =
      run_cli("merge " + d / "s0" + " " + d / "s1" + " --out " + d / "m" + " --no-plot");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_NE(m.output.find("4 of 4 runs"), std::string::npos) << m.output;
  EXPECT_EQ(read_file(d.path() / "m" / "runs.csv"), read_file(d.path() / "whole" / "runs.csv"));
}

INSTANTIATE_TEST_SUITE_P(Vehicles, RotorCount, ::testing::Values(4, 6, 8));

// A grid over vehicles of different rotor counts: as many rotor columns as the largest has,
// the smaller vehicle's rows empty beyond its rotors.
TEST(CampaignOutputs, AGridOverVehiclesHasTheColumnsOfTheLargest) {
  TempDir d("outputs_mixed");
  const std::string root = ROTORFTC_SOURCE_DIR;
  write_text(d.path() / "c.yaml", "name: mixed\nbase: " + base_scenario() +
                                      "\nset:\n  duration_s: 0.5\n  faults.0.t_start_s: 0.2\ngrid:"
                                      "\n  vehicle: [" +
                                      root + "/vehicles/s500.yaml, " + root +
                                      "/vehicles/hexa_x.yaml]\n");
  const CliResult r = campaign_cli(d / "c.yaml" + " --out " + d / "o");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ls = lines_of(read_file(d.path() / "o" / "runs.csv"));
  ASSERT_EQ(ls.size(), 3u);
  const auto h = text::split_csv(ls[0]);
  const auto c6 =
      static_cast<std::size_t>(std::find(h.begin(), h.end(), "rotor_speed_max_rpm_6") - h.begin());
  ASSERT_LT(c6, h.size());
  const auto quad = text::split_csv(ls[1]), hexa = text::split_csv(ls[2]);
  ASSERT_EQ(quad.size(), h.size());
  ASSERT_EQ(hexa.size(), h.size());
  EXPECT_EQ(quad[c6], "");
  EXPECT_NE(hexa[c6], "");
}

// Rows read back by --resume are checked against their index: a row with another seed, a padded
// index (0003 in place of 3), a point or grid value its index does not have are flown again; a
// CRLF row is kept, without its CR. The result equals the uninterrupted campaign.
TEST(CampaignOutputs, ResumeFliesAgainTheRowsThatContradictTheirIndex) {
  TempDir d("outputs_resume_rows");
  write_text(d.path() / "g.yaml", grid_campaign());
  ASSERT_EQ(campaign_cli(d / "g.yaml" + " --out " + d / "o").exit_code, 0);
  const fs::path csv = d.path() / "o" / "runs.csv";
  const std::string whole = read_file(csv);
  auto ls = lines_of(whole);
  auto edit = [&](std::size_t row, std::size_t field, const std::string& v) {
    auto f = text::split_csv(ls[row]);
    f[field] = v;
    std::string line = text::join_csv(f);
    line.pop_back();
    ls[row] = line;
  };
  edit(1, 3, "999");   // run 0: another campaign's seed
  edit(3, 0, "0002");  // run 2: a padded index
  edit(5, 1, "99");    // run 4: point 99
  edit(7, 4, "0.97");  // run 6: another loss than its grid point's
  ls[9] += "\r";       // run 8: CRLF
  std::string text;
  for (const auto& l : ls) text += l + "\n";
  write_file(csv, text);
  const CliResult r = campaign_cli(d / "g.yaml" + " --out " + d / "o" + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flew 4 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("4 rows of runs.csv dropped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 2: run 0 has point 0, replicate 0 and seed"), std::string::npos)
      << r.output;
  EXPECT_EQ(read_file(csv), whole);
}

// campaign.yaml's id is the hash of its content: an input edited after the campaign (runs: 200
// -> 150 on one shard, or runs: 0x10) is refused by merge naming the file, and so is a resume.
TEST(CampaignOutputs, MergeAndResumeRefuseAnEditedCampaignFile) {
  TempDir d("outputs_identity");
  write_text(d.path() / "g.yaml", grid_campaign());
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(
        campaign_cli(d / "g.yaml" + " --out " + d / ("s" + std::string(1, s[0])) + " --shard " + s)
            .exit_code,
        0);
  const fs::path yaml = d.path() / "s0" / "campaign.yaml";
  const std::string original = read_file(yaml);
  for (const std::string runs : {"6", "0x10", "12 "}) {
    std::string text = original;
    const auto at = text.find("\nruns: 12\n");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 10, "\nruns: " + runs + "\n");
    write_file(yaml, text);
    const CliResult m =
        run_cli("merge " + d / "s0" + " " + d / "s1" + " --out " + d / "m" + " --no-plot");
    EXPECT_EQ(m.exit_code, 2) << runs << ": " << m.output;
    EXPECT_NE(m.output.find(yaml.string()), std::string::npos) << m.output;
    EXPECT_FALSE(fs::exists(d.path() / "m" / "runs.csv"));
    const CliResult r = campaign_cli(d / "g.yaml" + " --out " + d / "s0" + " --shard 0/2 --resume");
    EXPECT_EQ(r.exit_code, 2) << r.output;
  }
  write_file(yaml, original);
  const CliResult m =
      run_cli("merge " + d / "s0" + " " + d / "s1" + " --out " + d / "m" + " --no-plot");
  EXPECT_EQ(m.exit_code, 0) << m.output;
  EXPECT_NE(m.output.find("12 of 12 runs"), std::string::npos) << m.output;
}

// A name or value with a line break or terminal escape is refused before anything is written,
// and the message shows it escaped (no raw ESC reaches the terminal).
TEST(CampaignOutputs, ControlCharactersInNamesAndValuesAreRefusedAndShownEscaped) {
  TempDir d("outputs_control");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"name: \"a\\e[31mred\"\nbase: " + base_scenario() + "\n", "name"},
      {"name: t\nbase: " + base_scenario() +
           "\ngrid:\n  name: [\"a\\n\\n<img src=x onerror=alert(6)>\\n\"]\n",
       "grid: name"},
      {"name: t\nbase: " + base_scenario() +
           "\nsample:\n  samples: 2\n  keys:\n    name: {choice: [ok, \"b\\tc\"]}\n",
       "choice"},
      {"name: t\nbase: " + base_scenario() + "\nset:\n  description: \"x\\x7fy\"\n",
       "set: description"},
  };
  for (const auto& [text, where] : bad) {
    write_text(d.path() / "c.yaml", text);
    const CliResult r = campaign_cli(d / "c.yaml" + " --out " + d / "o");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(where), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("control character"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d.path() / "o"));
  }
}

// Elements (tag names) and attributes of an HTML fragment: every '<', optional '/', a name of
// letters, digits and '-', then the rest up to '>'. (Parsed by hand: GCC 12's
// -Wmaybe-uninitialized fires inside libstdc++'s <regex> at -O1, which the sanitizer build uses
// with -Werror; TextFiles.NoSourceIncludesRegex keeps it out.)
struct Element {
  std::string tag, attributes;
};
std::vector<Element> elements(const std::string& html) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  const auto is_alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  const auto is_name = [&](char c) { return is_alpha(c) || (c >= '0' && c <= '9') || c == '-'; };
  std::vector<Element> out;
  for (std::size_t at = html.find('<'); at != std::string::npos; at = html.find('<', at + 1)) {
    std::size_t i = at + 1;
    while (i < html.size() && is_space(html[i])) ++i;
    if (i < html.size() && html[i] == '/') ++i;
    while (i < html.size() && is_space(html[i])) ++i;
    if (i >= html.size() || !is_alpha(html[i])) continue;
    const std::size_t name_begin = i;
    while (i < html.size() && is_name(html[i])) ++i;
    const std::size_t close = html.find('>', i);
    if (close == std::string::npos) break;
    out.push_back({html.substr(name_begin, i - name_begin), html.substr(i, close - i)});
  }
  return out;
}

// summary.md of a campaign whose name and string grid values are markup: rendered by cmark with
// raw HTML allowed, it holds only the elements the summary generates (headings, paragraphs,
// lists, code, bold), no attribute, and the hostile text as text.
TEST(CampaignOutputs, SummaryRendersToNoElementItDidNotGenerate) {
  if (run_command("command -v cmark").exit_code != 0)
    GTEST_SKIP() << "cmark is missing: scripts/setup.sh installs it";
  TempDir d("outputs_markdown");
  const std::string name =
      "x</script><img src=x onerror=alert(1)>|[x](javascript:alert(2)) *e* _u_ `c` &amp; <b>";
  write_text(d.path() / "c.yaml",
             "name: '" + name + "'\nbase: " + base_scenario() +
                 "\nset:\n  duration_s: 0.5\n  faults.0.t_start_s: 0.2\ngrid:\n  name: ['a<img "
                 "src=x onerror=alert(6)>', 'b](javascript:alert(3))', '<script>alert(4)</script>']"
                 "\n  faults.0.loss: [0.5]\n");
  const CliResult r = campaign_cli(d / "c.yaml" + " --out " + d / "o");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CliResult html = run_command("cmark --unsafe " + d / "o/summary.md");
  ASSERT_EQ(html.exit_code, 0) << html.output;
  const std::set<std::string> generated = {"h1", "h2", "p", "ul", "li", "code", "pre", "strong"};
  for (const auto& e : elements(html.output)) {
    EXPECT_TRUE(generated.count(e.tag)) << "<" << e.tag << e.attributes << ">\n" << html.output;
    EXPECT_EQ(e.attributes.find_first_not_of(" /"), std::string::npos)
        << "<" << e.tag << e.attributes << ">";
  }
  EXPECT_NE(html.output.find("x&lt;/script&gt;&lt;img src=x onerror=alert(1)&gt;"),
            std::string::npos)
      << html.output;
  EXPECT_NE(html.output.find("a&lt;img src=x onerror=alert(6)&gt;"), std::string::npos);
}

// summary.md scores isolation against the truth and ranks the varied keys by their correlation
// with failure. Two controllers, healthy and a complete loss of rotor 1, two seeds each: the
// loss at 2 m is a failure for both (indi crashes, ftc_indi cannot settle within the band before
// the end), the healthy flights succeed, so the loss has correlation 1 with failure. Only
// ftc_indi isolates: its two healthy runs isolate nothing, its two faulty ones rotor 1 alone;
// indi's runs are not counted. controller.type has no number values and is not ranked.
TEST(CampaignOutputs, SummaryCountsIsolationAndRanksTheKeysFailuresGoWith) {
  TempDir d("outputs_isolation");
  write_text(d.path() / "c.yaml", campaign_head("iso") +
                                      "seeds: 2\ngrid:\n  controller.type: [ftc_indi, indi]\n"
                                      "  faults.0.loss: [0.0, 1.0]\n");
  const CliResult r = campaign_cli(d / "c.yaml" + " --out " + d / "o");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = read_file(d.path() / "o" / "summary.md");
  EXPECT_NE(md.find("## Fault isolation"), std::string::npos) << md;
  EXPECT_NE(md.find("| no rotor fault | 2 | 0 | 0 | 2 (100.0%) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| a rotor fault | 2 | 0 | 0 | 2 (100.0%) |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Failures against the varied keys"), std::string::npos) << md;
  EXPECT_NE(md.find("| faults.0.loss | 8 | 4 | 1 | 0 | 1.00 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| controller.type |"), std::string::npos) << md;
  // runs.csv: one cell for the isolated rotors, "1" for ftc_indi's faulty runs.
  const std::string runs = read_file(d.path() / "o" / "runs.csv");
  const auto header = text::split_csv(lines_of(runs)[0]);
  const auto col = std::find(header.begin(), header.end(), "isolated_rotors") - header.begin();
  ASSERT_LT(static_cast<std::size_t>(col), header.size());
  int ones = 0;
  for (const auto& line : lines_of(runs))
    ones += text::split_csv(line)[static_cast<std::size_t>(col)] == "1";
  EXPECT_EQ(ones, 2);
}

// A campaign killed before campaign.yaml was renamed into place leaves the lock and a
// temporary: --resume and a plain rerun both accept the directory, and the temporary goes. A
// temporary left in a campaign directory (a kill during the final sort) goes at the next resume.
TEST(CampaignOutputs, TemporariesOfAKilledCampaignDoNotBlockAndAreRemoved) {
  TempDir d("outputs_killed");
  write_text(d.path() / "g.yaml", grid_campaign());
  for (const char* mode : {"--resume", ""}) {
    const fs::path o = d.path() / (std::string("o") + (mode[0] ? "r" : "p"));
    fs::create_directories(o);
    write_file(o / ".rotorftc.lock", "");
    write_file(o / ".rotorftc-tmp-host-999999-0", "# Resolved campaign written by rot");
    const CliResult r = campaign_cli(d / "g.yaml" + " --out " + o.string() + " " + mode);
    ASSERT_EQ(r.exit_code, 0) << mode << ": " << r.output;
    EXPECT_FALSE(fs::exists(o / ".rotorftc-tmp-host-999999-0")) << mode;
  }
  const fs::path o = d.path() / "or";
  write_file(o / ".rotorftc-tmp-host-999999-1", read_file(o / "runs.csv"));
  write_file(o / "figures" / ".rotorftc-tmp-host-999999-2", "x");
  // A link named like a temporary is not rotorftc's: never followed, never removed.
  write_file(d.path() / "victim.txt", "keep");
  fs::create_symlink(d.path() / "victim.txt", o / ".rotorftc-tmp-host-999999-3");
  const CliResult r = campaign_cli(d / "g.yaml" + " --out " + o.string() + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(o / ".rotorftc-tmp-host-999999-1"));
  EXPECT_FALSE(fs::exists(o / "figures" / ".rotorftc-tmp-host-999999-2"));
  EXPECT_EQ(read_file(d.path() / "victim.txt"), "keep");
}

// merge on a disk that fills up (RLIMIT_FSIZE: writes past 10 KiB fail with EFBIG, in runs.csv
// here): exit 4, no claim that what was there before is kept, nothing half-written left, and
// the same merge afterwards succeeds.
TEST(CampaignOutputs, MergeOnAFullDiskLeavesADirectoryARerunAccepts) {
  TempDir d("outputs_merge_full");
  write_text(d.path() / "long.yaml", campaign_head() +
                                         "seeds: 6\ngrid:\n  faults.0.loss: [0.0, 0.5, 0.97]\n"
                                         "  wind.dryden.enabled: [false, true]\n");
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(campaign_cli(d / "long.yaml" + " --out " + d / ("s" + std::string(1, s[0])) +
                           " --shard " + s + " --jobs 2")
                  .exit_code,
              0);
  ASSERT_GT(fs::file_size(d.path() / "s0" / "runs.csv") * 2, 10240u);
  const std::string merge =
      "merge " + d / "s0" + " " + d / "s1" + " --out " + d / "m" + " --no-plot";
  const CliResult full =
      run_command("trap '' XFSZ; ulimit -f 20; exec " + std::string(ROTORFTC_CLI) + " " + merge);
  ASSERT_NE(full.exit_code, -1) << full.output;
  EXPECT_EQ(full.exit_code, 4) << full.output;
  EXPECT_EQ(full.output.find("what was there before is kept"), std::string::npos) << full.output;
  EXPECT_NE(full.output.find("is empty, as it was before"), std::string::npos) << full.output;
  for (const auto& e : fs::directory_iterator(d.path() / "m"))
    EXPECT_EQ(e.path().filename(), ".rotorftc.lock") << e.path();
  const CliResult again = run_cli(merge);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("36 of 36 runs"), std::string::npos) << again.output;
}

// The identity covers what decides the runs beyond the campaign file: the content of a vehicle
// file that a grid value names (on main an edited vehicle file kept the id, so shards flown
// before and after the edit merged).
TEST(CampaignIdentity, AVehicleFileAGridValueNamesIsPartOfTheId) {
  TempDir d("outputs_identity_vehicle");
  const std::string s500 = read_file(std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/s500.yaml");
  write_file(d.path() / "a.yaml", s500);
  write_file(d.path() / "b.yaml", s500);
  write_text(d.path() / "c.yaml", "name: v\nbase: " + base_scenario() + "\ngrid:\n  vehicle: [" +
                                      d / "a.yaml" + ", " + d / "b.yaml" + "]\n");
  auto id = [&] {
    return campaign::campaign_id(campaign::identity_yaml(campaign::load_campaign(d / "c.yaml")));
  };
  const std::string before = id();
  EXPECT_EQ(id(), before);
  const auto at = s500.find("value: 1.");  // the mass, 1.xx kg
  ASSERT_NE(at, std::string::npos);
  std::string heavier = s500;
  heavier.replace(at, 9, "value: 2.");
  write_file(d.path() / "b.yaml", heavier);
  EXPECT_NE(id(), before);
}

// ---- the declaration ---------------------------------------------------------------------------

TEST(MetricDeclaration, MetricsJsonHoldsExactlyTheDeclaredMetrics) {
  scenario::Scenario s = scenario::load_scenario(base_scenario());
  s.duration_s = 0.2;
  s.log_rate_hz = 0.0;
  const scenario::RunOutput out = scenario::run_scenario(s);
  const auto j = nlohmann::json::parse(
      scenario::metrics_json(out.metrics, s.name, model::Airframe(s.vehicle)));
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  std::set<std::string> declared = {"scenario", "n_rotors", "limits"};
  for (const auto& m : scenario::metric_specs()) {
    if (m.omit_nan && std::isnan(out.metrics.*m.number)) continue;  // left out: does not apply
    if (m.type != scenario::MetricType::kOptionalText || !(out.metrics.*m.text).empty())
      declared.insert(m.name);
  }
  EXPECT_EQ(keys, declared);
  // On the true state with an IMU that never clipped, the estimation metrics are left out.
  EXPECT_EQ(keys.count("estimate_position_rmse_m"), 0u);
  EXPECT_EQ(keys.count("imu_clipped_fraction"), 0u);
  // A per-rotor metric: one entry per rotor, as many CSV cells as columns.
  EXPECT_EQ(j["rotor_speed_max_rpm"].size(), static_cast<std::size_t>(s.vehicle.n_rotors()));
  EXPECT_EQ(scenario::metric_cells(out.metrics, 8).size(), scenario::metric_columns(8).size());
}

// Every status a flight can end with is in the declaration's status doc (on main the comment in
// metrics.hpp and the runs.csv docs lacked lost_control), and in docs/campaigns.md.
TEST(MetricDeclaration, EveryFlightStatusIsDocumented) {
  const scenario::MetricSpec* status = scenario::find_metric("status");
  ASSERT_NE(status, nullptr);
  const std::string campaigns = read_file(std::string(ROTORFTC_SOURCE_DIR) + "/docs/campaigns.md");
  for (const auto& s : scenario::flight_statuses()) {
    EXPECT_NE(status->doc.find(s), std::string::npos) << s;
    EXPECT_NE(campaigns.find(s), std::string::npos) << s;
    EXPECT_TRUE(campaign::known_row_status(s)) << s;
  }
  EXPECT_TRUE(campaign::known_row_status("error"));
  EXPECT_FALSE(campaign::known_row_status("running"));
}

TEST(FileFormatsDoc, MetricsTableIsTheDeclaration) {
  const std::string doc = read_file(std::string(ROTORFTC_SOURCE_DIR) + "/docs/file-formats.md");
  const std::string begin = "<!-- metrics:begin -->\n", end = "<!-- metrics:end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), scenario::metrics_doc_markdown())
      << "docs/file-formats.md is out of date: put scenario::metrics_doc_markdown() between the "
         "markers";
}

}  // namespace
}  // namespace rotorftc::testing
