// The replay command end to end: outputs, reproducibility, and every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>

#include <unistd.h>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

const std::string kHeader = "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n";
constexpr double kHoverRpm = 4407.6;  // sqrt(m g / 4 b) for the S500 (docs/model.md)

std::string hover_commands() {
  return kHeader + "0,4407.6,4407.6,4407.6,4407.6\n2,4407.6,4407.6,4407.6,4407.6\n";
}

// Expect a non-zero exit with a message that contains every fragment.
void expect_error(const std::string& args, std::initializer_list<std::string> fragments) {
  const CliResult r = run_cli("replay " + args);
  EXPECT_NE(r.exit_code, 0) << args << "\n" << r.output;
  for (const auto& f : fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in: " << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
}

TEST(ReplayCli, WritesLogWithRowsAtZeroAndEveryPeriodAndASummary) {
  TempDir d("replay_ok");
  write_file(d / "cmd.csv", hover_commands());
  const CliResult r =
      run_cli("replay " + d / "cmd.csv" + " --vehicle " + vehicle_path() + " --out " + d / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string log = read_file(d.path() / "out" / "log.csv");
  std::istringstream in(log);
  std::string header, line;
  std::getline(in, header);
  for (const char* col : {"t_s", "x_m", "vz_mps", "phi_rad", "r_radps", "omega4_rpm",
                          "omega1_cmd_rpm", "thrust_N", "mz_Nm", "fault4", "wind_d_mps"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int rows = 0;
  double last_t = -1;
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (rows == 0)
      EXPECT_EQ(t, 0.0);
    else
      EXPECT_NEAR(t - last_t, 0.01, 1e-9);
    last_t = t;
    ++rows;
  }
  EXPECT_EQ(rows, 201);  // 0 to 2 s at 100 Hz, both ends
  const std::string summary = read_file(d.path() / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << summary;
}

TEST(ReplayCli, HoverCommandsKeepTheVehicleInPlace) {
  TempDir d("replay_hover");
  write_file(d / "cmd.csv", hover_commands());
  ASSERT_EQ(run_cli("replay " + d / "cmd.csv --vehicle " + vehicle_path() + " --out " + d / "out")
                .exit_code,
            0);
  const std::string log = read_file(d.path() / "out" / "log.csv");
  const std::string last = log.substr(log.rfind('\n', log.size() - 2) + 1);
  std::istringstream ls(last);
  std::string f;
  std::vector<double> v;
  while (std::getline(ls, f, ',')) v.push_back(std::stod(f));
  ASSERT_GT(v.size(), 4u);
  EXPECT_NEAR(v[3], 0.0, 1e-3) << "z drifted: hover at " << kHoverRpm << " rpm should hold";
}

TEST(ReplayCli, SameSeedGivesABitIdenticalLog) {
  TempDir d("replay_seed");
  write_file(d / "cmd.csv", kHeader +
                                "0,4407.6,4407.6,4407.6,4407.6\n1,4450,4400,4407.6,4407.6\n3,4407."
                                "6,4407.6,4407.6,4407.6\n");
  const std::string base =
      d / "cmd.csv" + " --vehicle " + vehicle_path() + " --turbulence 15 --wind 2,1,0 ";
  // Open loop in turbulence the vehicle turns over (lost_control, exit code 1): the same seed
  // must still give the same log, byte for byte.
  const CliResult a = run_cli("replay " + base + "--seed 5 --out " + d / "a");
  const CliResult b = run_cli("replay " + base + "--seed 5 --out " + d / "b");
  ASSERT_LE(a.exit_code, 1) << a.output;
  ASSERT_EQ(a.exit_code, b.exit_code) << b.output;
  ASSERT_TRUE(std::filesystem::exists(d.path() / "a" / "log.csv")) << a.output;
  EXPECT_EQ(read_file(d.path() / "a" / "log.csv"), read_file(d.path() / "b" / "log.csv"));
}

TEST(ReplayCli, FaultFlagReducesThrustOfThatRotor) {
  TempDir d("replay_fault");
  write_file(d / "cmd.csv", hover_commands());
  ASSERT_EQ(run_cli("replay " + d / "cmd.csv --vehicle " + vehicle_path() +
                    " --fault 1:0.5@1 --out " + d / "out")
                .exit_code,
            0);
  const std::string log = read_file(d.path() / "out" / "log.csv");
  // Row at t = 1.05 s, 50 ms after the onset (open loop, before it tumbles): fault1 is 0.5.
  const auto pos = log.find("\n1.05,");
  ASSERT_NE(pos, std::string::npos);
  std::istringstream ls(log.substr(pos + 1, log.find('\n', pos + 1) - pos - 1));
  std::string f;
  std::vector<double> v;
  while (std::getline(ls, f, ',')) v.push_back(std::stod(f));
  const std::string header = log.substr(0, log.find('\n'));
  auto column = [&](const std::string& name) {
    std::istringstream hs(header);
    std::string h;
    for (std::size_t i = 0; std::getline(hs, h, ','); ++i)
      if (h == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  EXPECT_DOUBLE_EQ(v[column("fault1")], 0.5);
  EXPECT_GT(v[column("phi_rad")], 0.0);  // rotor 1 (right arm) weakened: rolls right, phi > 0
}

TEST(ReplayCli, RejectsBadCommandFiles) {
  TempDir d("replay_bad");
  const std::string v = " --vehicle " + vehicle_path() + " --out " + d / "out";
  write_file(d / "empty.csv", "");
  expect_error(d / "empty.csv" + v, {"empty.csv", "empty file"});
  write_file(d / "bin.csv", std::string("t_s\0\x01\x02", 6));
  expect_error(d / "bin.csv" + v, {"bin.csv:1", "binary"});
  write_file(d / "garbage.csv", "hello world\nthis is not csv\n");
  expect_error(d / "garbage.csv" + v, {"garbage.csv:1", "missing column 't_s'"});
  write_file(d / "nocol.csv", "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm\n0,1,2,3\n");
  expect_error(d / "nocol.csv" + v, {"nocol.csv:1", "missing column 'omega4_cmd_rpm'"});
  write_file(d / "text.csv", kHeader + "0,4400,4400,4400,4400\n0.5,4400,fast,4400,4400\n");
  expect_error(d / "text.csv" + v, {"text.csv:3", "omega2_cmd_rpm", "'fast'", "finite number"});
  write_file(d / "nan.csv", kHeader + "0,4400,4400,nan,4400\n");
  expect_error(d / "nan.csv" + v, {"nan.csv:2", "omega3_cmd_rpm", "'nan'"});
  write_file(d / "inf.csv", kHeader + "0,4400,4400,4400,inf\n");
  expect_error(d / "inf.csv" + v, {"inf.csv:2", "'inf'"});
  write_file(d / "back.csv",
             kHeader + "0,4400,4400,4400,4400\n2,4400,4400,4400,4400\n1,4400,4400,4400,4400\n");
  expect_error(d / "back.csv" + v, {"back.csv:4", "t_s = 1", "increas"});
  write_file(d / "short.csv", kHeader + "0,4400,4400\n");
  expect_error(d / "short.csv" + v, {"short.csv:2", "fields"});
  write_file(d / "neg.csv", kHeader + "0,-5,4400,4400,4400\n");
  expect_error(d / "neg.csv" + v, {"neg.csv:2", "-5"});
  expect_error(d / "missing.csv" + v, {"missing.csv", "no such file"});
  EXPECT_FALSE(std::filesystem::exists(d.path() / "out" / "log.csv"));
}

TEST(ReplayCli, RejectsBadVehicleFilesNamingKeyAndLine) {
  TempDir d("replay_vehicle");
  write_file(d / "cmd.csv", hover_commands());
  const std::string good = read_file(vehicle_path());
  const std::string args = d / "cmd.csv --out " + d / "out --vehicle ";
  // 1-based line of the first occurrence of `text` in the vehicle file.
  auto line_of = [&](const std::string& text) {
    const std::string head = good.substr(0, good.find(text));
    return std::to_string(1 + std::count(head.begin(), head.end(), '\n'));
  };
  write_file(d / "unknown.yaml", good + "colour: red\n");
  expect_error(args + d / "unknown.yaml", {"unknown.yaml:", "unknown key 'colour'", "mass_kg"});
  std::string typo = good;
  typo.replace(typo.find("mass_kg:"), 8, "mas_kg:");
  write_file(d / "typo.yaml", typo);
  expect_error(args + d / "typo.yaml", {"typo.yaml:" + line_of("mass_kg:"), "unknown key 'mas_kg'",
                                        "did you mean 'mass_kg'"});
  std::string neg = good;
  neg.replace(neg.find("value: 1.6"), 10, "value: -1.6");
  write_file(d / "neg.yaml", neg);
  expect_error(args + d / "neg.yaml", {"neg.yaml:" + line_of("value: 1.6"), "mass_kg = '-1.6'",
                                       "expected a number in (0, 10000) kg"});
  std::string unit = good;
  unit.replace(unit.find("unit: kg\n"), 9, "unit: g\n");
  write_file(d / "unit.yaml", unit);
  expect_error(args + d / "unit.yaml",
               {"unit.yaml:" + line_of("unit: kg\n"), "mass_kg.unit = 'g'", "'kg'"});
  write_file(d / "bad.yaml", "mass_kg: [1, 2\n");
  expect_error(args + d / "bad.yaml", {"bad.yaml", "YAML syntax error"});
  expect_error(args + d / "none.yaml", {"none.yaml", "no such file"});
}

TEST(ReplayCli, RejectsBadOptions) {
  TempDir d("replay_opts");
  write_file(d / "cmd.csv", hover_commands());
  const std::string a = d / "cmd.csv --vehicle " + vehicle_path() + " --out " + d / "out ";
  expect_error(a + "--fault 1:1.5@10", {"--fault '1:1.5@10'", "loss = 1.5"});
  expect_error(a + "--fault 5:0.5@10", {"--fault '5:0.5@10'", "rotor = 5", "1 to 4"});
  expect_error(a + "--fault rotor1", {"--fault 'rotor1'", "ROTOR:LOSS@TIME"});
  expect_error(a + "--dt 0", {"dt_s = 0", "physics step"});
  expect_error(a + "--log-rate-hz -1", {"--log-rate-hz", "-1"});
}

TEST(ReplayCli, DoesNotOverwriteAnExistingDirectoryWithoutForce) {
  TempDir d("replay_force");
  write_file(d / "cmd.csv", hover_commands());
  std::filesystem::create_directories(d.path() / "out");
  write_file(d.path() / "out" / "log.csv", "precious");
  write_file(d.path() / "out" / "notes.txt", "mine");
  const std::string a = d / "cmd.csv --vehicle " + vehicle_path() + " --out " + d / "out";
  expect_error(a, {"--force"});
  EXPECT_EQ(read_file(d.path() / "out" / "log.csv"), "precious");
  ASSERT_EQ(run_cli("replay " + a + " --force").exit_code, 0);
  EXPECT_NE(read_file(d.path() / "out" / "log.csv"), "precious");
  EXPECT_EQ(read_file(d.path() / "out" / "notes.txt"), "mine");  // nothing else is touched
}

}  // namespace
}  // namespace rotorftc::testing
