// The mixer against the paper's numbers (Eq. 7-10) and first-principles moments of the "+" layout.
#include <gtest/gtest.h>

#include <cmath>

#include "rotorftc/model/mixer.hpp"

namespace rotorftc::model {
namespace {

// Numbers the paper states (Sec. 2e, Eq. 9-10).
constexpr double kMaxSpeedRpm = 6250.0;
constexpr double kMaxThrustPerMotorN = 7.89;
constexpr double kPaperThrustMaxN = 31.56;
constexpr double kPaperMxyMaxNm = 1.917;
constexpr double kPaperMzMaxNm = 0.33;

TEST(Mixer, BoundsEqualThePapersEq9And10) {
  const Mixer m{VehicleParams{}};
  EXPECT_NEAR(m.thrust_max_N(), kPaperThrustMaxN, 1e-9);
  EXPECT_NEAR(m.moment_xy_max_Nm(), kPaperMxyMaxNm, 5e-4);  // paper rounds to 3 decimals
  EXPECT_NEAR(m.moment_z_max_Nm(), kPaperMzMaxNm, 5e-3);    // paper rounds 0.3266 to 0.33
  EXPECT_NEAR(VehicleParams{}.thrust_coeff_N_per_rpm2 * kMaxSpeedRpm * kMaxSpeedRpm,
              kMaxThrustPerMotorN, 1e-12);
}

TEST(Mixer, RoundTripsWrenchThroughSpeedsSquared) {
  const Mixer m{VehicleParams{}};
  const Wrench U(16.0, 0.3, -0.2, 0.05);
  const Vec4 w2 = m.speed_squared(U);
  ASSERT_TRUE((w2.array() > 0).all());
  const Vec4 speeds = w2.cwiseSqrt();
  EXPECT_LT((m.wrench(speeds) - U).norm(), 1e-12);
  EXPECT_LT((m.K() * m.K_inv() - Mat4::Identity()).norm(), 1e-12);
}

// Moments from r x F for rotors at the layout's positions, thrust along -z_B, and the yaw reaction
// of each rotor: the motor drives a counter-clockwise (seen from above, i.e. about -z_B) rotor,
// so the body is pushed about +z_B.
TEST(Mixer, MomentsMatchCrossProductsOfTheAirframeLayout) {
  const VehicleParams p;
  const Mixer m{p};
  const double l = p.arm_length_m;
  const Vec3 pos[4] = {{0, l, 0}, {0, -l, 0}, {l, 0, 0}, {-l, 0, 0}};  // right, left, front, rear
  const double spin_about_minus_z[4] = {+1, +1, -1, -1};                 // CCW, CCW, CW, CW
  const Vec4 speeds(4000, 4500, 5000, 3500);
  Vec3 M = Vec3::Zero();
  double T = 0;
  for (int i = 0; i < 4; ++i) {
    const double Ti = p.thrust_coeff_N_per_rpm2 * speeds[i] * speeds[i];
    const double Qi = p.torque_coeff_Nm_per_rpm2 * speeds[i] * speeds[i];
    T += Ti;
    M += pos[i].cross(Vec3(0, 0, -Ti));
    M += Vec3(0, 0, spin_about_minus_z[i] * Qi);  // reaction opposes the drive about -z
  }
  const Wrench U = m.wrench(speeds);
  EXPECT_NEAR(U[0], T, 1e-12);
  EXPECT_NEAR(U[1], M.x(), 1e-12);
  EXPECT_NEAR(U[2], M.y(), 1e-12);
  EXPECT_NEAR(U[3], M.z(), 1e-12);
}

TEST(Mixer, SpeedCommandClampsToTheLimits) {
  const Mixer m{VehicleParams{}};
  const Vec4 cmd = m.speed_command(Wrench(40.0, 3.0, 0.0, 0.0));  // beyond the envelope
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(cmd[i], 0.0);
    EXPECT_LE(cmd[i], kMaxSpeedRpm);
  }
  EXPECT_DOUBLE_EQ(cmd[1], kMaxSpeedRpm);  // the left rotor gives the positive roll moment
}

}  // namespace
}  // namespace rotorftc::model
