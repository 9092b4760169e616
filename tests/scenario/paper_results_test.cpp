// The paper's claims (Sec. 4), pinned on our scenarios: healthy rotors near 4400 rpm, full attitude
// control up to 50% loss on rotor 1 with rotor 1 near its 6250 rpm limit, saturation beyond 50%.
// Targets from the project's issue: position RMSE <= 5 cm healthy and <= 10 cm after the fault in
// calm air; every turbulent flight from 0 to 50% completes. Where the reconstructed vehicle's
// physics rules a target out (50% loss) the test pins what the physics allows, with the reason.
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

INSTANTIATE_TEST_SUITE_P(TwentyAndFortyPercent, FaultLevel,
                         ::testing::Values("fault20", "fault40"));

// At 50% loss full attitude control is kept, but with every moment balanced the rotors can give
// at most 2 b Omega_max^2 = 15.78 N against the 15.74 N the climbing helix needs: 0.02 m/s^2 to
// spare. During rotor 1's spin-up even an ideal controller sinks about 0.18 m/s, and arresting
// that at the spare acceleration costs about 0.7 m of altitude (docs/results.md). So the 10 cm
// target is out of reach here; we pin what the physics allows.
TEST(PaperResults, FiftyPercentLossKeepsAttitudeAndRecoversWithinThePhysicalMargin) {
  const Metrics m = fly("fault50");
  EXPECT_EQ(m.status, "completed");
  EXPECT_LE(m.yaw_rmse_rad, kYawHeldRad);
  EXPECT_LE(m.attitude_rmse_rad, kYawHeldRad);
  EXPECT_TRUE(m.recovered);
  constexpr double kSinkArrestM = 0.7;  // v^2 / (2 a) with v = 0.18 m/s, a = 0.02 m/s^2, + margin
  EXPECT_LE(m.max_position_error_after_fault_m, 2.0 * kSinkArrestM);
  EXPECT_LE(m.position_rmse_after_fault_m, kSinkArrestM);
}

// Just under the edge the same controller meets the 10 cm target.
TEST(PaperResults, FortyNinePercentLossTracksWithinTenCentimetres) {
  const Metrics m = fly("fault50", {"faults.0.loss=0.49"});
  EXPECT_EQ(m.status, "completed");
  EXPECT_LE(m.position_rmse_after_fault_m, kFaultRmseM);
}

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
  const bool degraded = m60.status != "completed" ||
                        m60.position_rmse_after_fault_m > 3.0 * m50.position_rmse_after_fault_m;
  EXPECT_TRUE(degraded) << m60.status << " " << m60.position_rmse_after_fault_m;
}

class TurbulentLevel : public ::testing::TestWithParam<const char*> {};

TEST_P(TurbulentLevel, CompletesInThePapersDrydenTurbulence) {
  const Metrics m = fly(GetParam(), {"wind.dryden.enabled=true"});
  EXPECT_EQ(m.status, "completed");
}

INSTANTIATE_TEST_SUITE_P(ZeroToFortyPercent, TurbulentLevel,
                         ::testing::Values("healthy", "fault20", "fault40"));

// At 50% the thrust margin with every moment balanced is 0.04 N; the paper's turbulence at 2 m
// has sigma_w = 0.1 W20 = 1.5 m/s, i.e. vertical gust drag of kz sigma_w = 0.375 N RMS. Updrafts
// can be answered by less thrust, downdrafts cannot, so the vehicle sinks: it keeps its attitude
// but cannot hold altitude (docs/results.md).
TEST(PaperResults, FiftyPercentLossInTurbulenceKeepsAttitudeButCannotHoldAltitude) {
  const Metrics m = fly("fault50", {"wind.dryden.enabled=true"});
  EXPECT_LE(m.yaw_rmse_rad, kYawHeldRad);
  const bool lost_altitude = m.status == "crashed" || m.max_position_error_after_fault_m > 0.5;
  EXPECT_TRUE(lost_altitude) << m.status << " " << m.max_position_error_after_fault_m;
}

}  // namespace
}  // namespace rotorftc::scenario
