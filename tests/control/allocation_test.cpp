#include "rotorftc/control/allocation.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "rotorftc/math/random.hpp"

namespace rotorftc::control {
namespace {

constexpr AllocationMode kModes[] = {AllocationMode::kClamp, AllocationMode::kThrustLast,
                                     AllocationMode::kYawLast};

Allocator make(AllocationMode mode) {
  AllocationParams p;
  p.mode = mode;
  return Allocator(p, model::VehicleParams{});
}

TEST(Allocation, FeasibleWrenchIsReproducedExactlyByEveryMode) {
  const model::VehicleParams veh;
  const model::Mixer mixer(veh);
  math::Rng rng(8);
  for (AllocationMode mode : kModes) {
    Allocator a = make(mode);
    for (int n = 0; n < 1000; ++n) {
      const double T = rng.uniform(12.0, 20.0);
      const Vec3 M(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.05, 0.05));
      const Vec4 cmd = a.allocate(T, M);
      const model::Wrench U = mixer.wrench(cmd);  // Eq. 7
      ASSERT_NEAR(U[0], T, 1e-9);
      ASSERT_NEAR((U.tail<3>() - M).norm(), 0.0, 1e-11);
      ASSERT_FALSE(a.status().rotor_saturated);
    }
  }
}

TEST(Allocation, MomentsAreLimitedByEq10BeforeTheMixer) {
  const model::Mixer mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kClamp);
  a.allocate(15.0, Vec3(5.0, -5.0, 1.0));
  const model::Wrench& U = a.status().wrench_limited;
  EXPECT_DOUBLE_EQ(U[1], mixer.moment_xy_max_Nm());
  EXPECT_DOUBLE_EQ(U[2], -mixer.moment_xy_max_Nm());
  EXPECT_DOUBLE_EQ(U[3], mixer.moment_z_max_Nm());
  EXPECT_TRUE(a.status().moment_limited);
}

TEST(Allocation, EveryModeKeepsRotorCommandsWithinTheSpeedLimits) {
  const model::VehicleParams veh;
  math::Rng rng(12);
  for (AllocationMode mode : kModes) {
    Allocator a = make(mode);
    for (int n = 0; n < 2000; ++n) {
      const Vec4 cmd = a.allocate(rng.uniform(-5.0, 40.0),
                                  Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 1)),
                                  rng.uniform(-0.5, 0.5));
      ASSERT_GE(cmd.minCoeff(), veh.rotor_speed_min_rpm);
      ASSERT_LE(cmd.maxCoeff(), veh.rotor_speed_max_rpm * (1.0 + 1e-12));
      ASSERT_TRUE(cmd.allFinite());
    }
  }
}

// Moments of the 50 % loss trim (commanded through the healthy mixer) with thrust above what
// fits: rotor 1 would exceed Omega_max.
const Vec3 kTrimMoment(-0.95, 0.02, 0.09);
constexpr double kHighThrust = 20.0;

TEST(Allocation, ThrustLastKeepsAllMomentsAndLowersThrust) {
  const model::Mixer mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kThrustLast);
  const Vec4 cmd = a.allocate(kHighThrust, kTrimMoment);
  const model::Wrench U = mixer.wrench(cmd);
  EXPECT_NEAR((U.tail<3>() - kTrimMoment).norm(), 0.0, 1e-9);
  EXPECT_LT(U[0], kHighThrust);
  EXPECT_NEAR(cmd.maxCoeff(), mixer.speed_max_rpm(), 1e-6);  // the limiting rotor is pinned
  EXPECT_NEAR(a.status().thrust_available_N, U[0], 1e-9);
  EXPECT_NEAR(a.status().thrust_shift_N, U[0] - kHighThrust, 1e-9);
}

TEST(Allocation, ThrustAvailableFitsWithoutShift) {
  Allocator a = make(AllocationMode::kThrustLast);
  a.allocate(kHighThrust, kTrimMoment);
  const double avail = a.status().thrust_available_N;
  a.allocate(avail * (1.0 - 1e-9), kTrimMoment);
  EXPECT_FALSE(a.status().rotor_saturated);
}

TEST(Allocation, YawLastKeepsThrustWhileTheYawErrorIsSmall) {
  const model::Mixer mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kYawLast);
  const Vec4 cmd = a.allocate(kHighThrust, kTrimMoment, 0.0);
  const model::Wrench U = mixer.wrench(cmd);
  EXPECT_NEAR(U[0], kHighThrust, 1e-9);
  EXPECT_NEAR(U[1], kTrimMoment[0], 1e-9);  // roll and pitch kept
  EXPECT_NEAR(U[2], kTrimMoment[1], 1e-9);
  EXPECT_LT(a.status().yaw_scale, 1.0);
  EXPECT_NEAR(U[3], a.status().yaw_scale * kTrimMoment[2], 1e-9);
}

TEST(Allocation, YawLastGivesYawItsAuthorityBackAtTheBudget) {
  const model::Mixer mixer{model::VehicleParams{}};
  AllocationParams p;
  p.mode = AllocationMode::kYawLast;
  Allocator yl(p, model::VehicleParams{});
  Allocator tl = make(AllocationMode::kThrustLast);
  const Vec4 a = yl.allocate(kHighThrust, kTrimMoment, -p.yaw_error_budget_rad);
  const Vec4 b = tl.allocate(kHighThrust, kTrimMoment);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
}

TEST(Allocation, ClampDistortsEveryAxis) {
  const model::Mixer mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kClamp);
  const Vec4 cmd = a.allocate(kHighThrust, kTrimMoment);
  const model::Wrench U = mixer.wrench(cmd);
  EXPECT_TRUE(a.status().rotor_saturated);
  EXPECT_GT(std::abs(U[1] - kTrimMoment[0]), 0.01);  // roll no longer what was asked
}

TEST(Allocation, FullRollAndPitchLeaveNoRoomForYaw) {
  // Mx, My at (nearly) the Eq. 10 bounds use the whole speed range of both rotor pairs: roll and
  // pitch are kept, the yaw fraction that fits is small.
  const model::Mixer mixer{model::VehicleParams{}};
  for (AllocationMode mode : {AllocationMode::kThrustLast, AllocationMode::kYawLast}) {
    Allocator a = make(mode);
    const Vec3 M(1.9, -1.9, 0.1);
    const Vec4 cmd = a.allocate(15.0, M);
    const model::Wrench U = mixer.wrench(cmd);
    EXPECT_NEAR(U[1], M[0], 1e-9);
    EXPECT_NEAR(U[2], M[1], 1e-9);
    EXPECT_LT(std::abs(U[3]), 0.1 * M[2]);
    EXPECT_TRUE(a.status().rotor_saturated);
  }
}

}  // namespace
}  // namespace rotorftc::control
