// Closed-loop tests with the harness: the paper's helix (Sec. 4) healthy and with a loss of
// effectiveness on rotor 1 at t = 10 s. Expectations follow from the physics of the vehicle
// (MODEL.md 3): hover at 4408 rpm; at 50 % loss rotor 1 needs 6233 of 6250 rpm, so thrust with
// every moment balanced exceeds the weight by only 0.5 %; above 50.3 % it cannot hold altitude.
#include <cmath>

#include <gtest/gtest.h>

#include "closed_loop_harness.hpp"

namespace rotorftc::control {
namespace {

#ifdef ROTORFTC_SANITIZE
constexpr double kDuration = 20.0;  // keep the sanitizer build fast
constexpr double kRmseAfterFiftyPercentFault = 1.0;  // 10 s after the fault: the drop weighs more
#else
constexpr double kDuration = 40.0;
constexpr double kRmseAfterFiftyPercentFault = 0.8;
#endif
constexpr double kFaultTime = 10.0;

testing::HarnessResult fly(double loss, const ControllerParams& cp = ControllerParams{}) {
  const model::VehicleParams veh;
  const HelixTrajectory helix{HelixParams{}};  // radius 2 m, 1 m/s, climbing 0.1 m/s, 2 m up
  testing::HarnessConfig cfg;
  cfg.duration_s = kDuration;
  cfg.fault_time_s = kFaultTime;
  cfg.fault_loss = loss;
  return testing::run_closed_loop(veh, cp, helix, cfg);
}

TEST(ClosedLoop, HealthyHelixTracksWithinFiveCentimetresNearHoverSpeed) {
  const model::VehicleParams veh;
  const testing::HarnessResult r = fly(0.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_LT(r.rmse_total_m, 0.05);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(r.mean_rotor_before_rpm[i], veh.hover_speed_rpm(), 0.02 * veh.hover_speed_rpm());
}

TEST(ClosedLoop, FortyPercentLossIsTrackedWithinTenCentimetres) {
  const model::VehicleParams veh;
  const testing::HarnessResult r = fly(0.4);
  ASSERT_FALSE(r.diverged);
  EXPECT_LT(r.rmse_after_fault_m, 0.10);
  // Rotor 1 holds its share of the weight: Omega_1 = Omega_hover / sqrt(1 - f).
  EXPECT_NEAR(r.mean_rotor_after_rpm[0], veh.hover_speed_rpm() / std::sqrt(0.6), 100.0);
  EXPECT_LT(r.max_euler_error_settled_rad.maxCoeff(), 0.05);
}

TEST(ClosedLoop, FiftyPercentLossKeepsFullAttitudeControlWithRotorOneNearItsLimit) {
  const model::VehicleParams veh;
  const testing::HarnessResult r = fly(0.5);
  ASSERT_FALSE(r.diverged);
  // Roll, pitch and yaw held after the transient.
  EXPECT_LT(r.max_euler_error_settled_rad.maxCoeff(), 0.05);
  EXPECT_LT(r.max_yaw_deviation_settled_rad, 0.05);
  // Rotor 1 at the speed it needs (6233 rpm), i.e. at the 6250 rpm limit.
  EXPECT_GT(r.mean_rotor_after_rpm[0], 6150.0);
  EXPECT_LE(r.max_rotor1_after_rpm, veh.rotor_speed_max_rpm + 1e-6);
  // Position: the altitude lost while rotor 1 spins up can only be regained with the 0.5 %
  // thrust margin (docs/controller.md): bounded, not the 10 cm of the lighter faults.
  EXPECT_LT(r.max_error_after_fault_m, 1.5);
  EXPECT_LT(r.rmse_after_fault_m, kRmseAfterFiftyPercentFault);
}

TEST(ClosedLoop, SixtyPercentLossSaturatesRotorOneAndLosesAltitude) {
  const testing::HarnessResult r = fly(0.6);
  EXPECT_GT(r.rotor_cmd_at_max_fraction, 0.9);
  EXPECT_GT(r.max_error_after_fault_m, 5.0);  // tracking degrades: it cannot hold its weight
}

TEST(ClosedLoop, PapersCommandedMomentFeedbackIsUnstableWithTheSlowRotors) {
  // Eq. 18 with U_c(k-1) is a pure integrator of the acceleration error at gain 1/dt, in a loop
  // with the 30 rad/s rotors and the 50 rad/s filter: it cannot be stable (docs/controller.md).
  ControllerParams cp;
  cp.indi.feedback = IndiFeedback::kCommandedMoment;
  const testing::HarnessResult r = fly(0.0, cp);
  EXPECT_TRUE(r.diverged || r.rmse_total_m > 1.0);
}

}  // namespace
}  // namespace rotorftc::control
