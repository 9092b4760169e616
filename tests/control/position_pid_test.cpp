#include "rotorftc/control/position_pid.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {
namespace {

constexpr double kDt = 1.0 / 500.0;

// Eq. 1 without drag: acceleration of thrust T along -z_B plus gravity, NED.
Vec3 eq1_accel(double T, const Vec3& euler, double m, double g) {
  return Vec3(0.0, 0.0, g) - (T / m) * math::rotation_from_euler(euler).col(2);
}

TEST(ThrustAttitudeInversion, PushedBackThroughEq1ReturnsTheDesiredAcceleration) {
  const model::VehicleParams veh;
  math::Rng rng(4);
  for (int n = 0; n < 5000; ++n) {
    const Vec3 a(rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0), rng.uniform(-15.0, 9.0));
    const double yaw = rng.uniform(-kPi, kPi);
    const ThrustAttitude ta =
        invert_thrust_attitude(a, std::sin(yaw), std::cos(yaw), veh.mass_kg, veh.gravity_mps2);
    const Vec3 back =
        eq1_accel(ta.thrust_N, Vec3(ta.roll_rad, ta.pitch_rad, yaw), veh.mass_kg, veh.gravity_mps2);
    ASSERT_NEAR((back - a).norm(), 0.0, 1e-11) << "n " << n;
  }
}

TEST(ThrustAttitudeInversion, HoverNeedsWeightAndLevelAttitude) {
  const model::VehicleParams veh;
  const ThrustAttitude ta =
      invert_thrust_attitude(Vec3::Zero(), 0.3, std::sqrt(1 - 0.09), veh.mass_kg, veh.gravity_mps2);
  EXPECT_NEAR(ta.thrust_N, veh.mass_kg * veh.gravity_mps2, 1e-12);
  EXPECT_NEAR(ta.roll_rad, 0.0, 1e-15);
  EXPECT_NEAR(ta.pitch_rad, 0.0, 1e-15);
}

TEST(PositionPid, AtTheReferenceCommandsTheFeedforwardThroughEq1) {
  const model::VehicleParams veh;
  PositionPid pid(PositionPidParams{}, veh, kDt);
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(1.0, 2.0, -3.0);
  ref.v_W_mps = Vec3(0.5, -0.2, 0.1);
  ref.a_W_mps2 = Vec3(0.4, 0.3, -0.2);
  ref.yaw_rad = 0.7;
  ref.yaw_rate_radps = 0.2;
  const PositionSetpoint sp = pid.update(ref.p_W_m, ref.v_W_mps, ref);
  const Vec3 back = eq1_accel(sp.thrust_N, sp.euler_cmd_rad, veh.mass_kg, veh.gravity_mps2);
  EXPECT_NEAR((back - ref.a_W_mps2).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(sp.euler_cmd_rad[2], ref.yaw_rad);
  EXPECT_DOUBLE_EQ(sp.euler_rate_ff_radps[2], ref.yaw_rate_radps);
}

TEST(PositionPid, ReferenceStepDoesNotKickTheDerivativeTerm) {
  // Derivative on the measurement: a step of the reference position changes a_d by Kp dp only.
  PositionPidParams p;
  p.ki_1ps3.setZero();
  const model::VehicleParams veh;
  PositionPid pid(p, veh, kDt);
  TrajectoryPoint ref;
  pid.update(Vec3::Zero(), Vec3::Zero(), ref);
  const Vec3 a0 = pid.status().accel_desired_mps2;
  const Vec3 step(0.1, -0.2, 0.05);
  ref.p_W_m += step;
  pid.update(Vec3::Zero(), Vec3::Zero(), ref);
  const Vec3 a1 = pid.status().accel_desired_mps2;
  EXPECT_NEAR((a1 - a0 - p.kp_1ps2.cwiseProduct(step)).norm(), 0.0, 1e-12);
}

TEST(PositionPid, RespectsTheTiltLimit) {
  const model::VehicleParams veh;
  PositionPidParams p;
  PositionPid pid(p, veh, kDt);
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(30.0, -40.0, 0.0);  // far away horizontally
  const PositionSetpoint sp = pid.update(Vec3::Zero(), Vec3::Zero(), ref);
  const double cos_tilt = std::cos(sp.euler_cmd_rad[0]) * std::cos(sp.euler_cmd_rad[1]);
  EXPECT_NEAR(cos_tilt, std::cos(p.tilt_max_rad), 1e-12);
  EXPECT_TRUE(pid.status().tilt_limited);
  // The vertical part is kept: thrust holds the weight at that tilt.
  EXPECT_NEAR(sp.thrust_N * cos_tilt, veh.mass_kg * veh.gravity_mps2, 1e-9);
}

TEST(PositionPid, RespectsTheThrustLimitsOfEq9) {
  const model::VehicleParams veh;
  PositionPidParams p;
  PositionPid pid(p, veh, kDt);
  TrajectoryPoint up, down;
  up.p_W_m = Vec3(3.0, 0.0, -50.0);
  down.p_W_m = Vec3(0.0, 0.0, 50.0);
  const PositionSetpoint a = pid.update(Vec3::Zero(), Vec3::Zero(), up);
  EXPECT_NEAR(a.thrust_N, pid.thrust_max_N(), 1e-9);
  EXPECT_TRUE(pid.status().thrust_limited);
  pid.reset();
  const PositionSetpoint b = pid.update(Vec3::Zero(), Vec3::Zero(), down);
  EXPECT_GE(b.thrust_N, p.thrust_min_N * (1.0 - 1e-12));
  EXPECT_NEAR(b.thrust_N, veh.mass_kg * p.min_vertical_accel_mps2, 1e-9);
}

TEST(PositionPid, AvailableThrustBelowEq9LowersTheThrustLimit) {
  const model::VehicleParams veh;
  PositionPid pid(PositionPidParams{}, veh, kDt);
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(0.0, 0.0, -5.0);  // climb: wants more than hover thrust
  const double available = 1.01 * veh.mass_kg * veh.gravity_mps2;
  const PositionSetpoint sp = pid.update(Vec3::Zero(), Vec3::Zero(), ref, available);
  EXPECT_NEAR(sp.thrust_N, available, 1e-9);
  EXPECT_TRUE(pid.status().thrust_limited);
}

// Double integrator p'' = a_achievable + d (thrust vector exactly realised), d unknown.
double closed_loop_final_error(AntiWindup aw, double duration_s, Vec3* integral = nullptr,
                               double ref_z = -1.0) {
  const model::VehicleParams veh;
  PositionPidParams p;
  p.anti_windup = aw;
  p.integral_limit_mps2 = Vec3::Constant(5e3);  // the limit itself must not be what stops it
  PositionPid pid(p, veh, kDt);
  const Vec3 d(0.3, -0.2, 0.5);
  Vec3 pos = Vec3::Zero(), vel = Vec3::Zero();
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(0.5, 0.5, ref_z);
  for (int k = 0; k * kDt < duration_s; ++k) {
    pid.update(pos, vel, ref);
    const Vec3 a = pid.status().accel_achievable_mps2 + d;
    vel += kDt * a;
    pos += kDt * vel;
  }
  if (integral) *integral = pid.status().integral_mps2;
  return (ref.p_W_m - pos).norm();
}

TEST(PositionPid, IntegralActionRemovesAConstantDisturbance) {
  EXPECT_LT(closed_loop_final_error(AntiWindup::kBackCalculation, 30.0), 1e-4);
}

// Vertical integral after t_s with the vehicle held still (tethered) below a reference 20 m up:
// the thrust saturates for the whole run and the error stays constant.
double held_vertical_integral(AntiWindup aw, double t_s) {
  PositionPidParams p;
  p.anti_windup = aw;
  p.integral_limit_mps2 = Vec3::Constant(5e3);  // the limit itself must not be what stops it
  PositionPid pid(p, model::VehicleParams{}, kDt);
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(0.0, 0.0, -20.0);
  for (int k = 0; k * kDt < t_s; ++k) pid.update(Vec3::Zero(), Vec3::Zero(), ref);
  EXPECT_TRUE(pid.status().thrust_limited);
  return pid.status().integral_mps2[2];
}

TEST(PositionPid, AntiWindupStopsIntegratorGrowthUnderSaturation) {
  const PositionPidParams p;
  constexpr double kT = 8.0;  // Ki |e| kT = 1280 stays below the integrator limit
  const double naive_growth = p.ki_1ps3[2] * 20.0 * 0.5 * kT;  // Ki |e| over the second half
  const double none = held_vertical_integral(AntiWindup::kNone, kT) -
                      held_vertical_integral(AntiWindup::kNone, 0.5 * kT);
  EXPECT_NEAR(std::abs(none), naive_growth, 1e-6 * naive_growth);
  for (AntiWindup aw : {AntiWindup::kBackCalculation, AntiWindup::kConditional}) {
    const double growth = held_vertical_integral(aw, kT) - held_vertical_integral(aw, 0.5 * kT);
    // Back-calculation settles with time constant 1 / k_aw = 0.5 s: e^-8 of it is left.
    EXPECT_LT(std::abs(growth), 1e-3 * naive_growth) << static_cast<int>(aw);
  }
}

TEST(PositionPid, RejectsInvalidParameters) {
  PositionPidParams p;
  p.tilt_max_rad = 2.0;
  EXPECT_THROW(PositionPid(p, model::VehicleParams{}, kDt), std::invalid_argument);
  p = PositionPidParams{};
  p.kd_1ps[0] = -1.0;
  EXPECT_THROW(PositionPid(p, model::VehicleParams{}, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::control
