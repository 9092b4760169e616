#include "rotorftc/control/allocation.hpp"

#include <memory>
#include <vector>

#include "rotorftc/control/ftc/wls_allocator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "../support/ring_vehicle.hpp"

#include "../support/rotor_vector.hpp"

#include "rotorftc/math/random.hpp"

namespace rotorftc::control {
namespace {

constexpr AllocationMode kModes[] = {AllocationMode::kClamp, AllocationMode::kThrustLast,
                                     AllocationMode::kYawLast};

Allocator make(AllocationMode mode) {
  AllocationParams p;
  p.mode = mode;
  return Allocator(p, model::Airframe(model::VehicleParams{}));
}

TEST(Allocation, FeasibleWrenchIsReproducedExactlyByEveryMode) {
  const model::VehicleParams veh;
  const model::Airframe mixer{model::VehicleParams{}};
  math::Rng rng(8);
  for (AllocationMode mode : kModes) {
    Allocator a = make(mode);
    for (int n = 0; n < 1000; ++n) {
      const double T = rng.uniform(12.0, 20.0);
      const Vec3 M(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.05, 0.05));
      const RotorVector cmd = a.allocate(T, M);
      const Wrench U = mixer.wrench(cmd);  // Eq. 7
      ASSERT_NEAR(U[0], T, 1e-9);
      ASSERT_NEAR((U.tail<3>() - M).norm(), 0.0, 1e-11);
      ASSERT_FALSE(a.status().rotor_saturated);
    }
  }
}

TEST(Allocation, MomentsAreLimitedByEq10BeforeTheMixer) {
  const model::Airframe mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kClamp);
  a.allocate(15.0, Vec3(5.0, -5.0, 1.0));
  const Wrench& U = a.status().wrench_limited;
  EXPECT_DOUBLE_EQ(U[1], mixer.moment_max_Nm()[0]);
  EXPECT_DOUBLE_EQ(U[2], -mixer.moment_max_Nm()[0]);
  EXPECT_DOUBLE_EQ(U[3], mixer.moment_max_Nm()[2]);
  EXPECT_TRUE(a.status().moment_limited);
}

TEST(Allocation, EveryModeKeepsRotorCommandsWithinTheSpeedLimits) {
  const model::VehicleParams veh;
  math::Rng rng(12);
  for (AllocationMode mode : kModes) {
    Allocator a = make(mode);
    for (int n = 0; n < 2000; ++n) {
      const RotorVector cmd = a.allocate(
          rng.uniform(-5.0, 40.0), Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 1)),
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
  const model::Airframe mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kThrustLast);
  const RotorVector cmd = a.allocate(kHighThrust, kTrimMoment);
  const Wrench U = mixer.wrench(cmd);
  EXPECT_NEAR((U.tail<3>() - kTrimMoment).norm(), 0.0, 1e-9);
  EXPECT_LT(U[0], kHighThrust);
  EXPECT_NEAR(cmd.maxCoeff(), mixer.speed_max_rpm().maxCoeff(),
              1e-6);  // the limiting rotor is pinned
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
  const model::Airframe mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kYawLast);
  const RotorVector cmd = a.allocate(kHighThrust, kTrimMoment, 0.0);
  const Wrench U = mixer.wrench(cmd);
  EXPECT_NEAR(U[0], kHighThrust, 1e-9);
  EXPECT_NEAR(U[1], kTrimMoment[0], 1e-9);  // roll and pitch kept
  EXPECT_NEAR(U[2], kTrimMoment[1], 1e-9);
  EXPECT_LT(a.status().yaw_scale, 1.0);
  EXPECT_NEAR(U[3], a.status().yaw_scale * kTrimMoment[2], 1e-9);
}

TEST(Allocation, YawLastGivesYawItsAuthorityBackAtTheBudget) {
  const model::Airframe mixer{model::VehicleParams{}};
  AllocationParams p;
  p.mode = AllocationMode::kYawLast;
  Allocator yl(p, model::Airframe(model::VehicleParams{}));
  Allocator tl = make(AllocationMode::kThrustLast);
  const RotorVector a = yl.allocate(kHighThrust, kTrimMoment, -p.yaw_error_budget_rad);
  const RotorVector b = tl.allocate(kHighThrust, kTrimMoment);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
}

TEST(Allocation, ClampDistortsEveryAxis) {
  const model::Airframe mixer{model::VehicleParams{}};
  Allocator a = make(AllocationMode::kClamp);
  const RotorVector cmd = a.allocate(kHighThrust, kTrimMoment);
  const Wrench U = mixer.wrench(cmd);
  EXPECT_TRUE(a.status().rotor_saturated);
  EXPECT_GT(std::abs(U[1] - kTrimMoment[0]), 0.01);  // roll no longer what was asked
}

TEST(Allocation, FullRollAndPitchLeaveNoRoomForYaw) {
  // Mx, My at (nearly) the Eq. 10 bounds use the whole speed range of both rotor pairs: roll and
  // pitch are kept, the yaw fraction that fits is small.
  const model::Airframe mixer{model::VehicleParams{}};
  for (AllocationMode mode : {AllocationMode::kThrustLast, AllocationMode::kYawLast}) {
    Allocator a = make(mode);
    const Vec3 M(1.9, -1.9, 0.1);
    const RotorVector cmd = a.allocate(15.0, M);
    const Wrench U = mixer.wrench(cmd);
    EXPECT_NEAR(U[1], M[0], 1e-9);
    EXPECT_NEAR(U[2], M[1], 1e-9);
    EXPECT_LT(std::abs(U[3]), 0.1 * M[2]);
    EXPECT_TRUE(a.status().rotor_saturated);
  }
}

// Six and eight rotors: the pseudo-inverse reproduces a feasible wrench exactly (B P = I), and
// no command leaves the speed range whatever is asked.

class ManyRotors : public ::testing::TestWithParam<int> {};

TEST_P(ManyRotors, FeasibleWrenchIsReproducedAndCommandsStayInRange) {
  const model::Airframe af(testing::ring_vehicle(GetParam(), 0.275));
  math::Rng rng(21);
  for (AllocationMode mode : kModes) {
    AllocationParams p;
    p.mode = mode;
    Allocator a(p, af);
    for (int k = 0; k < 500; ++k) {
      const double T = rng.uniform(15.0, 25.0);
      const Vec3 M(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.05, 0.05));
      const RotorVector cmd = a.allocate(T, M);
      ASSERT_EQ(cmd.size(), GetParam());
      const Wrench U = af.wrench(cmd);
      ASSERT_NEAR(U[0], T, 1e-8);
      ASSERT_NEAR((U.tail<3>() - M).norm(), 0.0, 1e-10);
      ASSERT_FALSE(a.status().rotor_saturated);
      // Out of the envelope: still within every rotor's limits.
      const RotorVector big = a.allocate(rng.uniform(0.0, 80.0), 5.0 * M, rng.uniform(-1, 1));
      ASSERT_GE(big.minCoeff(), 0.0);
      ASSERT_LE(big.maxCoeff(), 6250.0 * (1.0 + 1e-12));
    }
  }
}

TEST_P(ManyRotors, ThrustLastGivesUpThrustBeforeAnyMomentWhenARotorSaturates) {
  const model::Airframe af(testing::ring_vehicle(GetParam(), 0.275));
  Allocator a(AllocationParams{}, af);
  const Vec3 M(0.8, -0.4, 0.05);
  const RotorVector cmd = a.allocate(af.thrust_max_N(), M);  // cannot fit with full thrust
  const Wrench U = af.wrench(cmd);
  EXPECT_NEAR((U.tail<3>() - M).norm(), 0.0, 1e-9);
  EXPECT_LT(U[0], af.thrust_max_N());
  EXPECT_NEAR(cmd.maxCoeff(), 6250.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(SixAndEight, ManyRotors, ::testing::Values(6, 8));

TEST(Allocation, AnEstimatedLostRotorIsNotCommandedAndTheRestGiveTheWrench) {
  // Hexarotor PPNNPN-like ring with rotor 2 (index 1) estimated lost: the pseudo-inverse of
  // B diag(e) has a zero row for it, and the five others reproduce any wrench they can.
  const model::Airframe af(testing::ring_vehicle(6, 0.275));
  Allocator a(AllocationParams{}, af);
  RotorVector e = RotorVector::Ones(6);
  e[1] = 0.0;
  a.set_effectiveness(e);
  const RotorVector cmd = a.allocate(12.0, Vec3(0.05, 0.02, 0.0));
  EXPECT_NEAR(cmd[1], 0.0, 1e-9);
  const Wrench U = af.wrench(cmd, e);
  EXPECT_NEAR(U[0], 12.0, 1e-8);
  EXPECT_NEAR(U[1], 0.05, 1e-9);
  EXPECT_NEAR(U[2], 0.02, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// The one allocation interface (control::ControlAllocator) and its two implementations: both
// give a feasible wrench, both treat a lost rotor as a zeroed column, both follow new limits.
std::vector<std::unique_ptr<ControlAllocator>> both(const model::Airframe& af) {
  std::vector<std::unique_ptr<ControlAllocator>> v;
  v.push_back(std::make_unique<Allocator>(AllocationParams{}, af));
  v.push_back(std::make_unique<ftc::WlsAllocator>(af, ftc::WlsParams{}));
  return v;
}

TEST(AllocationInterface, BothImplementationsGiveAFeasibleWrench) {
  const model::Airframe af(testing::ring_vehicle(6, 0.275));
  const Wrench want(14.0, 0.05, -0.04, 0.01);
  for (auto& a : both(af)) {
    ASSERT_EQ(a->n_rotors(), 6);
    const RotorVector cmd = a->allocate(want);
    const Wrench U = af.wrench(cmd);  // the model's own wrench of the commands
    // WLS trades a little of every axis for its regularisation (eps = 1e-4).
    EXPECT_NEAR(U[0], want[0], 2e-3);
    for (int k = 1; k < 4; ++k) EXPECT_NEAR(U[k], want[k], 2e-4) << k;
    EXPECT_NEAR((a->allocated_wrench() - U).norm(), 0.0, 1e-9);
  }
}

TEST(AllocationInterface, ALostRotorIsAZeroedColumnInBoth) {
  const model::Airframe af(testing::ring_vehicle(6, 0.275));
  RotorVector e = RotorVector::Ones(6);
  e[1] = 0.0;
  for (auto& a : both(af)) {
    a->set_effectiveness(e);
    const RotorVector cmd = a->allocate(Wrench(12.0, 0.05, 0.02, 0.0));
    // Whatever rotor 2 is commanded, it gives nothing: the others carry the wrench.
    const Wrench U = af.wrench(cmd, e);
    EXPECT_NEAR(U[0], 12.0, 2e-3);
    EXPECT_NEAR(U[1], 0.05, 2e-4);
    EXPECT_NEAR(U[2], 0.02, 2e-4);
    EXPECT_NEAR((a->allocated_wrench() - U).norm(), 0.0, 1e-9);
  }
}

TEST(AllocationInterface, NewLimitsBoundTheCommands) {
  const model::Airframe af(testing::ring_vehicle(6, 0.275));
  for (auto& a : both(af)) {
    a->set_limits(RotorVector::Constant(6, 1000.0), RotorVector::Constant(6, 4000.0));
    const RotorVector cmd = a->allocate(Wrench(1e3, 0.0, 0.0, 0.0));  // far more than fits
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(cmd[i], 4000.0 * (1 + 1e-12)) << i;
      EXPECT_GE(cmd[i], 1000.0 * (1 - 1e-12)) << i;
    }
    EXPECT_NEAR(cmd.minCoeff(), 4000.0, 1e-6);  // all at the new maximum
    EXPECT_THROW(a->set_limits(RotorVector::Constant(6, 10.0), RotorVector::Constant(6, 5.0)),
                 std::invalid_argument);
  }
}

}  // namespace
}  // namespace rotorftc::control
