#include "rotorftc/control/second_order_filter.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rotorftc/math/random.hpp"

namespace rotorftc::control {
namespace {

constexpr double kWn = 50.0;    // Eq. 17
constexpr double kZeta = 0.55;  // Eq. 17
constexpr double kDt = 1.0 / 500.0;

// Analytic unit-step response of wn^2 / (s^2 + 2 zeta wn s + wn^2) from rest (zeta < 1).
double step_y(double t, double wn, double z) {
  const double wd = wn * std::sqrt(1.0 - z * z);
  return 1.0 -
         std::exp(-z * wn * t) * (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t));
}
double step_ydot(double t, double wn, double z) {
  const double wd = wn * std::sqrt(1.0 - z * z);
  return wn / std::sqrt(1.0 - z * z) * std::exp(-z * wn * t) * std::sin(wd * t);
}

TEST(SecondOrderFilter, DefaultsAreThePapersFilter) {
  const SecondOrderFilterParams p;
  EXPECT_DOUBLE_EQ(p.natural_freq_radps, kWn);
  EXPECT_DOUBLE_EQ(p.damping, kZeta);
}

TEST(SecondOrderFilter, HasUnitDcGainAndZeroSteadyDerivative) {
  SecondOrderFilter f(SecondOrderFilterParams{}, kDt);
  const Vec3 u(1.0, -2.0, 0.5);
  for (int k = 0; k < 2000; ++k) f.update(u);  // 4 s, many time constants (1/(zeta wn) = 36 ms)
  EXPECT_NEAR((f.y() - u).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.ydot().norm(), 0.0, 1e-10);
  // The discrete DC gain from the matrices themselves: (I - Ad)^-1 Bd = [1, 0].
  const Eigen::Vector2d dc = (Eigen::Matrix2d::Identity() - f.Ad()).inverse() * f.Bd();
  EXPECT_NEAR(dc[0], 1.0, 1e-12);
  EXPECT_NEAR(dc[1], 0.0, 1e-10);
}

TEST(SecondOrderFilter, StepResponseEqualsContinuousResponseAtSampleInstants) {
  for (double dt : {1.0 / 500.0, 1.0 / 1000.0, 1.0 / 200.0}) {
    SecondOrderFilter f(SecondOrderFilterParams{}, dt);
    for (int k = 1; k <= 200; ++k) {
      f.update(Vec3::Ones());
      const double t = k * dt;
      EXPECT_NEAR(f.y()[0], step_y(t, kWn, kZeta), 1e-12) << "dt " << dt << " k " << k;
      // The derivative output is the state, equal to the analytic derivative of the response.
      EXPECT_NEAR(f.ydot()[1], step_ydot(t, kWn, kZeta), 1e-9) << "dt " << dt << " k " << k;
    }
  }
}

TEST(SecondOrderFilter, OvershootAndPeakTimeMatchNaturalFrequencyAndDamping) {
  // Second-order step response: overshoot exp(-pi zeta / sqrt(1 - zeta^2)) at t = pi / wd.
  constexpr double kFineDt = 1e-5;
  SecondOrderFilter f(SecondOrderFilterParams{}, kFineDt);
  double peak = 0.0, t_peak = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    f.update(Vec3::Ones());
    if (f.y()[0] > peak) {
      peak = f.y()[0];
      t_peak = k * kFineDt;
    }
  }
  const double overshoot = std::exp(-kPi * kZeta / std::sqrt(1.0 - kZeta * kZeta));
  const double wd = kWn * std::sqrt(1.0 - kZeta * kZeta);
  EXPECT_NEAR(peak - 1.0, overshoot, 1e-8);
  EXPECT_NEAR(t_peak, kPi / wd, 2.0 * kFineDt);
}

TEST(SecondOrderFilter, MatchesFineIntegrationForPiecewiseConstantInput) {
  // Independent reference: RK4 with a tiny step on the continuous model, input held per sample.
  math::Rng rng(7);
  SecondOrderFilter f(SecondOrderFilterParams{}, kDt);
  double y = 0.0, yd = 0.0;
  constexpr int kSub = 200;
  const double h = kDt / kSub;
  auto deriv = [](double yy, double yyd, double u, double& dy, double& dyd) {
    dy = yyd;
    dyd = kWn * kWn * (u - yy) - 2.0 * kZeta * kWn * yyd;
  };
  for (int k = 0; k < 300; ++k) {
    const double u = rng.uniform(-1.0, 1.0);
    f.update(Vec3::Constant(u));
    for (int j = 0; j < kSub; ++j) {
      double a1, b1, a2, b2, a3, b3, a4, b4;
      deriv(y, yd, u, a1, b1);
      deriv(y + 0.5 * h * a1, yd + 0.5 * h * b1, u, a2, b2);
      deriv(y + 0.5 * h * a2, yd + 0.5 * h * b2, u, a3, b3);
      deriv(y + h * a3, yd + h * b3, u, a4, b4);
      y += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
      yd += h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
    }
    ASSERT_NEAR(f.y()[2], y, 1e-10);
    ASSERT_NEAR(f.ydot()[2], yd, 1e-8);
  }
}

TEST(SecondOrderFilter, ResetStartsAtRest) {
  SecondOrderFilter f(SecondOrderFilterParams{}, kDt);
  const Vec3 u(0.3, -0.1, 2.0);
  f.reset(u);
  f.update(u);
  EXPECT_NEAR((f.y() - u).norm(), 0.0, 1e-14);
  EXPECT_NEAR(f.ydot().norm(), 0.0, 1e-12);
}

TEST(SecondOrderFilter, RejectsInvalidParameters) {
  SecondOrderFilterParams p;
  p.natural_freq_radps = -1.0;
  EXPECT_THROW(SecondOrderFilter(p, kDt), std::invalid_argument);
  p = SecondOrderFilterParams{};
  p.damping = 0.0;
  EXPECT_THROW(SecondOrderFilter(p, kDt), std::invalid_argument);
  p = SecondOrderFilterParams{};
  p.natural_freq_radps = 2000.0;  // above pi / dt at 500 Hz
  EXPECT_THROW(SecondOrderFilter(p, kDt), std::invalid_argument);
  EXPECT_THROW(SecondOrderFilter(SecondOrderFilterParams{}, 0.0), std::invalid_argument);
  try {
    p = SecondOrderFilterParams{};
    p.damping = std::nan("");
    p.validate(kDt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping = nan: expected a number in (0, 10)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rotorftc::control
