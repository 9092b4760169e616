// rotorftc controllability against the published conclusions (Du, Quan, Cai, JGCD 2015; McKay,
// Niemiec, Gandhi) and against the hover margin worked out by hand for the paper's quadrotor.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_helpers.hpp"

namespace rotorftc::testing {
namespace {

const std::string kVehicles = std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/";

nlohmann::json cases(const std::string& args) {
  const CliResult r = run_cli("controllability " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output)["cases"];
}

// Du et al.: the alternating (PNPNPN) hexarotor cannot hold hover with yaw after losing any one
// rotor (ACAI exactly 0: the hover wrench lies on the boundary), though it keeps thrust, roll
// and pitch.
TEST(ControllabilityCli, PnpnpnHexaIsNotControllableWithYawAfterLosingAnyRotor) {
  const auto c = cases(kVehicles + "hexa_x.yaml --each-rotor");
  ASSERT_EQ(c.size(), 7u);
  EXPECT_TRUE(c[0]["controllable_with_yaw"].get<bool>()) << "healthy";
  for (int i = 1; i <= 6; ++i) {
    EXPECT_FALSE(c[i]["controllable_with_yaw"].get<bool>()) << c[i]["case"];
    EXPECT_LE(c[i]["acai_with_yaw"].get<double>(), 0.0) << c[i]["case"];
    EXPECT_TRUE(c[i]["controllable_without_yaw"].get<bool>()) << c[i]["case"];
  }
}

// Du et al. and McKay et al.: the PPNNPN arrangement stays controllable after losing rotor 1, 2,
// 3 or 4 (numbered as in vehicles/hexa_ppnnpn.yaml) but not 5 or 6: those two are the spin
// pair whose loss leaves the remaining yaw moments all of one sign about the hover point.
TEST(ControllabilityCli, PpnnpnHexaStaysControllableAfterLosingRotors1To4ButNot5Or6) {
  const auto c = cases(kVehicles + "hexa_ppnnpn.yaml --each-rotor");
  ASSERT_EQ(c.size(), 7u);
  for (int i = 1; i <= 6; ++i) {
    const bool expected = i <= 4;
    EXPECT_EQ(c[i]["controllable_with_yaw"].get<bool>(), expected) << c[i]["case"];
    EXPECT_EQ(c[i]["acai_with_yaw"].get<double>() > 0.0, expected) << c[i]["case"];
    EXPECT_EQ(c[i]["case"].get<std::string>(), "rotor " + std::to_string(i) + " lost");
  }
}

// The "+" S500 at 50% loss of rotor 1: with every moment balanced the rotors give 15.78 N
// against 15.70 N of weight (README), so the hover is controllable with yaw by a hair: ACAI is
// positive and below the 0.08 N thrust margin (the distance to the thrust facet bounds it).
// Without yaw the margin is far larger. At 60% it is gone.
TEST(ControllabilityCli, PaperQuadAtHalfLossIsControllableByAHairAndNotAt60Percent) {
  const auto half = cases(kVehicles + "s500.yaml --fault 1:0.5");
  ASSERT_EQ(half.size(), 1u);
  EXPECT_TRUE(half[0]["controllable_with_yaw"].get<bool>());
  EXPECT_GT(half[0]["acai_with_yaw"].get<double>(), 0.0);
  EXPECT_LT(half[0]["acai_with_yaw"].get<double>(), 15.78 - 15.70);
  EXPECT_GT(half[0]["acai_without_yaw"].get<double>(), 10 * half[0]["acai_with_yaw"].get<double>());
  const auto sixty = cases(kVehicles + "s500.yaml --fault 1:0.6");
  EXPECT_FALSE(sixty[0]["controllable_with_yaw"].get<bool>());
  EXPECT_EQ(half[0]["effectiveness"][0].get<double>(), 0.5);
}

TEST(ControllabilityCli, BadFaultsNameTheOptionAndTheExpectedValue) {
  for (const auto& [arg, expected] : std::initializer_list<std::pair<std::string, std::string>>{
           {"9:0.5", "rotor number from 1 to 4"},
           {"0:0.5", "rotor number from 1 to 4"},
           {"1.5:0.5", "rotor number"},
           {"1:1.5", "loss in [0, 1]"},
           {"1:nan", "loss in [0, 1]"},
           {"1", "expected ROTOR:LOSS"}}) {
    const CliResult r = run_cli("controllability " + kVehicles + "s500.yaml --fault " + arg);
    EXPECT_EQ(r.exit_code, 2) << arg << ": " << r.output;
    EXPECT_NE(r.output.find("--fault " + arg), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  }
  const CliResult missing = run_cli("controllability " + kVehicles + "no_such.yaml");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("no_such.yaml"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace rotorftc::testing
