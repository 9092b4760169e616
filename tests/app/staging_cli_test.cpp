// Outputs rotorftc cleans up after, and what it must never clean (issue 23, items 1, 7 and 8),
// each test the failure it prevents: a staging name that is a symbolic link made a run delete
// the files it pointed to; a killed `plot` left its staging folder for good (carried into the
// next run by --force); --force over a read-only run left the old run behind, hidden; a killed
// run, paper or plot left gnuplot running; exit codes that disagreed with docs/cli.md.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;

std::string scenario(const std::string& name) {
  return std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/" + name;
}

std::string short_run(const std::string& out, const std::string& extra = "") {
  return "run " + scenario("paper/fault40.yaml") + " --no-plot --set duration_s=1 --out " + out +
         " " + extra;
}

// The host part of a staging name, as docs/cli.md gives it (.rotorftc-staging-HOST-PID-N:
// anything but letters, digits and dots in the host name becomes '_').
std::string host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  std::string h(buf);
  for (char& c : h)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.') c = '_';
  return h.empty() ? "host" : h;
}

long dead_pid() {
  for (long p = 999998; p > 1000; --p)
    if (::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH) return p;
  return 999998;
}

std::string staging_name(long pid, int n) {
  return ".rotorftc-staging-" + host() + "-" + std::to_string(pid) + "-" + std::to_string(n);
}

// Hidden staging folders or temporaries in `dir`.
std::vector<std::string> staging_in(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(".rotorftc-staging", 0) == 0 || n.rfind(".rotorftc-tmp-", 0) == 0)
      out.push_back(it->path().string());
  }
  return out;
}

const std::vector<std::string> kVictimFiles = {"log.csv", "metrics.json", "summary.md", "keep.txt",
                                               "runs/007/log.csv"};

fs::path make_victim(const fs::path& v) {
  fs::create_directories(v / "runs" / "007");
  fs::create_directories(v / "figures");
  for (const auto& f : kVictimFiles) write_file(v / f, "x");
  return v;
}

// ---- item 1: nothing is removed through a link ----------------------------------------------

// The exploit, under a temporary folder: anyone who can write to the parent of --out
// plants a link named like a dead process's staging directory, pointing at the victim's folder.
TEST(Staging, ASymlinkNamedLikeAStaleStageIsNeverFollowed) {
  TempDir d("staging_link");
  const fs::path victim = make_victim(d.path() / "v");
  fs::create_directories(d.path() / "p");
  const long pid = dead_pid();
  const fs::path link = d.path() / "p" / staging_name(pid, 0);
  fs::create_directory_symlink(victim, link);
  const CliResult r = run_cli(short_run(d / "p/r"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("symbolic link"), std::string::npos) << r.output;
  for (const auto& f : kVictimFiles) EXPECT_EQ(read_file(victim / f), "x") << f;
  EXPECT_TRUE(fs::exists(victim / "figures"));
  EXPECT_TRUE(fs::is_symlink(link));  // left alone

  // A real directory of that name that rotorftc did not make (no marker) is left alone too.
  const fs::path plain = d.path() / "p" / staging_name(pid, 1);
  fs::create_directories(plain / "figures");
  write_file(plain / "log.csv", "mine");
  const CliResult r2 = run_cli(short_run(d / "p/r2"));
  EXPECT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_NE(r2.output.find("no rotorftc marker"), std::string::npos) << r2.output;
  EXPECT_EQ(read_file(plain / "log.csv"), "mine");
  EXPECT_TRUE(fs::exists(plain / "figures"));
}

// ---- killed commands: gnuplot and staging leftovers ------------------------------------------

// A gnuplot that writes its pid and then waits, as a long render would.
fs::path slow_gnuplot(const fs::path& dir) {
  const fs::path gp = dir / "slow_gnuplot";
  write_file(gp, "#!/bin/sh\necho $$ > '" + (dir / "gnuplot.pid").string() + "'\nexec sleep 30\n");
  fs::permissions(gp, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  return gp;
}

// The CLI as a direct child (no shell), with ROTORFTC_GNUPLOT set and its output discarded.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& gnuplot) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("ROTORFTC_GNUPLOT", gnuplot.c_str(), 1);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv{const_cast<char*>(ROTORFTC_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(ROTORFTC_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

// The pid the slow gnuplot wrote, or -1 when none started within `seconds` (or `cli` ended).
pid_t gnuplot_pid(const fs::path& dir, pid_t cli, int seconds) {
  const fs::path f = dir / "gnuplot.pid";
  for (int i = 0; i < seconds * 20; ++i) {
    const std::string text = read_file(f);
    if (!text.empty() && text.back() == '\n') return static_cast<pid_t>(std::stol(text));
    if (::waitpid(cli, nullptr, WNOHANG) == cli) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return -1;
}

// True when `pid` is gone within `seconds`: reaped here (this test is the subreaper of orphans)
// or by its parent. A bound for a hang, not a timing assertion.
bool gone_within(pid_t pid, int seconds) {
  for (int i = 0; i < seconds * 20; ++i) {
    const pid_t r = ::waitpid(pid, nullptr, WNOHANG);
    if (r == pid) return true;
    if (r < 0 && errno == ECHILD && ::kill(pid, 0) != 0 && errno == ESRCH) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);  // a leftover of a failed test
  ::waitpid(pid, nullptr, 0);
  return false;
}

struct Subreaper {
  Subreaper() { ::prctl(PR_SET_CHILD_SUBREAPER, 1); }
  ~Subreaper() { ::prctl(PR_SET_CHILD_SUBREAPER, 0); }
};

// SIGTERM, SIGINT or SIGKILL of run, paper or plot while gnuplot draws: gnuplot dies with it
// (it was left running as an orphan), and a caught signal still ends the CLI by that signal.
TEST(Staging, AKilledCommandLeavesNoGnuplotRunning) {
  const Subreaper subreaper;
  TempDir d("orphan");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out)).exit_code, 0);
  fs::create_directories(d.path() / "scenarios");
  write_file(d.path() / "scenarios" / "one.yaml",
             "base: " + scenario("paper/healthy.yaml") + "\nname: one\n");
  const fs::path gp = slow_gnuplot(d.path());
  struct Case {
    std::vector<std::string> args;
    int sig;
  };
  const std::vector<Case> cases = {
      {{"plot", out}, SIGTERM},
      {{"plot", out}, SIGKILL},
      {{"plot", out}, SIGINT},
      {{"run", "--set", "duration_s=1", "--force", "--out", out}, SIGTERM},
      {{"run", "--set", "duration_s=1", "--force", "--out", out}, SIGKILL},
      {{"paper", "--scenarios", d / "scenarios", "--seeds", "1", "--jobs", "1", "--set",
        "duration_s=1", "--force", "--out", d / "paper"},
       SIGKILL},
      {{"paper", "--scenarios", d / "scenarios", "--seeds", "1", "--jobs", "1", "--set",
        "duration_s=1", "--force", "--out", d / "paper"},
       SIGTERM}};
  for (const auto& c : cases) {
    const std::string what = c.args[0] + " killed by signal " + std::to_string(c.sig);
    fs::remove(d.path() / "gnuplot.pid");
    const pid_t cli = spawn_cli(c.args, gp);
    const pid_t child = gnuplot_pid(d.path(), cli, 60);
    ASSERT_GT(child, 0) << what << ": gnuplot never started";
    ::kill(cli, c.sig);
    int status = 0;
    ASSERT_EQ(::waitpid(cli, &status, 0), cli);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == c.sig) << what << ": " << status;
    EXPECT_TRUE(gone_within(child, 20)) << what << ": gnuplot " << child << " still running";
  }
}

// A killed `plot` left DIR/.rotorftc-staging-* (2.4 MB of figures) that no later plot removed
// and that `run --force` carried into the new run.
TEST(Staging, AKilledPlotLeavesNothingForTheNextPlotOrRunToCarry) {
  const Subreaper subreaper;
  TempDir d("killed_plot");
  const fs::path out = d.path() / "out";
  ASSERT_EQ(run_cli(short_run(out.string())).exit_code, 0);
  const fs::path gp = slow_gnuplot(d.path());
  for (const std::string next : {"plot", "run --force"}) {
    fs::remove(d.path() / "gnuplot.pid");
    const pid_t cli = spawn_cli({"plot", out.string()}, gp);
    const pid_t child = gnuplot_pid(d.path(), cli, 60);
    ASSERT_GT(child, 0) << "gnuplot never started";
    ::kill(cli, SIGKILL);
    ::waitpid(cli, nullptr, 0);
    ::kill(child, SIGKILL);
    gone_within(child, 20);
    ASSERT_FALSE(staging_in(out).empty()) << "the killed plot left no stage to clear";
    const CliResult r = next == "plot"
                            ? run_command("ROTORFTC_GNUPLOT=/bin/true " +
                                          std::string(ROTORFTC_CLI) + " plot " + out.string())
                            : run_cli(short_run(out.string(), "--force"));
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
    EXPECT_TRUE(staging_in(out).empty()) << next << " left " << staging_in(out)[0];
    EXPECT_TRUE(staging_in(out / "figures").empty()) << next;
    EXPECT_TRUE(staging_in(d.path()).empty()) << next;
    EXPECT_EQ(r.output.find("rotorftc: warning"), std::string::npos) << r.output;
  }
}

// ---- --force over an old run rotorftc cannot change ------------------------------------------

// The CLI as an unprivileged user when this test runs as root (root ignores permissions).
std::string as_user() {
  return ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
}

// `run --force` over a read-only (0555) old run exited 0 and left the old run, 2.5 MB, as a
// hidden staging directory for good; a read-only figures/ inside did the same. Now: exit 4
// before anything is written, naming the directory, and the old run as it was.
TEST(Staging, ForceOverARunThatCannotBeChangedIsRefusedBeforeTheRun) {
  if (::geteuid() == 0 && run_command(as_user() + ROTORFTC_CLI + " --version").exit_code != 0)
    GTEST_SKIP() << "cannot run the CLI as an unprivileged user (setpriv) here";
  // A checkout under a directory only root may enter (mktemp -d is 0700) hides the scenario
  // files from that user: the run would fail as bad input, not as the case this test is about.
  if (::geteuid() == 0 &&
      run_command(as_user() + "test -r " + scenario("paper/fault40.yaml")).exit_code != 0)
    GTEST_SKIP() << "the unprivileged user (setpriv) cannot read "
                 << scenario("paper/fault40.yaml");
  TempDir d("readonly");
  ASSERT_EQ(::chown(d.path().c_str(), 65534, 65534) == 0 || ::geteuid() != 0, true);
  const fs::path out = d.path() / "out";
  const auto cli = [&](const std::string& args) {
    return run_command(as_user() + ROTORFTC_CLI + " " + args);
  };
  ASSERT_EQ(cli(short_run(out.string())).exit_code, 0);
  const std::string old_metrics = read_file(out / "metrics.json");
  ASSERT_EQ(run_command(as_user() + "mkdir -p " + (out / "figures").string()).exit_code, 0);
  write_file(out / "figures" / "rates.png", "old figure");
  for (const fs::path& locked : {out, out / "figures"}) {
    const std::string before = read_file(out / "metrics.json");
    ::chmod(locked.c_str(), 0555);
    const CliResult r = cli(short_run(out.string(), "--force --set seed=9"));
    ::chmod(locked.c_str(), 0755);
    EXPECT_EQ(r.exit_code, 4) << r.output;
    EXPECT_NE(r.output.find(locked.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("Permission denied"), std::string::npos) << r.output;
    EXPECT_EQ(read_file(out / "metrics.json"), before);
    EXPECT_TRUE(staging_in(d.path()).empty()) << staging_in(d.path())[0];
    EXPECT_TRUE(staging_in(out).empty());
    EXPECT_EQ(read_file(out / "figures" / "rates.png"), "old figure");
  }
  EXPECT_EQ(read_file(out / "metrics.json"), old_metrics);
}

// ---- item 8: exit codes as docs/cli.md gives them --------------------------------------------

// `view` that cannot write its page exited 2 (bad input); a failure to write is 4.
TEST(Staging, AViewThatCannotWriteItsPageExitsFour) {
  TempDir d("view_io");
  const std::string out = d / "out";
  ASSERT_EQ(run_cli(short_run(out, "--set log.rate_hz=100")).exit_code, 0);
  const CliResult missing = run_cli("view " + out + " --out " + d / "no/such/folder/v.html");
  EXPECT_EQ(missing.exit_code, 4) << missing.output;
  EXPECT_NE(missing.output.find("I/O error"), std::string::npos) << missing.output;
  // A write that fails midway (RLIMIT_FSIZE: write(2) fails with EFBIG, as on a full disk).
  const CliResult big =
      run_command("trap '' XFSZ; ulimit -f 8; exec " + std::string(ROTORFTC_CLI) + " view " + out);
  EXPECT_EQ(big.exit_code, 4) << big.output;
  EXPECT_NE(big.output.find("File too large"), std::string::npos) << big.output;
  EXPECT_FALSE(fs::exists(fs::path(out) / "view.html"));
}

// --out on a regular file gave 4 for campaign and merge but 2 for run and paper: it is bad
// input (2) for every command, and the file is untouched.
TEST(Staging, OutOnARegularFileIsBadInputForEveryCommand) {
  TempDir d("out_file");
  const std::string f = d / "file";
  write_file(f, "mine");
  write_file(d.path() / "cmd.csv",
             "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n"
             "0,4000,4000,4000,4000\n1,4000,4000,4000,4000\n");
  const std::string quick = std::string(ROTORFTC_SOURCE_DIR) + "/campaigns/quick.yaml";
  for (const std::string& cmd :
       {short_run(f), "paper --scenarios " + scenario("paper") + " --seeds 1 --no-plot --out " + f,
        "replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() + " --out " + f,
        "campaign " + quick + " --out " + f, "campaign " + quick + " --resume --out " + f,
        "campaign " + quick + " --force --out " + f, "merge " + d / "x" + " --out " + f}) {
    const CliResult r = run_cli(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("not a directory"), std::string::npos) << cmd << "\n" << r.output;
    EXPECT_EQ(read_file(f), "mine") << cmd;
  }
}

}  // namespace
}  // namespace rotorftc::testing

namespace rotorftc::testing {
namespace {

// campaign --force and merge --force clear the outputs they wrote before; an output replaced by
// a link to someone else's folder (runs/ -> the victim) is unlinked, never followed, and the
// folder rotorftc moves them into carries its marker, so a kill leaves nothing a later run must
// leave alone.
TEST(Staging, CampaignAndMergeForceNeverRemoveThroughALink) {
  TempDir d("force_link");
  const fs::path victim = make_victim(d.path() / "v");
  const std::string quick = std::string(ROTORFTC_SOURCE_DIR) + "/campaigns/quick.yaml";
  const std::string out = (d.path() / "c").string();
  ASSERT_EQ(run_cli("campaign " + quick + " --no-plot --out " + out).exit_code, 0);
  fs::remove_all(fs::path(out) / "figures");
  fs::create_directory_symlink(victim, fs::path(out) / "figures");
  CliResult r = run_cli("campaign " + quick + " --no-plot --force --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const auto& f : kVictimFiles) EXPECT_EQ(read_file(victim / f), "x") << f;
  EXPECT_TRUE(staging_in(out).empty()) << staging_in(out).front();

  const std::string merged = (d.path() / "m").string();
  ASSERT_EQ(run_cli("merge " + out + " --no-plot --out " + merged).exit_code, 0);
  fs::remove_all(fs::path(merged) / "figures");
  fs::create_directory_symlink(victim, fs::path(merged) / "figures");
  r = run_cli("merge " + out + " --no-plot --force --out " + merged);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const auto& f : kVictimFiles) EXPECT_EQ(read_file(victim / f), "x") << f;
}

}  // namespace
}  // namespace rotorftc::testing
