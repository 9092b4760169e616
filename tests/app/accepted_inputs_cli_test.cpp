// Inputs the command line accepted and should not have (issue 23, item 9), each test the failure
// it prevents: a key given twice, a NUL in a string, a flight without a controller step, an
// infinite sampling bound called an "empty range", and a log-size estimate that ignored the
// physics rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

namespace fs = std::filesystem;

// `duration_s: 2` then `duration_s: 3` flew one of them without a word: every YAML input (a
// scenario, a vehicle file, a campaign, a --set value) refuses a key given twice, naming both
// lines.
TEST(AcceptedInputs, AKeyGivenTwiceIsRefusedNamingBothLines) {
  TempDir d("dup_keys");
  write_file(d.path() / "s.yaml", "duration_s: 2\nlog:\n  rate_hz: 0\nduration_s: 3\n");
  expect_input_error(run_cli("run " + d / "s.yaml" + " --no-plot --out " + d / "o"),
                     {"s.yaml:4", "'duration_s'", "lines 1 and 4"});
  EXPECT_FALSE(fs::exists(d.path() / "o"));
  write_file(d.path() / "v.yaml", read_file(vehicle_path()) + "mass_kg: 2\n");
  write_file(d.path() / "sv.yaml", kQuick + "vehicle: v.yaml\n");
  expect_input_error(run_cli("run " + d / "sv.yaml" + " --no-plot --out " + d / "o"),
                     {"v.yaml:", "'mass_kg'", "appears twice"});
  write_file(d.path() / "c.yaml",
             "name: c\nbase: " + paper_scenario("healthy.yaml") + "\nseeds: 1\nseeds: 2\n");
  expect_input_error(run_cli("campaign " + d / "c.yaml" + " --out " + d / "o"),
                     {"c.yaml:4", "'seeds'", "lines 3 and 4"});
  expect_input_error(run_cli("run --set 'wind={mean_mps: [0, 0, 0], mean_mps: [1, 0, 0]}' "
                             "--no-plot --out " +
                             d / "o"),
                     {"--set", "'mean_mps'", "appears twice"});
  EXPECT_FALSE(fs::exists(d.path() / "o"));
}

// A NUL in a YAML string (the \0 escape in double quotes) loaded s500.yaml from
// "s500.yaml\0junk" and cut the messages short; it is refused, and shown as \0.
TEST(AcceptedInputs, ANulCharacterInAYamlStringIsRefused) {
  TempDir d("nul");
  write_file(d.path() / "s.yaml", kQuick + "vehicle: \"" + vehicle_path() + "\\0junk\"\n");
  expect_input_error(run_cli("run " + d / "s.yaml" + " --no-plot --out " + d / "o"),
                     {"s.yaml:4", "vehicle = '" + vehicle_path() + "\\0junk'", "NUL"});
  expect_input_error(run_cli("run --set 'name=\"a\\0b\"' --no-plot --out " + d / "o"),
                     {"--set", "= 'a\\0b'", "NUL"});
  EXPECT_FALSE(fs::exists(d.path() / "o"));
}

// duration_s = 1e-320 flew 0 controller steps and reported zeros (RMSE 0, rotors at 0 rpm).
TEST(AcceptedInputs, ADurationWithoutAControllerStepIsRefused) {
  TempDir d("short");
  expect_input_error(run_cli("run --set duration_s=1e-320 --no-plot --out " + d / "o"),
                     {"duration_s = 1e-320", "controller period", "0.002 s"});
  EXPECT_FALSE(fs::exists(d.path() / "o"));
  // One period of the 500 Hz controller is one controller step: it flies.
  EXPECT_EQ(run_cli("run --set duration_s=0.002 --no-plot --out " + d / "o").exit_code, 0);
  write_file(d.path() / "cmd.csv",
             "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n"
             "0,4000,4000,4000,4000\n1,4000,4000,4000,4000\n");
  expect_input_error(run_cli("replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() +
                             " --duration 1e-320 --out " + d / "r"),
                     {"--duration 1e-320", "physics step"});
  EXPECT_FALSE(fs::exists(d.path() / "r"));
}

TEST(AcceptedInputs, AnInfiniteUniformBoundIsNotFiniteNotAnEmptyRange) {
  TempDir d("inf_bound");
  write_file(d.path() / "c.yaml", "name: c\nbase: " + paper_scenario("fault50.yaml") +
                                      "\nsample:\n  samples: 2\n  keys:\n"
                                      "    faults.0.loss: {uniform: [0, .inf]}\n");
  const CliResult r = run_cli("campaign " + d / "c.yaml" + " --out " + d / "o");
  expect_input_error(r, {"c.yaml:6", "faults.0.loss", "not finite"});
  EXPECT_EQ(r.output.find("empty range"), std::string::npos) << r.output;
}

// The log-size estimate counted log.rate_hz rows per second, but a row is written at most once
// per physics step: 5 s at 1 MHz is 5001 rows at sim.dt_s = 1 ms (about 6 MB), not 6.6 GB.
TEST(AcceptedInputs, TheLogSizeEstimateIsCappedAtThePhysicsRate) {
  TempDir d("log_rate");
  const CliResult r =
      run_cli("run --set duration_s=5 --set log.rate_hz=1e6 --no-plot --out " + d / "o");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string log = read_file(d.path() / "o" / "log.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 5001);  // the header and the rows
  // A log that is too large at the physics rate is still refused: 1e6 s at 1 kHz.
  expect_input_error(
      run_cli("run --set duration_s=1e6 --set log.rate_hz=1e6 --no-plot --out " + d / "big"),
      {"GB", "--allow-large-log"});
  EXPECT_FALSE(fs::exists(d.path() / "big"));
}

}  // namespace
}  // namespace rotorftc::testing
