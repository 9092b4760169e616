#include "rotorftc/control/trajectory.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {
namespace {

// v and a must be the time derivatives of p (central differences, error O(h^2)).
void expect_consistent(const Trajectory& traj, double t0, double t1, double tol_v, double tol_a) {
  constexpr double kH = 1e-4;
  for (double t = t0; t <= t1; t += 0.037) {
    const TrajectoryPoint m = traj.evaluate(t - kH), c = traj.evaluate(t),
                          p = traj.evaluate(t + kH);
    const Vec3 v_num = (p.p_W_m - m.p_W_m) / (2.0 * kH);
    const Vec3 a_num = (p.v_W_mps - m.v_W_mps) / (2.0 * kH);
    ASSERT_NEAR((v_num - c.v_W_mps).norm(), 0.0, tol_v) << "t " << t;
    ASSERT_NEAR((a_num - c.a_W_mps2).norm(), 0.0, tol_a) << "t " << t;
    const double yaw_rate_num = math::wrap_pi(p.yaw_rad - m.yaw_rad) / (2.0 * kH);
    ASSERT_NEAR(yaw_rate_num, c.yaw_rate_radps, tol_v) << "t " << t;
  }
}

HelixParams paper_helix() {
  HelixParams h;  // defaults: radius 2 m, 0.5 rad/s, climb 0.1 m/s, 2 m up, ramp 3 s
  h.t_start_s = 1.0;
  return h;
}

TEST(HelixTrajectory, VelocityAndAccelerationAreDerivativesOfPosition) {
  for (YawMode yaw : {YawMode::kConstant, YawMode::kTangent}) {
    HelixParams h = paper_helix();
    h.yaw_mode = yaw;
    expect_consistent(HelixTrajectory(h), 0.0, 20.0, 1e-6, 1e-5);
  }
}

TEST(HelixTrajectory, StartsAtRestAtTheStartPoint) {
  const HelixParams h = paper_helix();
  const HelixTrajectory traj(h);
  for (double t : {0.0, 0.5, h.t_start_s}) {
    const TrajectoryPoint p = traj.evaluate(t);
    EXPECT_NEAR((p.p_W_m - traj.start_point_W_m()).norm(), 0.0, 1e-15);
    EXPECT_EQ(p.v_W_mps, Vec3::Zero());
    EXPECT_EQ(p.a_W_mps2, Vec3::Zero());
  }
  EXPECT_NEAR((traj.start_point_W_m() - (h.centre_W_m + Vec3(h.radius_m, 0.0, 0.0))).norm(), 0.0,
              1e-15);
}

TEST(HelixTrajectory, CruisesOnTheCircleAtRadiusTimesRateAndClimbs) {
  const HelixParams h = paper_helix();
  const HelixTrajectory traj(h);
  for (double t = h.t_start_s + h.ramp_s; t < 60.0; t += 1.3) {
    const TrajectoryPoint p = traj.evaluate(t);
    const Vec3 d = p.p_W_m - h.centre_W_m;
    EXPECT_NEAR(std::hypot(d.x(), d.y()), h.radius_m, 1e-12);
    EXPECT_NEAR(std::hypot(p.v_W_mps.x(), p.v_W_mps.y()), h.radius_m * h.angular_rate_radps, 1e-12);
    EXPECT_NEAR(p.v_W_mps.z(), -h.climb_rate_mps, 1e-12);  // up is -z
    // Centripetal acceleration r w^2 towards the axis.
    EXPECT_NEAR(std::hypot(p.a_W_mps2.x(), p.a_W_mps2.y()),
                h.radius_m * h.angular_rate_radps * h.angular_rate_radps, 1e-12);
    // Altitude gained: half the ramp at the mean rate, then the cruise rate.
    const double climbed = h.climb_rate_mps * (0.5 * h.ramp_s + (t - h.t_start_s - h.ramp_s));
    EXPECT_NEAR(-d.z(), climbed, 1e-12);
  }
}

TEST(HelixTrajectory, TangentYawPointsAlongTheHorizontalVelocity) {
  HelixParams h = paper_helix();
  h.yaw_mode = YawMode::kTangent;
  for (double w : {0.5, -0.5}) {
    h.angular_rate_radps = w;
    const HelixTrajectory traj(h);
    for (double t = h.t_start_s + 0.5; t < 30.0; t += 0.7) {
      const TrajectoryPoint p = traj.evaluate(t);
      const double heading = std::atan2(p.v_W_mps.y(), p.v_W_mps.x());
      EXPECT_NEAR(math::wrap_pi(p.yaw_rad - heading), 0.0, 1e-9) << "w " << w << " t " << t;
    }
  }
}

TEST(HoverTrajectory, HoldsThePointAndHeading) {
  HoverParams h;
  h.p_W_m = Vec3(1.0, -2.0, -3.0);
  h.yaw_rad = 4.0;  // wrapped
  const HoverTrajectory traj(h);
  const TrajectoryPoint p = traj.evaluate(12.3);
  EXPECT_EQ(p.p_W_m, h.p_W_m);
  EXPECT_EQ(p.v_W_mps, Vec3::Zero());
  EXPECT_NEAR(p.yaw_rad, 4.0 - 2.0 * kPi, 1e-15);
}

WaypointParams square() {
  WaypointParams w;
  w.waypoints = {
      {Vec3(0, 0, -2), 0.0}, {Vec3(4, 0, -2), 0.5}, {Vec3(4, 3, -3), 3.0}, {Vec3(0, 3, -2), -3.0}};
  w.cruise_speed_mps = 1.5;
  w.t_start_s = 2.0;
  return w;
}

TEST(WaypointTrajectory, VelocityAndAccelerationAreDerivativesOfPosition) {
  const WaypointTrajectory traj(square());
  expect_consistent(traj, 0.0, traj.end_time_s() + 2.0, 1e-6, 1e-5);
}

TEST(WaypointTrajectory, StopsAtEachWaypointWithPeakSpeedAtMostCruise) {
  const WaypointParams w = square();
  const WaypointTrajectory traj(w);
  double peak = 0.0;
  for (double t = 0.0; t < traj.end_time_s() + 1.0; t += 0.001)
    peak = std::max(peak, traj.evaluate(t).v_W_mps.norm());
  EXPECT_LE(peak, w.cruise_speed_mps * (1.0 + 1e-9));
  EXPECT_GT(peak, 0.99 * w.cruise_speed_mps);  // the longest leg reaches it
  const TrajectoryPoint end = traj.evaluate(traj.end_time_s() + 5.0);
  EXPECT_EQ(end.p_W_m, w.waypoints.back().p_W_m);
  EXPECT_EQ(end.v_W_mps, Vec3::Zero());
  EXPECT_EQ(traj.evaluate(0.0).p_W_m, w.waypoints.front().p_W_m);
}

TEST(WaypointTrajectory, YawGoesTheShorterWayRound) {
  const WaypointTrajectory traj(square());
  // The last leg turns from 3.0 to -3.0 rad: 0.28 rad the short way, through pi, never near 0.
  // Last leg: 4.12 m at 1.5 m/s peak lasts 1.875 * 4.12 / 1.5 = 5.15 s.
  const double t_last_leg = traj.end_time_s() - 5.1;
  for (double t = t_last_leg; t < traj.end_time_s(); t += 0.01) {
    EXPECT_GT(std::abs(traj.evaluate(t).yaw_rad), 2.9) << "t " << t;
  }
}

TEST(Trajectory, RejectsInvalidParameters) {
  HelixParams h;
  h.radius_m = -1.0;
  EXPECT_THROW(HelixTrajectory{h}, std::invalid_argument);
  WaypointParams w;
  EXPECT_THROW(WaypointTrajectory{w}, std::invalid_argument);  // no waypoints
  w = square();
  w.cruise_speed_mps = 0.0;
  EXPECT_THROW(WaypointTrajectory{w}, std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::control
