// rotorftc campaign and rotorftc merge end to end: results independent of --jobs, resume after an
// interruption, shards merged equal to the whole, kept logs, and bad input that writes nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>
#include <filesystem>
#include <random>
#include <sstream>

#include "cli_helpers.hpp"
#include "rotorftc/text/csv.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "test_campaigns.hpp"

extern "C" char** environ;

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;

constexpr int kGridRuns = 12;  // grid_campaign(): 3 losses x 2 winds x 2 seeds

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Column `name` of every row of a runs.csv.
std::vector<std::string> column(const fs::path& runs_csv, const std::string& name) {
  const auto ls = lines(read_file(runs_csv));
  const auto h = text::split_csv(ls.at(0));
  const auto c = static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  std::vector<std::string> out;
  for (std::size_t i = 1; i < ls.size(); ++i) out.push_back(text::split_csv(ls[i]).at(c));
  return out;
}

CliResult campaign_cli(const std::string& args) {
  return run_cli("campaign " + args + " --quiet --no-plot");
}

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override { write_text(dir_.path() / "grid.yaml", grid_campaign()); }
  std::string file() const { return dir_ / "grid.yaml"; }
  std::string out(const std::string& name) const { return dir_ / name; }
  std::string runs(const std::string& name) const {
    return read_file(fs::path(out(name)) / "runs.csv");
  }
  // The uninterrupted campaign on one thread: the reference of the other tests.
  const std::string& whole() {
    if (whole_.empty()) {
      const CliResult r = campaign_cli(file() + " --out " + out("whole") + " --jobs 1");
      EXPECT_EQ(r.exit_code, 0) << r.output;
      whole_ = runs("whole");
    }
    return whole_;
  }
  TempDir dir_{"campaign_cli"};
  std::string whole_;
};

TEST_F(CampaignCli, WritesOneSortedRowPerRunAndTheZeroLossRunsComplete) {
  const auto ls = lines(whole());
  ASSERT_EQ(ls.size(), 1u + kGridRuns);
  const auto index = column(fs::path(out("whole")) / "runs.csv", "index");
  for (int i = 0; i < kGridRuns; ++i)
    EXPECT_EQ(index[static_cast<std::size_t>(i)], std::to_string(i));
  const auto loss = column(fs::path(out("whole")) / "runs.csv", "faults.0.loss");
  const auto wind = column(fs::path(out("whole")) / "runs.csv", "wind.dryden.enabled");
  const auto status = column(fs::path(out("whole")) / "runs.csv", "status");
  const auto recovered = column(fs::path(out("whole")) / "runs.csv", "recovered");
  for (std::size_t i = 0; i < loss.size(); ++i) {
    if (std::stod(loss[i]) == 0.0) {
      EXPECT_EQ(status[i], "completed") << i;  // a healthy vehicle flies the helix
      // In calm air it stays inside the recovery band; turbulence may push it out for a moment.
      if (wind[i] == "false") {
        EXPECT_EQ(recovered[i], "true") << i;
      }
    }
    // A 97% loss of one rotor cannot be flown: a result (crashed, or not recovered), not a
    // crash of the campaign.
    if (std::stod(loss[i]) > 0.9) {
      EXPECT_TRUE(status[i] != "completed" || recovered[i] == "false") << i;
    }
  }
  EXPECT_TRUE(fs::exists(fs::path(out("whole")) / "summary.md"));
  EXPECT_TRUE(fs::exists(fs::path(out("whole")) / "campaign.yaml"));
  EXPECT_FALSE(fs::exists(fs::path(out("whole")) / "runs"));  // no logs by default
}

TEST_F(CampaignCli, AControllerTypeGridGivesOneCurvePerController) {
  // runs.csv records the controller of each run, and the summary keeps the controllers apart
  // (a curve, and a row of the loss table, per controller); a campaign that does not vary the
  // controller keeps its plain calm/turbulent groups.
  write_text(dir_.path() / "ctl.yaml", campaign_head("ctl") +
                                           "grid:\n  controller.type: [indi, pid, ndi]\n"
                                           "  faults.0.loss: [0.0, 0.4]\n");
  const CliResult r = campaign_cli((dir_ / "ctl.yaml") + " --out " + out("ctl"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto type = column(fs::path(out("ctl")) / "runs.csv", "controller.type");
  std::sort(type.begin(), type.end());
  EXPECT_EQ(type, (std::vector<std::string>{"indi", "indi", "ndi", "ndi", "pid", "pid"}));
  const std::string md = read_file(fs::path(out("ctl")) / "summary.md");
  for (const std::string t : {"indi", "pid", "ndi"})
    EXPECT_NE(md.find("| calm " + t + " | 1 | 0.4 | 1 |"), std::string::npos) << t << "\n" << md;
  whole();
  const std::string plain = read_file(fs::path(out("whole")) / "summary.md");
  EXPECT_NE(plain.find("| calm | 1 | 0.5 |"), std::string::npos) << plain;
}

TEST_F(CampaignCli, OneAndTwoJobsGiveIdenticalRuns) {
  const CliResult r = campaign_cli(file() + " --out " + out("two") + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(runs("two"), whole());
}

TEST_F(CampaignCli, ResumedAfterAnInterruptionEqualsUninterrupted) {
  const std::string reference = whole();
  // An interrupted campaign: some rows, out of order (as threads finish them), a row cut short.
  auto ls = lines(reference);
  std::vector<std::string> rows(ls.begin() + 1, ls.end());
  std::mt19937 rng(7);
  std::shuffle(rows.begin(), rows.end(), rng);
  constexpr std::size_t kKept = 5;
  std::string text = ls[0] + "\n";
  for (std::size_t i = 0; i < kKept; ++i) text += rows[i] + "\n";
  text += rows[kKept].substr(0, rows[kKept].size() / 2);  // killed mid-write
  fs::create_directories(out("cut"));
  fs::copy_file(fs::path(out("whole")) / "campaign.yaml", fs::path(out("cut")) / "campaign.yaml");
  write_file(fs::path(out("cut")) / "runs.csv", text);

  const CliResult r = campaign_cli(file() + " --out " + out("cut") + " --resume --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flew " + std::to_string(kGridRuns - kKept) + " runs"), std::string::npos)
      << r.output;
  EXPECT_EQ(runs("cut"), reference);

  // Resuming a finished campaign flies nothing and changes nothing.
  const CliResult again = campaign_cli(file() + " --out " + out("cut") + " --resume");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("flew 0 runs"), std::string::npos) << again.output;
  EXPECT_EQ(runs("cut"), reference);
}

TEST_F(CampaignCli, KilledMidwayThenResumedEqualsUninterrupted) {
  // A longer campaign (36 runs), killed with SIGKILL once a few rows are in runs.csv.
  write_text(dir_.path() / "long.yaml", campaign_head() +
                                            "seeds: 6\ngrid:\n  faults.0.loss: [0.0, 0.5, 0.97]\n"
                                            "  wind.dryden.enabled: [false, true]\n");
  const std::string long_file = dir_ / "long.yaml";
  ASSERT_EQ(campaign_cli(long_file + " --out " + out("long_whole") + " --jobs 2").exit_code, 0);
  const std::string reference = runs("long_whole");

  const std::string exe = ROTORFTC_CLI, o = out("killed");
  std::vector<std::string> args = {exe,      "campaign", long_file, "--out",    o,
                                   "--jobs", "2",        "--quiet", "--no-plot"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t rows_at_kill = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    rows_at_kill = lines(read_file(fs::path(o) / "runs.csv")).size();
    if (rows_at_kill >= 4) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const bool killed = WIFSIGNALED(status);
  RecordProperty("rows_at_kill", static_cast<int>(rows_at_kill));
  RecordProperty("killed", killed ? 1 : 0);
  const CliResult r = campaign_cli(long_file + " --out " + o + " --resume --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(runs("killed"), reference) << (killed ? "killed" : "finished before the kill");
}

TEST_F(CampaignCli, ResumeRefusesAnotherCampaignAndWritesNothing) {
  whole();
  const std::string before = read_file(fs::path(out("whole")) / "campaign.yaml");
  write_text(dir_.path() / "other.yaml", grid_campaign() + "seed: 4\n");
  write_text(dir_.path() / "other.yaml",
             campaign_head() + "seeds: 3\ngrid:\n  faults.0.loss: [0.0, 0.5, 0.97]\n");
  const CliResult r = campaign_cli(dir_ / "other.yaml" + " --out " + out("whole") + " --resume");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("another campaign"), std::string::npos) << r.output;
  EXPECT_EQ(runs("whole"), whole());
  EXPECT_EQ(read_file(fs::path(out("whole")) / "campaign.yaml"), before);
  // A shard other than the one in the directory.
  const CliResult s = campaign_cli(file() + " --out " + out("whole") + " --resume --shard 1/2");
  EXPECT_NE(s.exit_code, 0) << s.output;
  EXPECT_EQ(runs("whole"), whole());
}

TEST_F(CampaignCli, ShardsMergedEqualTheWholeAndMergeReportsGapsAndOverlaps) {
  constexpr int kShards = 3;
  std::string dirs;
  for (int k = 0; k < kShards; ++k) {
    const std::string name = "shard" + std::to_string(k);
    const CliResult r = campaign_cli(file() + " --out " + out(name) + " --jobs 1 --shard " +
                                     std::to_string(k) + "/" + std::to_string(kShards));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(lines(runs(name)).size(), 1u + kGridRuns / kShards);
    for (const auto& i : column(fs::path(out(name)) / "runs.csv", "index"))
      EXPECT_EQ(std::stoi(i) % kShards, k);
    dirs += ' ';
    dirs += out(name);
  }
  const CliResult m = run_cli("merge" + dirs + " --out " + out("merged") + " --no-plot");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(runs("merged"), whole());

  // Two shards of three: the missing runs are reported, with a non-zero exit.
  const CliResult gap = run_cli("merge " + out("shard0") + " " + out("shard2") + " --out " +
                                out("gap") + " --no-plot");
  EXPECT_EQ(gap.exit_code, 1) << gap.output;
  std::string expected = std::to_string(kGridRuns / kShards);
  expected += " runs are in no input (first: 1 4 7 10)";
  EXPECT_NE(gap.output.find(expected), std::string::npos) << gap.output;
  // ... and a --resume there flies exactly those.
  const CliResult fill = campaign_cli(file() + " --out " + out("gap") + " --resume");
  ASSERT_EQ(fill.exit_code, 0) << fill.output;
  EXPECT_EQ(runs("gap"), whole());

  // The same shard twice overlaps: an error, and nothing is written.
  const CliResult twice =
      run_cli("merge " + out("shard0") + " " + out("shard0") + " --out " + out("twice"));
  EXPECT_NE(twice.exit_code, 0) << twice.output;
  EXPECT_NE(twice.output.find("overlap"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(out("twice")));
  // Another campaign's directory does not merge.
  write_text(dir_.path() / "other.yaml", campaign_head() + "grid:\n  faults.0.loss: [0.0]\n");
  ASSERT_EQ(campaign_cli(dir_ / "other.yaml" + " --out " + out("other")).exit_code, 0);
  const CliResult other =
      run_cli("merge " + out("shard0") + " " + out("other") + " --out " + out("mixed"));
  EXPECT_NE(other.exit_code, 0) << other.output;
  EXPECT_NE(other.output.find("another campaign"), std::string::npos) << other.output;
  EXPECT_FALSE(fs::exists(out("mixed")));
}

TEST_F(CampaignCli, KeepLogsFailuresKeepsARunDirectoryForEachFailureOnly) {
  const CliResult r = campaign_cli(file() + " --out " + out("logs") + " --keep-logs failures");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(runs("logs"), whole());  // logging changes no result
  const auto status = column(fs::path(out("logs")) / "runs.csv", "status");
  const auto recovered = column(fs::path(out("logs")) / "runs.csv", "recovered");
  for (std::size_t i = 0; i < status.size(); ++i) {
    const bool failed = status[i] != "completed" || recovered[i] != "true";
    char name[24];
    std::snprintf(name, sizeof name, "%02zu", i);  // zero-padded to the digits of runs - 1
    const fs::path d = fs::path(out("logs")) / "runs" / name;
    EXPECT_EQ(fs::exists(d / "log.csv"), failed) << d;
    EXPECT_EQ(fs::exists(d / "scenario.yaml"), failed) << d;
    // Each kept log has its 3D view, linked from summary.md.
    EXPECT_EQ(fs::exists(d / "view.html"), failed) << d;
    const std::string link = std::string("[run ") + name + "](runs/" + name + "/view.html)";
    EXPECT_EQ(read_file(fs::path(out("logs")) / "summary.md").find(link) != std::string::npos,
              failed)
        << link;
  }
  EXPECT_NE(read_file(fs::path(out("logs")) / "summary.md").find("## Kept logs"),
            std::string::npos);
}

TEST_F(CampaignCli, SummaryListsWorstCasesWithACommandThatRerunsThem) {
  whole();
  const std::string md = read_file(fs::path(out("whole")) / "summary.md");
  EXPECT_NE(md.find("## Fault-tolerance envelope"), std::string::npos);
  const auto at = md.find("rotorftc run ");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string cmd =
      md.substr(at + std::string("rotorftc ").size(), md.find('\n', at) - at - 9);
  // The command is relative to the campaign directory (which can be moved with its base
  // scenario): no absolute path in it.
  ASSERT_EQ(cmd.rfind("run ", 0), 0u) << cmd;
  EXPECT_NE(cmd[4], '/') << cmd;  // the base scenario, relative
  EXPECT_NE(cmd.find(" --out rerun/"), std::string::npos) << cmd;
  EXPECT_EQ(cmd.find(out("whole")), std::string::npos) << cmd;
  // Rerun the worst case alone from there; its metrics equal its row (same seed, same values).
  const std::string rerun =
      cmd.substr(0, cmd.find(" --out ")) + " --out " + out("rerun") + " --no-plot";
  const CliResult r = run_cli_in(out("whole"), rerun);
  ASSERT_TRUE(fs::exists(fs::path(out("rerun")) / "metrics.json")) << rerun << "\n" << r.output;
  const std::string metrics = read_file(fs::path(out("rerun")) / "metrics.json");
  const auto seed_at = cmd.find("seed=");
  const std::string seed = cmd.substr(seed_at + 5, cmd.find(' ', seed_at) - seed_at - 5);
  const auto seeds = column(fs::path(out("whole")) / "runs.csv", "seed");
  const auto rmse = column(fs::path(out("whole")) / "runs.csv", "position_rmse_m");
  const auto row =
      static_cast<std::size_t>(std::find(seeds.begin(), seeds.end(), seed) - seeds.begin());
  ASSERT_LT(row, seeds.size());
  EXPECT_NE(metrics.find("\"position_rmse_m\": " + rmse[row]), std::string::npos)
      << metrics << rmse[row];
}

TEST_F(CampaignCli, ARunThatThrowsIsAnErrorRowNotACrashOfTheCampaign) {
  // 300 Hz is a valid controller rate alone, but not a whole number of 1 ms physics steps: the
  // sampled runs that draw it fail their scenario check when they are made.
  write_text(dir_.path() / "err.yaml", campaign_head() +
                                           "sample:\n  samples: 8\n  keys:\n"
                                           "    controller.rate_hz: {choice: [500, 300]}\n");
  const CliResult r = campaign_cli(dir_ / "err.yaml" + " --out " + out("err"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto rate = column(fs::path(out("err")) / "runs.csv", "controller.rate_hz");
  const auto status = column(fs::path(out("err")) / "runs.csv", "status");
  const auto message = column(fs::path(out("err")) / "runs.csv", "message");
  ASSERT_EQ(rate.size(), 8u);
  // The draws are fixed by the campaign seed; this one draws both values.
  ASSERT_GT(std::count(rate.begin(), rate.end(), "300"), 0);
  ASSERT_GT(std::count(rate.begin(), rate.end(), "500"), 0);
  for (std::size_t i = 0; i < rate.size(); ++i) {
    EXPECT_EQ(status[i] == "error", rate[i] == "300") << i;
    if (rate[i] == "300") {
      EXPECT_NE(message[i].find("controller.rate_hz"), std::string::npos) << message[i];
    }
  }
}

// Each bad input: non-zero exit, one message naming the file:line and the key, nothing written.
TEST_F(CampaignCli, BadInputGivesOneClearErrorAndWritesNothing) {
  struct Case {
    std::string text, args, fragment;
  };
  const std::string head = campaign_head();
  const std::vector<Case> cases = {
      {head + "grid:\n  faults.0.los: [0.1]\n", "", ":8: grid: unknown key 'faults.0.los'"},
      {head + "grid:\n  faults.0.loss: []\n", "", ":8: grid: faults.0.loss: empty"},
      {head + "sample:\n  samples: 0\n  keys:\n    faults.0.loss: {uniform: [0, 1]}\n", "",
       ":8: sample: samples"},
      {head + "sample:\n  samples: 10000001\n  keys:\n    faults.0.loss: {uniform: [0, 1]}\n", "",
       ":8: sample: samples"},
      {head + "sample:\n  samples: 2\n  keys:\n    faults.0.loss: {uniform: [0.5, 0.5]}\n", "",
       ":10: sample: faults.0.loss"},
      {grid_campaign(), " --shard 3/2", "--shard 3/2"},
      {grid_campaign(), " --keep-logs some", "--keep-logs some"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string f = dir_ / ("bad" + std::to_string(i) + ".yaml");
    write_text(f, cases[i].text);
    const std::string o = out("bad_out" + std::to_string(i));
    const CliResult r = campaign_cli(f + " --out " + o + cases[i].args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(cases[i].fragment), std::string::npos)
        << "case " << i << ": " << r.output;
    if (cases[i].args.empty()) {
      EXPECT_NE(r.output.find(f), std::string::npos) << r.output;
    }
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(o)) << "case " << i;
  }
  // An existing, non-empty directory without --resume or --force.
  whole();
  const CliResult r = campaign_cli(file() + " --out " + out("whole"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(runs("whole"), whole());
}

// Two processes on one campaign directory: the second (a resume, or a merge reading it) is
// refused at once with exit 2 and the holder's pid, instead of both exiting 0 while runs.csv
// loses the rows the rewrite by rename sent to an unlinked file.
TEST_F(CampaignCli, ASecondProcessOnALockedDirectoryIsRefusedNamingTheHolder) {
  write_text(dir_.path() / "long.yaml", campaign_head() +
                                            "seeds: 40\ngrid:\n  faults.0.loss: [0.0, 0.5, 0.97]\n"
                                            "  wind.dryden.enabled: [false, true]\n");
  const std::string long_file = dir_ / "long.yaml";
  const std::string exe = ROTORFTC_CLI, o = out("locked");
  std::vector<std::string> args = {exe,      "campaign", long_file, "--out",    o,
                                   "--jobs", "1",        "--quiet", "--no-plot"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         lines(read_file(fs::path(o) / "runs.csv")).size() < 2)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult resume = campaign_cli(long_file + " --out " + o + " --resume");
  const CliResult merge = run_cli("merge " + o + " --out " + out("merged_locked") + " --no-plot");
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int status = 0;
  const bool still_running = ::waitpid(pid, &status, WNOHANG) == 0;
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(still_running) << "the first campaign ended before the second process started";
  for (const CliResult* r : {&resume, &merge}) {
    EXPECT_EQ(r->exit_code, 2) << r->output;
    EXPECT_NE(r->output.find("in use by another rotorftc process"), std::string::npos)
        << r->output;
    EXPECT_NE(r->output.find("pid " + std::to_string(pid)), std::string::npos) << r->output;
    EXPECT_NE(r->output.find("campaign " + long_file), std::string::npos) << r->output;
  }
  EXPECT_LT(waited, 10.0);  // refused at once, not after waiting for the holder
  // Once the holder is gone the lock is free: the resume finishes the campaign.
  const CliResult after = campaign_cli(long_file + " --out " + o + " --resume");
  EXPECT_EQ(after.exit_code, 0) << after.output;
  EXPECT_EQ(lines(runs("locked")).size(), 1u + 3 * 2 * 40);
}

// A fault that starts after the flight ends: its after-fault metrics are empty cells in runs.csv
// and absent from the means, never -1.
TEST_F(CampaignCli, AFaultAfterTheEndGivesEmptyCellsNeverMinusOne) {
  write_text(dir_.path() / "late.yaml",
             "name: late\nbase: " + base_scenario() + "\nseed: 3\nset:\n  duration_s: " +
                 kFlightS + "\n  faults.0.t_start_s: 100\ngrid:\n  faults.0.loss: [0.3, 0.5]\n");
  const CliResult r = campaign_cli(dir_ / "late.yaml" + " --out " + out("late"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* c : {"position_rmse_after_fault_m", "max_position_error_after_fault_m",
                        "recovery_time_s"})
    for (const auto& v : column(fs::path(out("late")) / "runs.csv", c)) EXPECT_EQ(v, "") << c;
  const std::string md = read_file(fs::path(out("late")) / "summary.md");
  EXPECT_EQ(md.find("-1 "), std::string::npos) << md;
  EXPECT_EQ(md.find("| -1"), std::string::npos) << md;
}

TEST_F(CampaignCli, MergeRefusesACampaignFileWithZeroRuns) {
  whole();
  const fs::path yaml = fs::path(out("whole")) / "campaign.yaml";
  std::string text = read_file(yaml);
  const auto at = text.find("\nruns: ");
  ASSERT_NE(at, std::string::npos) << text;
  text = text.substr(0, at) + "\nruns: 0" + text.substr(text.find('\n', at + 1));
  write_text(yaml, text);
  const CliResult r = run_cli("merge " + out("whole") + " --out " + out("merged0") + " --no-plot");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("runs = 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(fs::path(out("merged0")) / "runs.csv"));
}

TEST_F(CampaignCli, JobsAboveFourTimesTheHardwareThreadsAreRefused) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const CliResult r =
      campaign_cli(file() + " --out " + out("jobs") + " --jobs " + std::to_string(4 * hw + 1));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("at most " + std::to_string(4 * hw)), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out("jobs")));
}

// When the system cannot start the threads asked for (here: a 2 GB default thread stack under a
// 3 GB address-space limit, so pthread_create fails with EAGAIN after a thread or two), the
// campaign says so and finishes on the threads it has, with the runs of a one-thread campaign,
// instead of std::terminate ("terminate called without an active exception").
TEST_F(CampaignCli, ThreadsThatCannotBeCreatedAreReportedNotFatal) {
#ifdef ROTORFTC_SANITIZE
  GTEST_SKIP() << "ASan reserves terabytes of address space: no RLIMIT_AS under the sanitizer";
#endif
  const unsigned jobs = std::min(8u, 4 * std::max(1u, std::thread::hardware_concurrency()));
  const std::string cmd = "ulimit -s 2000000; ulimit -v 3000000; " + std::string(ROTORFTC_CLI) +
                          " campaign " + file() + " --out " + out("threads") + " --jobs " +
                          std::to_string(jobs) + " --quiet --no-plot";
  const CliResult r = run_command(cmd);
  const std::string& output = r.output;
  ASSERT_NE(r.exit_code, -1) << "not started or did not exit: " << output;
  EXPECT_EQ(r.exit_code, 0) << output;
  EXPECT_EQ(output.find("terminate"), std::string::npos) << output;
  EXPECT_NE(output.find("could start only"), std::string::npos) << output;
  EXPECT_EQ(runs("threads"), whole());
}

// runs.csv on a disk that fills up (RLIMIT_FSIZE: write(2) fails with EFBIG past 10 KiB, after
// campaign.yaml, 7 KiB, and before runs.csv's last rows): exit 4 naming runs.csv and the OS
// error, not exit 0 with rows missing.
TEST_F(CampaignCli, AFullDiskExitsFourNamingRunsCsv) {
  write_text(dir_.path() / "long.yaml", campaign_head() +
                                            "seeds: 6\ngrid:\n  faults.0.loss: [0.0, 0.5, 0.97]\n"
                                            "  wind.dryden.enabled: [false, true]\n");
  const std::string cmd = "trap '' XFSZ; ulimit -f 20; exec " + std::string(ROTORFTC_CLI) +
                          " campaign " + (dir_ / "long.yaml") + " --out " + out("full") +
                          " --jobs 1 --quiet --no-plot";
  const CliResult r = run_command(cmd);
  const std::string& output = r.output;
  ASSERT_NE(r.exit_code, -1) << "not started or did not exit: " << output;
  EXPECT_EQ(r.exit_code, 4) << output;
  EXPECT_NE(output.find("runs.csv"), std::string::npos) << output;
  EXPECT_NE(output.find("File too large"), std::string::npos) << output;
}

TEST_F(CampaignCli, KeptLogsOverTwoGigabytesInAllAreRefusedBeforeAnyRun) {
  write_text(dir_.path() / "long_logs.yaml",
             "name: t\nbase: " + base_scenario() +
                 "\nseed: 3\nset:\n  duration_s: 100000\ngrid:\n  faults.0.loss: [0.0, 0.5]\n");
  const CliResult r = campaign_cli(dir_ / "long_logs.yaml" + " --out " + out("long_logs") +
                                   " --keep-logs all");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--allow-large-log"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out("long_logs")));
}

}  // namespace
}  // namespace rotorftc::testing
