#include "rotorftc/control/attitude_controller.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {
namespace {

constexpr double kDeg = kPi / 180.0;

TEST(AttitudeController, LevelAttitudeGivesProportionalBodyRates) {
  AttitudeParams p;
  AttitudeController c(p);
  const Vec3 e(0.05, -0.03, 0.1);
  const Vec3 R = c.update(Vec3::Zero(), e, Vec3::Zero());
  // At phi = theta = 0 the inverse of Eq. 3 is the identity.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(R[i], p.gain_1ps[i] * e[i], 1e-15);
}

TEST(AttitudeController, BodyRatesProduceTheCommandedEulerRates) {
  // Through Eq. 3, R gives back K e + feedforward at the measured attitude.
  AttitudeParams p;
  p.rate_limit_radps = Vec3::Constant(50.0);
  AttitudeController c(p);
  math::Rng rng(2);
  for (int n = 0; n < 1000; ++n) {
    const Vec3 euler(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-3.0, 3.0));
    const Vec3 cmd =
        euler + Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
    const Vec3 ff(0.0, 0.0, rng.uniform(-1.0, 1.0));
    const Vec3 R = c.update(euler, cmd, ff);
    Vec3 e = cmd - euler;
    e[2] = math::wrap_pi(e[2]);
    const Vec3 want = p.gain_1ps.cwiseProduct(e) + ff;
    ASSERT_NEAR((math::euler_rates_from_body_rates(euler, R) - want).norm(), 0.0, 1e-12);
  }
}

TEST(AttitudeController, YawErrorTakesTheShorterWayRound) {
  AttitudeController c(AttitudeParams{});
  const Vec3 euler(0.0, 0.0, -179.0 * kDeg);
  const Vec3 cmd(0.0, 0.0, 179.0 * kDeg);
  const Vec3 R = c.update(euler, cmd, Vec3::Zero());
  EXPECT_NEAR(c.status().euler_error_rad[2], -2.0 * kDeg, 1e-12);
  EXPECT_LT(R[2], 0.0);
}

TEST(AttitudeController, RateCommandsRespectTheLimits) {
  AttitudeParams p;
  AttitudeController c(p);
  const Vec3 R = c.update(Vec3::Zero(), Vec3(1.5, -1.5, 3.0), Vec3::Zero());
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(R[i]), p.rate_limit_radps[i]);
  EXPECT_TRUE(c.status().rate_limited);
}

TEST(AttitudeController, RejectsNegativeGains) {
  AttitudeParams p;
  p.gain_1ps[1] = -1.0;
  EXPECT_THROW(AttitudeController{p}, std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::control
