// Hostile input at the command line, each test written as the failure it prevents: usage errors
// that exited with CLI11's codes (104-114) instead of 2, inputs that gave exit 3 (an internal
// error) instead of a clear message and exit 2, and inputs that were read whole without bound
// (/dev/zero, a FIFO that never ends, a file past the cap, a `runs:` count that allocated 12 GB).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <functional>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;

// Runs a whole shell command line (pipes, redirections) with the CLI as $R.
CliResult run_shell(const std::string& script) {
  return run_command("R='" + std::string(ROTORFTC_CLI) + "'; " + script);
}

double seconds_of(const std::function<CliResult()>& f, CliResult* out) {
  const auto t0 = std::chrono::steady_clock::now();
  *out = f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- usage errors: exit 2 with the unknown thing named

TEST(UsageErrors, UnknownCommandIsNamedWithTheListOfCommands) {
  const CliResult r = run_cli("frobnicate");
  expect_input_error(r, {"unknown command 'frobnicate'", "replay", "run", "campaign", "keys"});
}

TEST(UsageErrors, NoCommandSaysOneIsRequiredAndListsThem) {
  const CliResult r = run_cli("");
  expect_input_error(r, {"a command is required", "run", "merge"});
}

TEST(UsageErrors, UnknownOptionIsNamedWithItsCommand) {
  TempDir d("usage_opt");
  const CliResult r = run_cli("run --frob --out " + d / "o");
  expect_input_error(r, {"run: unknown option '--frob'", "rotorftc run --help"});
}

TEST(UsageErrors, MissingValueAndMissingRequiredOptionExitTwo) {
  expect_input_error(run_cli("run --out"), {"--out"});
  expect_input_error(run_cli("run"), {"--out is required"});
  expect_input_error(run_cli("replay --out x"), {"commands"});
  expect_input_error(run_cli("campaign --jobs many --out x"), {"--jobs"});
}

TEST(UsageErrors, HelpAndVersionStillExitZero) {
  EXPECT_EQ(run_cli("--help").exit_code, 0);
  EXPECT_EQ(run_cli("--version").exit_code, 0);
  EXPECT_EQ(run_cli("merge --help").exit_code, 0);
}

TEST(Help, EveryCommandShowsExamplesAndRunPointsToKeys) {
  for (const char* c :
       {"run", "replay", "plot", "paper", "campaign", "merge", "keys", "view", "controllability"}) {
    const CliResult r = run_cli(std::string(c) + " --help");
    EXPECT_EQ(r.exit_code, 0) << c;
    EXPECT_NE(r.output.find("Examples:\n  rotorftc " + std::string(c)), std::string::npos)
        << c << ": " << r.output;
  }
  EXPECT_NE(run_cli("run --help").output.find("rotorftc keys"), std::string::npos);
}

TEST(Help, TopLevelHelpStatesTheExitCodes) {
  const CliResult r = run_cli("--help");
  for (const char* f : {"0 success", "2 bad input or usage", "3 internal", "4 I/O failure"})
    EXPECT_NE(r.output.find(f), std::string::npos) << f << ": " << r.output;
}

// ---- keys --json

TEST(KeysJson, ParsesAndHoldsEveryKeyOfTheMarkdownTableWithADefaultInItsRange) {
  const CliResult j = run_cli("keys --json");
  ASSERT_EQ(j.exit_code, 0) << j.output;
  const nlohmann::json doc = nlohmann::json::parse(j.output);  // throws: the test fails
  ASSERT_TRUE(doc.at("keys").is_array());
  std::set<std::string> json_keys;
  for (const auto& k : doc.at("keys")) {
    for (const char* field : {"key", "type", "unit", "default", "range", "description"})
      EXPECT_TRUE(k.contains(field)) << k.dump();
    json_keys.insert(k.at("key").get<std::string>());
    EXPECT_FALSE(k.at("description").get<std::string>().empty()) << k.at("key");
    // A default outside its own range would be refused by the parser it documents.
    const auto& r = k.at("range");
    const auto& d = k.at("default");
    if (r.is_object() && d.is_number()) {
      const double v = d.get<double>();
      if (!r.at("min").is_null()) {
        EXPECT_TRUE(r.at("min_inclusive").get<bool>() ? v >= r.at("min").get<double>()
                                                      : v > r.at("min").get<double>())
            << k.dump();
      }
      if (!r.at("max").is_null()) {
        EXPECT_TRUE(r.at("max_inclusive").get<bool>() ? v <= r.at("max").get<double>()
                                                      : v < r.at("max").get<double>())
            << k.dump();
      }
    }
    if (k.contains("choices") && d.is_string()) {
      const auto& c = k.at("choices");
      EXPECT_NE(std::find(c.begin(), c.end(), d), c.end()) << k.dump();
    }
  }
  // Every key row of the Markdown table (`| \`key\` | type | ...`) is in the JSON.
  const CliResult md = run_cli("keys");
  std::istringstream in(md.output);
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string key = line.substr(3, line.find('`', 3) - 3);
    if (line.find("| list |") != std::string::npos) continue;  // lists are under "lists"
    ++rows;
    EXPECT_TRUE(json_keys.count(key)) << key;
  }
  EXPECT_EQ(rows, json_keys.size());
  EXPECT_TRUE(json_keys.count("duration_s"));
}

// ---- inputs that gave exit 3

TEST(HostileInput, NonUtf8ScenarioNameIsABadInputNotAnInternalError) {
  TempDir d("nonutf8_run");
  write_file(d / "s.yaml", "name: \"\xff\xfe\"\n" + kQuick);
  expect_input_error(run_cli("run " + d / "s.yaml" + " --no-plot --out " + d / "o"),
                     {"s.yaml:1", "not valid UTF-8"});
  EXPECT_FALSE(fs::exists(d.path() / "o" / "metrics.json"));
  // The same name given with --set.
  expect_input_error(
      run_shell("$R run --set \"name=$(printf '\\377')\" --no-plot --out " + d / "o3"),
      {"not valid UTF-8"});
}

TEST(HostileInput, NonUtf8CampaignAndPaperNamesAreBadInput) {
  TempDir d("nonutf8_names");
  write_file(d / "c.yaml", "name: \"\xff\"\nbase: " + paper_scenario("fault50.yaml") +
                               "\nset:\n  duration_s: 1\ngrid:\n  faults.0.loss: [0.1]\n");
  expect_input_error(run_cli("campaign " + d / "c.yaml" + " --no-plot --out " + d / "co"),
                     {"c.yaml:1", "not valid UTF-8"});
  // A scenario file whose name is not UTF-8 (the name of the paper's runs).
  fs::create_directories(d.path() / "sc");
  write_file((d.path() / "sc" / "ok.yaml").string(), kQuick);
  write_file((d.path() / "sc").string() + "/\xff.yaml", kQuick);
  expect_input_error(run_cli("paper --scenarios " + d / "sc" + " --no-plot --out " + d / "po"),
                     {"not valid UTF-8"});
}

TEST(HostileInput, ComplexYamlKeysAreBadInputInScenariosAndCampaigns) {
  TempDir d("complex_keys");
  write_file(d / "s.yaml", "? [a, b]\n: 1\n");
  expect_input_error(run_cli("run " + d / "s.yaml" + " --no-plot --out " + d / "o"),
                     {"s.yaml:1", "a plain key name"});
  const std::string base = "base: " + paper_scenario("fault50.yaml") + "\n";
  write_file(d / "c1.yaml", "name: c\n" + base + "? [x]\n: 1\ngrid:\n  faults.0.loss: [0.1]\n");
  expect_input_error(run_cli("campaign " + d / "c1.yaml" + " --out " + d / "c1"),
                     {"c1.yaml:3", "a plain key name"});
  write_file(d / "c2.yaml", "name: c\n" + base + "grid:\n  ? [x]\n  : [1]\n");
  expect_input_error(run_cli("campaign " + d / "c2.yaml" + " --out " + d / "c2"),
                     {"c2.yaml:4", "a plain key name"});
  write_file(
      d / "c3.yaml",
      "name: c\n" + base + "sample:\n  samples: 2\n  keys:\n    faults.0.loss: {? [u]: [0, 1]}\n");
  expect_input_error(run_cli("campaign " + d / "c3.yaml" + " --out " + d / "c3"),
                     {"c3.yaml", "a plain key name"});
}

TEST(HostileInput, AUnitGivenAsAListIsBadInput) {
  TempDir d("unit_list");
  std::string vehicle = read_file(vehicle_path());
  const auto at = vehicle.find("unit: kg");
  ASSERT_NE(at, std::string::npos);
  vehicle.replace(at, 8, "unit: [kg]");
  write_file(d / "v.yaml", vehicle);
  expect_input_error(run_cli("run --set vehicle=" + d / "v.yaml" + " --no-plot --out " + d / "o"),
                     {"v.yaml:", "unit = [kg]", "expected 'kg'"});
  expect_input_error(run_cli("controllability " + d / "v.yaml"), {"unit = [kg]"});
}

TEST(HostileInput, ABaseThatIsASymlinkLoopIsBadInput) {
  TempDir d("symlink_loop");
  fs::create_symlink(d / "loop2.yaml", d / "loop1.yaml");
  fs::create_symlink(d / "loop1.yaml", d / "loop2.yaml");
  write_file(d / "s.yaml", "base: loop1.yaml\n");
  expect_input_error(run_cli("run " + d / "s.yaml" + " --no-plot --out " + d / "o"),
                     {"loop1.yaml", "symbolic links"});
  write_file(d / "c.yaml", "name: c\nbase: loop1.yaml\ngrid:\n  faults.0.loss: [0.1]\n");
  expect_input_error(run_cli("campaign " + d / "c.yaml" + " --out " + d / "c"),
                     {"c.yaml:2", "loop1.yaml"});
}

TEST(HostileInput, AScenarioFromAPipeIsReadToItsEnd) {
  TempDir d("pipe");
  write_file(d / "s.yaml", "name: piped\n" + kQuick);
  const CliResult r =
      run_shell("cat " + d / "s.yaml" + " | $R run /dev/stdin --no-plot --out " + d / "o");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("piped: completed"), std::string::npos) << r.output;
  // A named FIFO with a writer that comes and goes.
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  const CliResult f = run_shell("(sleep 1; cat " + d / "s.yaml" + " > " + d / "fifo" +
                                ") & $R run " + d / "fifo" + " --no-plot --out " + d / "o2");
  EXPECT_EQ(f.exit_code, 0) << f.output;
  EXPECT_NE(f.output.find("piped: completed"), std::string::npos) << f.output;
}

TEST(HostileInput, AFifoWithNoWriterIsRefusedInsteadOfHanging) {
  TempDir d("fifo_idle");
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  CliResult r;
  const double s = seconds_of(
      [&] { return run_shell("timeout 60 $R run " + d / "fifo" + " --no-plot --out " + d / "o"); },
      &r);
  expect_input_error(r, {"fifo", "sent nothing"});
  EXPECT_LT(s, 30.0);  // refused after the idle timeout (10 s), well before `timeout` kills it
}

TEST(HostileInput, EndlessInputsAreRefusedQuicklyWithoutReadingThemWhole) {
  TempDir d("endless");
  CliResult r;
  double s = seconds_of([&] { return run_cli("run /dev/zero --no-plot --out " + d / "o1"); }, &r);
  expect_input_error(r, {"/dev/zero", "binary content"});
  EXPECT_LT(s, 10.0);
  // An endless text stream through a FIFO: refused at the YAML cap (1 MiB).
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  s = seconds_of(
      [&] {
        return run_shell("(yes 'duration_s: 1' > " + d / "fifo" +
                         " 2>/dev/null &) ; timeout 60 $R run " + d / "fifo" + " --no-plot --out " +
                         d / "o2");
      },
      &r);
  expect_input_error(r, {"fifo", "larger than the limit of 1 MiB"});
  EXPECT_LT(s, 30.0);
  s = seconds_of(
      [&] {
        return run_cli("replay /dev/zero --vehicle " + vehicle_path() + " --out " + d / "o3");
      },
      &r);
  expect_input_error(r, {"/dev/zero", "binary content"});
  EXPECT_LT(s, 10.0);
}

TEST(HostileInput, FilesPastTheCapAreRefusedAtOnceFromTheirSize) {
  TempDir d("oversized");
  // Sparse files: their size is what is refused, before a byte is read.
  write_file(d / "big.yaml", "");
  fs::resize_file(d / "big.yaml", (std::uintmax_t{1} << 20) + 1);
  write_file(d / "big.csv", "");
  fs::resize_file(d / "big.csv", (std::uintmax_t{512} << 20) + 1);
  CliResult r;
  double s = seconds_of(
      [&] { return run_cli("run " + d / "big.yaml" + " --no-plot --out " + d / "o"); }, &r);
  expect_input_error(r, {"big.yaml", "larger than the limit of 1 MiB"});
  EXPECT_LT(s, 5.0);
  s = seconds_of(
      [&] {
        return run_cli("replay " + d / "big.csv" + " --vehicle " + vehicle_path() + " --out " +
                       d / "o2");
      },
      &r);
  expect_input_error(r, {"big.csv", "larger than the limit of 512 MiB"});
  EXPECT_LT(s, 5.0);
  // Exactly at the cap is still read (and then judged as YAML).
  std::string text = kQuick;
  text.resize(1u << 20, ' ');
  text.back() = '\n';
  write_file(d / "at_cap.yaml", text);
  r = run_cli("run " + d / "at_cap.yaml" + " --no-plot --out " + d / "o3");
  EXPECT_EQ(r.exit_code, 0) << r.output.substr(0, 400);
}

TEST(HostileInput, AHugeFaultRotorNumberIsBadInputNotAnOverflow) {
  TempDir d("fault_rotor");
  write_file(d / "cmd.csv",
             "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n0,4400,4400,4400,"
             "4400\n1,4400,4400,4400,4400\n");
  for (const char* rotor : {"99999999999999999999999", "9223372036854775808",
                            "-9223372036854775809", "1e300", "2147483648", "0", "5", "1.0"}) {
    const CliResult r = run_cli("replay " + d / "cmd.csv" + " --fault " + rotor +
                                ":0.5@0.5 --vehicle " + vehicle_path() + " --out " + d / "o");
    expect_input_error(r, {"--fault", "rotor"});
  }
}

// ---- campaign directories: runs.csv, runs:

class CampaignDirInput : public ::testing::Test {
 protected:
  void SetUp() override {
    write_file(dir_ / "c.yaml", "name: c\nbase: " + paper_scenario("fault50.yaml") +
                                    "\nset:\n  duration_s: 1\n  log.rate_hz: 0\n"
                                    "grid:\n  faults.0.loss: [0.1, 0.2]\n");
    const CliResult r = run_cli("campaign " + dir_ / "c.yaml" + " --no-plot --out " + dir_ / "c");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  void set_runs(const std::string& value) {
    std::string y = read_file(dir_.path() / "c" / "campaign.yaml");
    const auto at = y.find("\nruns: ");
    ASSERT_NE(at, std::string::npos);
    y.replace(at, y.find('\n', at + 1) - at, "\nruns: " + value);
    write_file(dir_ / "c/campaign.yaml", y);
  }
  TempDir dir_{"campaign_dir_input"};
};

TEST_F(CampaignDirInput, RunsCsvBeingADirectoryIsBadInputForMergeAndResume) {
  fs::remove(dir_.path() / "c" / "runs.csv");
  fs::create_directory(dir_.path() / "c" / "runs.csv");
  expect_input_error(run_cli("merge " + dir_ / "c" + " --out " + dir_ / "m"),
                     {"runs.csv", "is a directory"});
  expect_input_error(
      run_cli("campaign " + dir_ / "c.yaml" + " --no-plot --resume --out " + dir_ / "c"),
      {"runs.csv", "is a directory"});
}

TEST_F(CampaignDirInput, ANegativeOrZeroRunCountIsBadInput) {
  for (const char* v : {"-1", "0"}) {
    set_runs(v);
    expect_input_error(run_cli("merge " + dir_ / "c" + " --out " + dir_ / "m"),
                       {"campaign.yaml", std::string("runs = ") + v, "expected a whole number"});
  }
}

TEST_F(CampaignDirInput, AHugeRunCountIsRefusedBeforeAnythingIsAllocated) {
  set_runs("3000000000");
  CliResult r;
  const double s =
      seconds_of([&] { return run_cli("merge " + dir_ / "c" + " --out " + dir_ / "m"); }, &r);
  expect_input_error(r, {"runs = 3000000000", "10000000"});
  EXPECT_LT(s, 5.0);  // it used to try to allocate 12 GB for 400 s
  EXPECT_FALSE(fs::exists(dir_.path() / "m"));
}

}  // namespace
}  // namespace rotorftc::testing
