// The paper's claims (Sec. 4), pinned on our scenarios: healthy rotors near 4400 rpm, full attitude
// control up to 50% loss on rotor 1 with rotor 1 near its 6250 rpm limit, saturation beyond 50%.
// Targets from the project's issue: position RMSE <= 5 cm healthy and <= 10 cm after the fault in
// calm air; every turbulent flight from 0 to 50% completes.
#include <gtest/gtest.h>

#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::scenario {
namespace {

const std::string kPaper = std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/";
constexpr double kHealthyRmseM = 0.05;
constexpr double kFaultRmseM = 0.10;
constexpr double kMaxSpeedRpm = 6250.0;
constexpr double kHoverRpm = 4408.0;  // sqrt(m g / 4 b)
constexpr double kYawHeldRad = 0.05;  // "full attitude control": yaw held within ~3 degrees RMS

Metrics fly(const std::string& name, std::vector<std::string> sets = {}) {
  sets.push_back("log.rate_hz=0");
  return run_scenario(load_scenario(kPaper + name + ".yaml", sets)).metrics;
}

TEST(PaperResults, HealthyHelixTracksWithinFiveCentimetresWithRotorsNear4400Rpm) {
  const Metrics m = fly("healthy");
  EXPECT_EQ(m.status, "completed");
  EXPECT_LE(m.position_rmse_m, kHealthyRmseM);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(m.rotor_speed_mean_rpm[i], kHoverRpm, 0.03 * kHoverRpm);
}

class FaultLevel : public ::testing::TestWithParam<const char*> {};

TEST_P(FaultLevel, KeepsFullAttitudeControlAndTracksWithinTenCentimetres) {
  const Metrics m = fly(GetParam());
  EXPECT_EQ(m.status, "completed");
  EXPECT_LE(m.position_rmse_after_fault_m, kFaultRmseM);
  EXPECT_LE(m.yaw_rmse_rad, kYawHeldRad);
  EXPECT_TRUE(m.recovered);
}

INSTANTIATE_TEST_SUITE_P(UpToFiftyPercent, FaultLevel, ::testing::Values("fault20", "fault40", "fault50"));

TEST(PaperResults, FiftyPercentLossDrivesRotor1NearItsLimit) {
  const Metrics m = fly("fault50");
  // Hover alone needs sqrt(2) * 4408 = 6233 rpm on rotor 1.
  EXPECT_GE(m.rotor_speed_max_rpm[0], 6150.0);
  EXPECT_LE(m.rotor_speed_max_rpm[0], kMaxSpeedRpm + 1e-6);
}

TEST(PaperResults, SixtyPercentLossSaturatesRotor1AndTrackingDegrades) {
  const Metrics m60 = fly("fault60");
  const Metrics m50 = fly("fault50");
  EXPECT_GT(m60.rotor_saturation_fraction[0], 0.05);
  const bool degraded = m60.status != "completed" || m60.position_rmse_after_fault_m > 3.0 * m50.position_rmse_after_fault_m;
  EXPECT_TRUE(degraded) << m60.status << " " << m60.position_rmse_after_fault_m;
}

class TurbulentLevel : public ::testing::TestWithParam<const char*> {};

TEST_P(TurbulentLevel, CompletesInThePapersDrydenTurbulence) {
  const Metrics m = fly(GetParam(), {"wind.dryden.enabled=true"});
  EXPECT_EQ(m.status, "completed");
}

INSTANTIATE_TEST_SUITE_P(ZeroToFiftyPercent, TurbulentLevel,
                         ::testing::Values("healthy", "fault20", "fault40", "fault50"));

}  // namespace
}  // namespace rotorftc::scenario
