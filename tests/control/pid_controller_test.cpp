// PX4-structure attitude and rate loops in isolation: the quaternion attitude law against
// rotations worked out by hand, the rate PID's terms, its integrator limit and the anti-windup
// that holds the integrator while allocation cannot give the moment.
#include "rotorftc/control/pid_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "../support/ring_vehicle.hpp"

#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {
namespace {

constexpr double kDt = 1.0 / 500.0;

Quat axis_angle(const Vec3& axis, double angle) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

TEST(QuaternionAttitude, RollErrorGivesTwoSinHalfAngleTimesTheGain) {
  QuaternionAttitudeParams p;
  p.rate_limit_radps = Vec3::Constant(50.0);
  QuaternionAttitudeControl c(p);
  const double phi = 0.4;  // desired roll, level vehicle
  const Vec3 R = c.update(Quat::Identity(), axis_angle(Vec3::UnitX(), phi), 0.0);
  EXPECT_NEAR(R[0], p.gain_1ps[0] * 2.0 * std::sin(phi / 2.0), 1e-12);
  EXPECT_NEAR(R[1], 0.0, 1e-12);
  EXPECT_NEAR(R[2], 0.0, 1e-12);
}

TEST(QuaternionAttitude, SmallYawErrorIsControlledAtTheYawGain) {
  // PX4 divides the yaw gain by the yaw weight, which scales the yaw error down: for a small
  // pure heading error the rate command is gain_yaw x error.
  QuaternionAttitudeParams p;
  QuaternionAttitudeControl c(p);
  const double dpsi = 0.01;
  const Vec3 R = c.update(Quat::Identity(), axis_angle(Vec3::UnitZ(), dpsi), 0.0);
  EXPECT_NEAR(R[2], p.gain_1ps[2] * dpsi, 1e-3 * p.gain_1ps[2] * dpsi);
  EXPECT_NEAR(R.head<2>().norm(), 0.0, 1e-12);
}

TEST(QuaternionAttitude, YawWeightBlendsReducedAndFullAttitude) {
  // Desired: 0.3 rad roll and 1.5 rad heading from level. Yaw weight 0 is the reduced attitude
  // alone: the shortest rotation of the body z axis onto the desired one, i.e. about
  // a = e_z x e_z_d by the angle between them, commanded at the roll/pitch gain. Yaw weight 1 is
  // the plain full-attitude P on 2 Im(q^-1 qd).
  QuaternionAttitudeParams p;
  p.rate_limit_radps = Vec3::Constant(50.0);
  p.gain_1ps = Vec3(6.0, 6.0, 6.0);
  const Quat qd = math::quat_from_euler(Vec3(0.3, 0.0, 1.5));
  const Vec3 ez_d = qd * Vec3::UnitZ();
  const Vec3 a = Vec3::UnitZ().cross(ez_d).normalized();
  const double angle = std::acos(ez_d.z());
  p.yaw_weight = 0.0;
  QuaternionAttitudeControl reduced(p);
  const Vec3 Rr = reduced.update(Quat::Identity(), qd, 0.0);
  EXPECT_NEAR((Rr - 6.0 * 2.0 * std::sin(angle / 2.0) * a).norm(), 0.0, 1e-12);
  p.yaw_weight = 1.0;
  QuaternionAttitudeControl full(p);
  const Vec3 Rf = full.update(Quat::Identity(), qd, 0.0);
  const Quat qe = qd.w() < 0 ? Quat(-qd.coeffs()) : qd;  // from identity
  EXPECT_NEAR((Rf - 6.0 * 2.0 * qe.vec()).norm(), 0.0, 1e-12);
  // In between, the heading part lies between the two.
  p.yaw_weight = 0.4;
  p.gain_1ps[2] = 6.0 * 0.4;  // so that the yaw gain after PX4's division is 6 again
  QuaternionAttitudeControl mixed(p);
  const Vec3 Rm = mixed.update(Quat::Identity(), qd, 0.0);
  EXPECT_GT(Rm[2], Rr[2]);
  EXPECT_LT(Rm[2], Rf[2]);
}

TEST(QuaternionAttitude, YawRateFeedforwardIsAboutTheWorldVerticalInBodyAxes) {
  QuaternionAttitudeParams p;
  p.rate_limit_radps = Vec3::Constant(50.0);
  QuaternionAttitudeControl c(p);
  const Quat q = math::quat_from_euler(Vec3(0.3, -0.2, 0.7));
  const Vec3 R = c.update(q, q, 0.5);  // no error: the feedforward alone
  // World z in body axes is the third row of R_WB: Eq. 3's body rates for psi_dot = 0.5.
  const Vec3 expected = math::body_rates_from_euler_rates(Vec3(0.3, -0.2, 0.7), Vec3(0, 0, 0.5));
  EXPECT_NEAR((R - expected).norm(), 0.0, 1e-12);
}

TEST(QuaternionAttitude, RatesAreLimited) {
  QuaternionAttitudeParams p;
  QuaternionAttitudeControl c(p);
  const Vec3 R = c.update(Quat::Identity(), axis_angle(Vec3::UnitY(), 2.5), 0.0);
  EXPECT_DOUBLE_EQ(R[1], p.rate_limit_radps[1]);
}

TEST(RatePid, TermsAreProportionalIntegralDerivativeOnMeasurementAndFeedforward) {
  RatePidParams p;
  p.kff_1ps = Vec3(0.5, 0.5, 0.5);
  RatePid pid(p, kDt);
  pid.reset(Vec3::Zero());
  const Vec3 R(1.0, -0.5, 0.2);
  // At rest with a steady filter there is no D contribution: P and FF only.
  const Vec3 out = pid.update(Vec3::Zero(), R);
  const Vec3 expected = p.kp_1ps.cwiseProduct(R) + p.kff_1ps.cwiseProduct(R);
  EXPECT_NEAR((out - expected).norm(), 0.0, 1e-12);
  // A gyro rate ramp (constant angular acceleration alpha) is read through the D filter as about
  // alpha (the staircase of held samples ripples it by up to wn dt), and the D term subtracts
  // Kd times that reading.
  RatePid ramp(p, kDt);
  ramp.reset(Vec3::Zero());
  const Vec3 alpha(4.0, -2.0, 1.0);
  Vec3 w = Vec3::Zero();
  for (int k = 1; k <= 2000; ++k) {
    w = alpha * (k * kDt);
    ramp.update(w, Vec3::Zero());
  }
  const RatePidStatus& st = ramp.status();
  EXPECT_NEAR((st.accel_f_radps2 - alpha).norm(), 0.0, 0.4 * alpha.norm());
  const Vec3 law =
      -p.kp_1ps.cwiseProduct(w) + st.integral_radps2 - p.kd.cwiseProduct(st.accel_f_radps2);
  EXPECT_NEAR((st.output_radps2 - law).norm(), 0.0, 1e-12);
}

TEST(RatePid, IntegratesTheErrorWithPx4sAttenuation) {
  RatePidParams p;
  RatePid pid(p, kDt);
  pid.reset(Vec3::Zero());
  const Vec3 e(0.5, 0.0, 0.0);
  for (int k = 0; k < 50; ++k) {
    pid.update(Vec3::Zero(), e);
    pid.update_integral(AxisSaturation{});
  }
  pid.update(Vec3::Zero(), e);
  const double f = 0.5 / p.i_factor_rate_radps;
  EXPECT_NEAR(pid.status().integral_radps2[0], 50 * kDt * p.ki_1ps2[0] * 0.5 * (1.0 - f * f),
              1e-12);
}

TEST(RatePid, AntiWindupHoldsTheIntegratorWhileAllocationIsSaturated) {
  RatePidParams p;
  RatePid pid(p, kDt);
  pid.reset(Vec3::Zero());
  AxisSaturation sat;
  sat.positive = {true, false, false};  // roll: more positive moment would not come
  sat.negative = {false, true, false};  // pitch: more negative moment would not come
  const Vec3 e(1.0, -1.0, 0.3);
  for (int k = 0; k < 500; ++k) {
    pid.update(Vec3::Zero(), e);
    pid.update_integral(sat);
  }
  pid.update(Vec3::Zero(), e);
  EXPECT_EQ(pid.status().integral_radps2[0], 0.0);
  EXPECT_EQ(pid.status().integral_radps2[1], 0.0);
  EXPECT_GT(pid.status().integral_radps2[2], 0.0);  // unsaturated yaw integrates
  // An error back out of the saturation is integrated at once.
  pid.update(Vec3::Zero(), Vec3(-1.0, 1.0, 0.0));
  pid.update_integral(sat);
  pid.update(Vec3::Zero(), Vec3::Zero());
  EXPECT_LT(pid.status().integral_radps2[0], 0.0);
  EXPECT_GT(pid.status().integral_radps2[1], 0.0);
}

TEST(RatePid, IntegratorStopsAtItsLimit) {
  RatePidParams p;
  RatePid pid(p, kDt);
  pid.reset(Vec3::Zero());
  for (int k = 0; k < 100000; ++k) {
    pid.update(Vec3::Zero(), Vec3(1.0, -1.0, 1.0));
    pid.update_integral(AxisSaturation{});
  }
  pid.update(Vec3::Zero(), Vec3::Zero());
  EXPECT_DOUBLE_EQ(pid.status().integral_radps2[0], p.integral_limit_radps2[0]);
  EXPECT_DOUBLE_EQ(pid.status().integral_radps2[1], -p.integral_limit_radps2[1]);
  EXPECT_DOUBLE_EQ(pid.status().integral_radps2[2], p.integral_limit_radps2[2]);
}

/// An observation of the vehicle at rest, level, at the reference point, with heading error.
ControllerObservation at_rest(double yaw_error_rad) {
  ControllerObservation o;
  o.ref.yaw_rad = yaw_error_rad;
  return o;
}

TEST(PidController, YawIntegratorHoldsWhenTheRotorsCannotGiveTheYawMoment) {
  // The S500's yaw authority is 0.33 N m (Eq. 10), i.e. 9 rad/s^2 with Izz = 0.0362: a 1 rad
  // heading error asks for (2.8 / 0.4) 2 sin(0.2) = 2.8 rad/s, and the rate P alone for
  // 0.0362 x 8 x 2.8 = 0.8 N m, 2.4 times what the rotors can give. The vehicle is
  // held still (the observation does not change), so the rate error persists: the yaw
  // integrator must not wind up. With a 0.02 rad error the moment fits and it does integrate.
  const model::VehicleParams v;
  PidController big(v, CascadeParams{}, PidParams{});
  big.reset(at_rest(1.0));
  for (int k = 0; k < 500; ++k) big.update(at_rest(1.0));
  EXPECT_TRUE(big.rate().status().saturation.positive[2]);
  EXPECT_EQ(big.rate().status().integral_radps2[2], 0.0);

  PidController small(v, CascadeParams{}, PidParams{});
  small.reset(at_rest(0.02));
  for (int k = 0; k < 500; ++k) small.update(at_rest(0.02));
  EXPECT_FALSE(small.rate().status().saturation.positive[2]);
  EXPECT_GT(small.rate().status().integral_radps2[2], 0.0);
}

TEST(PidController, HoverNeedsTheHoverSpeedOnEveryRotor) {
  const model::VehicleParams v;
  PidController c(v, CascadeParams{}, PidParams{});
  c.reset(at_rest(0.0));
  const RotorVector cmd = c.update(at_rest(0.0));
  const double hover = std::sqrt(v.mass_kg * v.gravity_mps2 / (4.0 * v.thrust_coeff_N_per_rpm2));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(cmd[i], hover, 1e-6);
}

TEST(PidController, NonFiniteInputHoldsTheLastCommand) {
  const model::VehicleParams v;
  PidController c(v, CascadeParams{}, PidParams{});
  c.reset(at_rest(0.0));
  const RotorVector first = c.update(at_rest(0.1));
  ControllerObservation bad = at_rest(0.1);
  bad.gyro_B_radps[1] = std::nan("");
  const RotorVector held = c.update(bad);
  EXPECT_FALSE(c.input_valid());
  EXPECT_EQ((held - first).norm(), 0.0);
}

TEST(PidController, UpdateAllocatesNothingForFourSixAndEightRotors) {
  for (const model::VehicleParams& veh :
       {model::VehicleParams{}, testing::ring_vehicle(6), testing::ring_vehicle(8)}) {
    PidController c(veh, CascadeParams{}, PidParams{});
    const HelixTrajectory traj{HelixParams{}};
    ControllerObservation in;
    in.p_W_m = traj.start_point_W_m();
    in.rotor_speed_rpm = model::Airframe(veh).hover_speed_rpm(veh.mass_kg * veh.gravity_mps2);
    in.has_rotor_speed = true;
    c.reset(in);
    std::vector<double> telemetry(c.telemetry_names().size());
    math::Rng rng(1);
    const long before = testing::allocations();
    for (int k = 0; k < 5000; ++k) {
      in.t_s = k * c.dt_s();
      in.gyro_B_radps = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
      in.euler_rad = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
      in.q_WB = math::quat_from_euler(in.euler_rad);
      in.ref = traj.evaluate(in.t_s);
      c.update(in);
      c.write_telemetry(telemetry.data());
    }
    EXPECT_EQ(testing::allocations() - before, 0) << veh.n_rotors() << " rotors";
  }
}

}  // namespace
}  // namespace rotorftc::control
