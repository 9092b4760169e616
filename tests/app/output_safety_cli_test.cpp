// Outputs that are whole or absent, never written through a symlink, and statuses that mean what
// they say: each test is the failure it prevents (issue 12). A full disk is a small tmpfs where
// the test may mount one (root), and always a write failure injected by RLIMIT_FSIZE: the
// kernel then fails write(2) with EFBIG past the limit, as it fails with ENOSPC on a full disk.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

#ifdef ROTORFTC_SANITIZE
constexpr const char* kShort = "1.0";  // sanitizer builds are ~20x slower
#else
constexpr const char* kShort = "3.0";
#endif

std::string scenario(const std::string& name) {
  return std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/" + name;
}

// The CLI in a child whose files may not grow past `fsize` bytes (RLIMIT_FSIZE; SIGXFSZ ignored,
// so write(2) fails with EFBIG instead of killing the process).
CliResult run_cli_fsize(const std::string& args, rlim_t fsize, const fs::path& out_file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const std::string cmd =
        std::string(ROTORFTC_CLI) + " " + args + " > '" + out_file.string() + "' 2>&1";
    // The shell writes the output file before the limit is set.
    const std::string limited = "ulimit -f " + std::to_string(fsize / 512) + "; exec " + cmd;
    ::execl("/bin/sh", "sh", "-c", limited.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out_file)};
}

json read_json(const fs::path& p) { return json::parse(read_file(p)); }

// Hidden staging folders or temporaries left beside or inside `dir`.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const fs::path& d : {dir, dir.parent_path()}) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string n = it->path().filename().string();
      if (n.rfind(".rotorftc-staging-", 0) == 0 || n.rfind(".rotorftc-tmp-", 0) == 0)
        out.push_back(it->path().string());
    }
  }
  return out;
}

std::string short_run(const std::string& out, const std::string& extra = "") {
  return "run " + scenario("paper/fault40.yaml") + " --no-plot --set duration_s=" + kShort +
         " --out " + out + " " + extra;
}

// ---- full disk, failing writes ---------------------------------------------------------------

TEST(OutputSafety, AFailedWriteExitsFourNamesTheFileAndKeepsTheOldRun) {
  TempDir d("out_fsize");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out)).exit_code, 0);
  const std::string old_metrics = read_file(fs::path(out) / "metrics.json");
  const std::string old_log = read_file(fs::path(out) / "log.csv");
  ASSERT_GT(old_log.size(), 64u * 1024u);  // the log passes the limit below

  const CliResult r =
      run_cli_fsize(short_run(out, "--force --set seed=9"), 64 * 1024, d.path() / "output.txt");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("log.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;  // strerror(EFBIG)
  EXPECT_EQ(read_file(fs::path(out) / "metrics.json"), old_metrics);
  EXPECT_EQ(read_file(fs::path(out) / "log.csv"), old_log);
  EXPECT_TRUE(leftovers(out).empty());
}

TEST(OutputSafety, AReplayThatCannotWriteExitsFourAndLeavesNothing) {
  TempDir d("replay_fsize");
  std::string csv = "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n";
  for (int i = 0; i <= 20; ++i) csv += std::to_string(i) + ",5000,5000,5000,5000\n";
  write_file(d.path() / "cmd.csv", csv);
  const CliResult r = run_cli_fsize(
      "replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() + " --out " + d / "out",
      32 * 1024, d.path() / "output.txt");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("log.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d.path() / "out"));  // nothing half-written in its place
  EXPECT_TRUE(leftovers(d.path() / "out").empty());
}

TEST(OutputSafety, AFullTmpfsExitsFourAndKeepsTheOldRun) {
  TempDir d("out_tmpfs");
  const fs::path disk = d.path() / "disk";
  fs::create_directories(disk);
  if (::geteuid() != 0 ||
      ::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=400k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN); the injected "
                    "write failure above covers the same code";
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{disk};
  const std::string out = (disk / "out").string();
  ASSERT_EQ(run_cli(short_run(out, "--set log.rate_hz=10")).exit_code, 0);
  const std::string old_metrics = read_file(fs::path(out) / "metrics.json");
  const CliResult r = run_cli(short_run(out, "--force --set log.rate_hz=1000"));
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(fs::path(out) / "metrics.json"), old_metrics);
  EXPECT_TRUE(leftovers(out).empty());
}

// `rotorftc plot` that cannot write its figures' data: exit 4, the old figures intact.
TEST(OutputSafety, APlotThatCannotWriteKeepsTheOldFigures) {
  TempDir d("plot_fsize");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out)).exit_code, 0);
  ASSERT_EQ(run_cli("plot " + out).exit_code == 0 || true, true);  // gnuplot may be missing
  const fs::path gp = fs::path(out) / "figures" / "rates.gp";
  ASSERT_TRUE(fs::exists(gp));
  const std::string old = read_file(gp);
  const CliResult r = run_cli_fsize("plot " + out, 16 * 1024, d.path() / "output.txt");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(gp), old);
  EXPECT_TRUE(leftovers(fs::path(out) / "figures").empty());
}

// ---- symlinks --------------------------------------------------------------------------------

TEST(OutputSafety, ASymlinkedLogIsNeverWrittenThrough) {
  TempDir d("out_symlink");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out)).exit_code, 0);
  write_file(d.path() / "victim.txt", "not yours");
  fs::remove(fs::path(out) / "log.csv");
  fs::create_symlink(d.path() / "victim.txt", fs::path(out) / "log.csv");
  const CliResult r = run_cli(short_run(out, "--force"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(d.path() / "victim.txt"), "not yours");
  EXPECT_FALSE(fs::is_symlink(fs::path(out) / "log.csv"));
  EXPECT_NE(read_file(fs::path(out) / "log.csv").find("t_s,"), std::string::npos);
}

TEST(OutputSafety, AnOutputDirectoryThatIsASymlinkIsRefused) {
  TempDir d("out_dirlink");
  fs::create_directories(d.path() / "real");
  fs::create_directory_symlink(d.path() / "real", d.path() / "link");
  const CliResult r = run_cli(short_run(d / "link"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("symbolic link"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(d.path() / "real"));
}

// ---- --force replaces the old run whole ------------------------------------------------------

TEST(OutputSafety, ForceWithoutALogDropsTheOldLogAndFiguresButKeepsTheUsersFiles) {
  TempDir d("out_force_nolog");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out)).exit_code, 0);
  fs::create_directories(fs::path(out) / "figures");
  write_file(fs::path(out) / "figures" / "rates.png", "old figure");
  write_file(fs::path(out) / "notes.txt", "mine");
  const CliResult r = run_cli(short_run(out, "--force --set log.rate_hz=0"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(fs::path(out) / "log.csv"));  // plot would draw the old flight
  EXPECT_FALSE(fs::exists(fs::path(out) / "figures"));
  EXPECT_EQ(read_file(fs::path(out) / "notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(fs::path(out) / "metrics.json"));
  EXPECT_TRUE(leftovers(out).empty());
}

// A SIGKILL at any moment of a --force run leaves the old run or the new one, each whole: its
// scenario.yaml and metrics.json name the same run and its log ends where its metrics say.
TEST(OutputSafety, AKillDuringForceLeavesEitherTheOldOrTheNewRunWhole) {
  TempDir d("out_kill");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out, "--set name=old_run")).exit_code, 0);
  int saw_old = 0, saw_new = 0;
  for (const int delay_ms : {50, 200, 400, 700, 1000, 1500, 2500, 4000}) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string cmd =
          std::string(ROTORFTC_CLI) + " " + short_run(out, "--force --set name=new_run") +
          " > /dev/null 2>&1";
      ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    const json m = read_json(fs::path(out) / "metrics.json");
    const std::string name = m.at("scenario").get<std::string>();
    ASSERT_TRUE(name == "old_run" || name == "new_run") << name;
    (name == "old_run" ? saw_old : saw_new)++;
    EXPECT_NE(read_file(fs::path(out) / "scenario.yaml").find("name: " + name), std::string::npos)
        << "a mixture of two runs after a kill at " << delay_ms << " ms";
    const std::string log = read_file(fs::path(out) / "log.csv");
    ASSERT_FALSE(log.empty());
    EXPECT_EQ(log.back(), '\n') << "a cut log after a kill at " << delay_ms << " ms";
  }
  EXPECT_GT(saw_old + saw_new, 0);
  // The next run clears what the killed ones left.
  ASSERT_EQ(run_cli(short_run(out, "--force")).exit_code, 0);
  EXPECT_TRUE(leftovers(out).empty());
}

// ---- statuses and null metrics ---------------------------------------------------------------

TEST(OutputSafety, AFaultAfterTheEndGivesNullMetricsNeverMinusOne) {
  TempDir d("late_fault");
  const std::string out = d / "out";
  const CliResult r = run_cli(short_run(out, "--set faults.0.t_start_s=100"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("-1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fault after the end of the flight"), std::string::npos) << r.output;
  const json m = read_json(fs::path(out) / "metrics.json");
  for (const char* k : {"position_rmse_after_fault_m", "max_position_error_after_fault_m",
                        "recovery_time_s", "max_altitude_loss_m"})
    EXPECT_TRUE(m.at(k).is_null()) << k << " = " << m.at(k);
}

TEST(OutputSafety, AnOpenLoopReplayThatFallsIsCrashedNotCompleted) {
  TempDir d("replay_fall");
  // Rotors off for 20 s: free fall, about 2 km.
  write_file(d.path() / "cmd.csv",
             "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n0,0,0,0,0\n"
             "20,0,0,0,0\n");
  const CliResult r = run_cli("replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() +
                              " --log-rate-hz 0 --out " + d / "out");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const json s = read_json(d.path() / "out" / "summary.json");
  EXPECT_EQ(s.at("status"), "crashed");
  // Nothing falls faster than from rest in vacuum: 100 m take at least sqrt(2 * 100 / g) =
  // 4.5 s (drag and the rotors' idle thrust make it longer); well before the 20 s end.
  const double t = s.at("status_time_s").get<double>();
  EXPECT_GE(t, std::sqrt(2.0 * 100.0 / 9.81) - 1e-3);
  EXPECT_LT(t, 10.0);
  EXPECT_GT(s.at("final").at("position_m").at(2).get<double>(), 99.0);  // NED: z is down
}

TEST(OutputSafety, AReplayThatFlipsOverIsLostControlNotCompleted) {
  TempDir d("replay_flip");
  // Rotors 1 and 4 (one side of the quad) far faster than 2 and 3: a steady roll moment,
  // upside down within a second; with the crash altitude off it falls inverted.
  write_file(d.path() / "cmd.csv",
             "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n"
             "0,9000,3000,9000,3000\n10,9000,3000,9000,3000\n");
  const CliResult r = run_cli("replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() +
                              " --log-rate-hz 0 --crash-altitude -inf --out " + d / "out");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const json s = read_json(d.path() / "out" / "summary.json");
  EXPECT_NE(s.at("status"), "completed") << s.dump();
}

// ---- long names ------------------------------------------------------------------------------

TEST(OutputSafety, LongScenarioNamesAreWrittenWhole) {
  for (const std::size_t n : {std::size_t{460}, std::size_t{5000}}) {
    TempDir d("long_name_" + std::to_string(n));
    const std::string name(n, 'x');
    const CliResult r = run_cli(short_run(d / "out", "--set name=" + name));
    ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 400);
    EXPECT_NE(r.output.find(name + ": completed at t = "), std::string::npos);
    const json m = read_json(d.path() / "out" / "metrics.json");
    EXPECT_EQ(m.at("scenario").get<std::string>(), name);
    EXPECT_EQ(m.at("status"), "completed");
  }
}

// ---- bounded resources -----------------------------------------------------------------------

TEST(OutputSafety, AHugeLogIsRefusedBeforeTheRunUnlessAllowed) {
  TempDir d("huge_log");
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli("run " + scenario("paper/fault40.yaml") +
                              " --no-plot --set duration_s=1e6 --out " + d / "out");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--allow-large-log"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GB"), std::string::npos) << r.output;
  EXPECT_LT(s, 20.0);
  EXPECT_FALSE(fs::exists(d.path() / "out"));
}

TEST(OutputSafety, AReplayCommandTableEndingAtAMillionSecondsIsRefusedAtOnce) {
  TempDir d("replay_long");
  write_file(d.path() / "cmd.csv",
             "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n0,5000,5000,5000,"
             "5000\n1000000,5000,5000,5000,5000\n");
  for (const char* rate : {"100", "0"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const CliResult r = run_cli("replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() +
                                " --log-rate-hz " + rate + " --out " + d / "out");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("1e+06 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--duration"), std::string::npos) << r.output;
    EXPECT_LT(s, 20.0);
    EXPECT_FALSE(fs::exists(d.path() / "out"));
  }
}

TEST(OutputSafety, JobsAboveFourTimesTheHardwareThreadsAreRefused) {
  TempDir d("jobs_cap");
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const CliResult r = run_cli("paper --no-plot --jobs " + std::to_string(4 * hw + 1) +
                              " --out " + d / "out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--jobs " + std::to_string(4 * hw + 1)), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("at most " + std::to_string(4 * hw)), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d.path() / "out"));
}

// ---- statuses, limits and titles checked by trying them -------------------------------------

TEST(OutputSafety, ATumblingFlightIsLostControlNotCompleted) {
  TempDir d("tumble");
  // Rotor 1 lost, the ground removed: the cascade cannot hold the quad, which turns over.
  const CliResult r = run_cli("run " + scenario("paper/fault40.yaml") +
                              " --no-plot --set faults.0.loss=1 --set sim.crash_altitude_m=-1e9 "
                              "--set duration_s=20 --set log.rate_hz=0 --out " + d / "out");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const json m = read_json(d.path() / "out" / "metrics.json");
  EXPECT_EQ(m.at("status"), "lost_control");
  EXPECT_GT(m.at("max_tilt_rad").get<double>(), M_PI / 2);  // past the horizon
}

TEST(OutputSafety, MoreThanSixtyFourWaypointsAreRefusedAtOnceAndSixtyFourRerun) {
  TempDir d("waypoints");
  auto list = [](int n) {
    std::string l = "[";
    for (int i = 0; i < n; ++i) {
      if (i > 0) l.push_back(',');
      l.append("{position_m: [").append(std::to_string(i)).append(",0,-1]}");
    }
    l.push_back(']');
    return l;
  };
  const std::string head =
      "run --no-plot --set trajectory.type=waypoints --set duration_s=1 --set ";
  const CliResult many =
      run_cli(head + "'trajectory.waypoints.points=" + list(65) + "' --out " + d / "many");
  EXPECT_EQ(many.exit_code, 2) << many.output;
  EXPECT_NE(many.output.find("65 items: expected at most 64"), std::string::npos);
  EXPECT_FALSE(fs::exists(d.path() / "many"));
  std::string sets;
  for (int i = 0; i <= 64; ++i)
    sets += " --set 'trajectory.waypoints.points." + std::to_string(i) + ".position_m=[" +
            std::to_string(i) + ",0,-1]'";
  const CliResult one_by_one =
      run_cli("run --no-plot --set trajectory.type=waypoints --set duration_s=1" + sets +
              " --out " + d / "one_by_one");
  EXPECT_EQ(one_by_one.exit_code, 2) << one_by_one.output;
  EXPECT_NE(one_by_one.output.find("points.64"), std::string::npos) << one_by_one.output;
  ASSERT_EQ(run_cli(head + "'trajectory.waypoints.points=" + list(64) + "' --out " + d / "ok")
                .exit_code,
            0);
  const CliResult again = run_cli("run " + d / "ok/scenario.yaml" + " --no-plot --out " + d / "again");
  EXPECT_EQ(again.exit_code, 0) << again.output;  // the written scenario.yaml is accepted
}

TEST(OutputSafety, FigureTitlesSayTheFaultAsFlownWithSet) {
  TempDir d("titles");
  const CliResult r = run_cli("run " + scenario("paper/fault40.yaml") +
                              " --set faults.0.loss=0.45 --set duration_s=" + kShort +
                              " --set faults.0.t_start_s=1 --out " + d / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("drawing figures"), std::string::npos) << r.output;  // says so
  const std::string gp = read_file(d.path() / "out" / "figures" / "rates.gp");
  EXPECT_NE(gp.find("fault40 (45% loss): body rates"), std::string::npos) << gp.substr(0, 2000);
  EXPECT_EQ(gp.find("40% loss"), std::string::npos);
  // The scripts name the directory they are in, not the staging directory they were drawn in.
  EXPECT_EQ(gp.find(".rotorftc-staging-"), std::string::npos);
}

TEST(OutputSafety, TheReadmeReplayExampleRunsAsWritten) {
  const std::string readme = read_file(fs::path(ROTORFTC_SOURCE_DIR) / "README.md");
  const auto at = readme.find("rotorftc replay ");
  ASSERT_NE(at, std::string::npos);
  std::string line = readme.substr(at + 9, readme.find('\n', at) - at - 9);
  const auto out = line.find(" --out ");
  ASSERT_NE(out, std::string::npos) << line;
  TempDir d("readme_replay");
  line = line.substr(0, out) + " --out " + d / "out";
  const CliResult r = run_cli_in(ROTORFTC_SOURCE_DIR, line);
  EXPECT_EQ(r.exit_code, 0) << line << "\n" << r.output;
  EXPECT_EQ(read_json(d.path() / "out" / "summary.json").at("status"), "completed");
}

// ---- portable run directories ----------------------------------------------------------------

TEST(OutputSafety, AMovedRunDirectoryRerunsByteIdentically) {
  TempDir d("portable");
  ASSERT_EQ(run_cli(short_run(d / "a", "--set log.rate_hz=50")).exit_code, 0);
  fs::rename(d.path() / "a", d.path() / "moved");
  // Rerun from another working directory: nothing in scenario.yaml points back.
  const CliResult r = run_cli("run " + d / "moved/scenario.yaml" + " --no-plot --out " + d / "b");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(d.path() / "moved" / "log.csv"), read_file(d.path() / "b" / "log.csv"));
  EXPECT_EQ(read_file(d.path() / "moved" / "scenario.yaml"),
            read_file(d.path() / "b" / "scenario.yaml"));
  EXPECT_EQ(read_file(d.path() / "moved" / "scenario.yaml").find(ROTORFTC_SOURCE_DIR),
            std::string::npos);
}

// 0.1 is written 0.1, not 0.10000000000000001; log times are k dt as printed (28.9, not
// 28.900000000000002): no number in scenario.yaml or log.csv's time column has 15 or more
// significant digits when the inputs have few.
TEST(OutputSafety, NumbersAreWrittenInShortestRoundTripForm) {
  TempDir d("shortest");
  ASSERT_EQ(run_cli(short_run(d / "out", "--set initial.offset_m=[0.1,0.2,0.3]")).exit_code, 0);
  auto long_digits = [](const std::string& field) {
    int digits = 0;
    for (const char c : field) {
      if (c == 'e' || c == 'E') break;
      digits += c >= '0' && c <= '9';
    }
    return digits >= 15;
  };
  const std::string yaml = read_file(d.path() / "out" / "scenario.yaml");
  std::string token;
  for (const char c : yaml + "\n") {
    if ((c >= '0' && c <= '9') || c == '.' || c == '-' || c == 'e') {
      token += c;
      continue;
    }
    EXPECT_FALSE(long_digits(token)) << "scenario.yaml: " << token;
    token.clear();
  }
  EXPECT_NE(yaml.find("[0.1, 0.2, 0.3]"), std::string::npos);
  std::istringstream log(read_file(d.path() / "out" / "log.csv"));
  std::string line;
  std::getline(log, line);
  int rows = 0;
  while (std::getline(log, line)) {
    const std::string t = line.substr(0, line.find(','));
    EXPECT_FALSE(long_digits(t)) << "log.csv t_s: " << t;
    ++rows;
  }
  EXPECT_GT(rows, 100);
}

}  // namespace
}  // namespace rotorftc::testing
