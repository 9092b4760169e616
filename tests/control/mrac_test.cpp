#include "rotorftc/control/mrac.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

#include "rotorftc/control/projection.hpp"
#include "rotorftc/math/random.hpp"

namespace rotorftc::control {
namespace {

constexpr double kDt = 1.0 / 500.0;
constexpr double kEps = 0.1;  // projection tolerance

Vec3 random_vec(math::Rng& rng, double scale) {
  return Vec3(rng.normal(), rng.normal(), rng.normal()) * scale;
}

TEST(Projection, IsTheIdentityInsideTheInnerBall) {
  const double phi_max = 2.0;
  const Vec3 phi(0.5, -0.3, 0.2);  // h < 0
  ASSERT_LT(projection_h<3>(phi, phi_max, kEps), 0.0);
  const Vec3 y(10.0, 20.0, -5.0);
  EXPECT_EQ(projection<3>(phi, y, phi_max, kEps), y);
}

TEST(Projection, RemovesTheOutwardComponentOnTheBoundary) {
  // On h = 1 (|phi| = phi_max) an outward y is projected onto the tangent plane.
  const double phi_max = 2.0;
  const Vec3 phi = Vec3(1.0, 2.0, -1.0).normalized() * phi_max;
  EXPECT_NEAR(projection_h<3>(phi, phi_max, kEps), 1.0, 1e-12);
  const Vec3 y(3.0, 1.0, 0.5);
  ASSERT_GT(phi.dot(y), 0.0);
  EXPECT_NEAR(phi.dot(projection<3>(phi, y, phi_max, kEps)), 0.0, 1e-12);
}

TEST(Projection, NeverIncreasesTheLyapunovDerivativeTerm) {
  // (phi - phi*)^T (Proj(phi, y) - y) <= 0 for every phi* with h(phi*) <= 0 (Lavretsky's lemma).
  math::Rng rng(11);
  const double phi_max = 3.0;
  const double r_inner = phi_max / std::sqrt(1.0 + kEps);
  for (int n = 0; n < 20000; ++n) {
    // phi anywhere in the bound set h <= 1, biased towards the annulus where Proj acts.
    Vec3 phi = random_vec(rng, 1.0).normalized() * rng.uniform(0.8 * r_inner, phi_max);
    Vec3 star = random_vec(rng, 1.0).normalized() * rng.uniform(0.0, r_inner);
    const Vec3 y = random_vec(rng, 10.0);
    const double term = (phi - star).dot(projection<3>(phi, y, phi_max, kEps) - y);
    ASSERT_LE(term, 1e-12) << "n " << n;
  }
}

TEST(Projection, KeepsAnEstimateInsideItsBoundForAdversarialInputs) {
  // phi' = Gamma Proj(phi, y) with y always pushing outwards, integrated with small steps.
  math::Rng rng(5);
  const double phi_max = 1.5, gamma = 100.0, h = 1e-7;  // steps << phi_max
  Vec3 phi = Vec3::Zero();
  for (int n = 0; n < 200000; ++n) {
    Vec3 y = random_vec(rng, 50.0);
    if (phi.dot(y) < 0.0) y = -y;  // adversarial: outward
    phi += h * gamma * projection<3>(phi, y, phi_max, kEps);
    ASSERT_LE(phi.norm(), phi_max * (1.0 + 1e-3)) << "n " << n;
  }
}

TEST(Projection, IntervalVersionKeepsTheBounds) {
  const double lo = 0.5, hi = 2.0;
  double w = 1.0;
  for (int n = 0; n < 100000; ++n) w += 1e-4 * projection_interval(w, 100.0, lo, hi, kEps);
  EXPECT_LE(w, hi * (1.0 + 1e-3));
  EXPECT_GT(w, 1.9);
  for (int n = 0; n < 100000; ++n) w += 1e-4 * projection_interval(w, -100.0, lo, hi, kEps);
  EXPECT_GE(w, lo * (1.0 - 1e-3));
}

TEST(RobustMrac, EstimatesStayInsideTheirBoundsForAdversarialInputs) {
  MracParams p;
  p.gamma_theta = p.gamma_sigma = p.gamma_omega = 1e5;  // aggressive on purpose
  for (OmegaMode mode : {OmegaMode::kScalar, OmegaMode::kPerAxis}) {
    p.omega_mode = mode;
    RobustMrac m(p, kDt);
    math::Rng rng(3);
    for (int k = 0; k < 20000; ++k) {
      m.update(random_vec(rng, 20.0), random_vec(rng, 20.0));
      const MracStatus& s = m.status();
      ASSERT_LE(s.theta_hat_1ps.norm(), p.theta_max_1ps * (1.0 + 1e-12));
      ASSERT_LE(s.sigma_hat_radps2.norm(), p.sigma_max_radps2 * (1.0 + 1e-12));
      ASSERT_GE(s.omega_hat.minCoeff(), p.omega_min);
      ASSERT_LE(s.omega_hat.maxCoeff(), p.omega_max);
      ASSERT_TRUE(s.v_radps2.allFinite());
    }
  }
}

TEST(RobustMrac, ReferenceModelIsTheExactFirstOrderResponseWithUnitDcGain) {
  MracParams p;
  RobustMrac m(p, kDt);
  m.reset(Vec3::Zero());
  const Vec3 R(1.0, -0.5, 0.25);
  for (int k = 1; k <= 400; ++k) {
    m.update(Vec3::Zero(), R);
    // Status holds xm at the start of step k, i.e. after k - 1 steps.
    const double t = (k - 1) * kDt;
    for (int i = 0; i < 3; ++i) {
      const double a = p.reference_poles_radps[i];
      ASSERT_NEAR(m.status().xm_radps[i], R[i] * (1.0 - std::exp(-a * t)), 1e-12);
    }
  }
}

TEST(RobustMrac, LyapunovMatrixSolvesTheLyapunovEquation) {
  MracParams p;
  p.lyapunov_q = Vec3(2.0, 3.0, 0.5);
  RobustMrac m(p, kDt);
  const Vec3 A = m.am_diagonal(), P = m.p_diagonal();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(2.0 * A[i] * P[i], -p.lyapunov_q[i], 1e-12);
}

TEST(RobustMrac, DisabledIsARateProportionalLoopWithFrozenEstimates) {
  MracParams p;
  p.enabled = false;
  RobustMrac m(p, kDt);
  math::Rng rng(9);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 x = random_vec(rng, 1.0), R = random_vec(rng, 1.0);
    const Vec3 v = m.update(x, R);
    const Vec3 expected = p.reference_poles_radps.cwiseProduct(R - x);  // A_m x + k_g R
    ASSERT_NEAR((v - expected).norm(), 0.0, 1e-12);
  }
  EXPECT_EQ(m.status().theta_hat_1ps, Vec3::Zero());
  EXPECT_EQ(m.status().sigma_hat_radps2, Vec3::Zero());
  EXPECT_EQ(m.status().omega_hat, Vec3::Ones());
}

// Plant with matched uncertainty of the form the predictor assumes (Eq. 21):
// x' = A_m x + omega u + theta |x|_inf + sigma, driven by u = v - A_m x = u_ad.
struct MatchedPlant {
  Vec3 omega, theta, sigma, a;
  Vec3 deriv(const Vec3& x, const Vec3& u) const {
    return -a.cwiseProduct(x) + omega.cwiseProduct(u) + theta * x.cwiseAbs().maxCoeff() + sigma;
  }
};

double predictor_error_rms(OmegaMode mode, const Vec3& omega_true, double t0, double t1) {
  MracParams p;
  p.omega_mode = mode;
  p.gamma_theta = 200.0;
  p.gamma_sigma = 2000.0;
  p.gamma_omega = 200.0;
  RobustMrac m(p, kDt);
  const MatchedPlant plant{omega_true, Vec3(0.8, -0.5, 0.3), Vec3(3.0, -2.0, 1.0),
                           p.reference_poles_radps};
  Vec3 x = Vec3::Zero();
  m.reset(x);
  double se = 0.0;
  long n = 0;
  for (int k = 0; k * kDt < t1; ++k) {
    const double t = k * kDt;
    const Vec3 R(std::sin(2.0 * t), 0.5 * std::cos(1.3 * t), 0.3 * std::sin(0.7 * t));
    const Vec3 v = m.update(x, R);
    const Vec3 u = v + p.reference_poles_radps.cwiseProduct(x);  // u_ad
    for (int j = 0; j < 10; ++j) {                               // RK4 sub-steps, u held
      const double h = kDt / 10.0;
      const Vec3 k1 = plant.deriv(x, u), k2 = plant.deriv(x + 0.5 * h * k1, u);
      const Vec3 k3 = plant.deriv(x + 0.5 * h * k2, u), k4 = plant.deriv(x + h * k3, u);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    if (t >= t0) {
      se += m.status().xtilde_radps.squaredNorm();
      ++n;
    }
  }
  return std::sqrt(se / static_cast<double>(n));
}

TEST(RobustMrac, PredictorErrorConvergesOnAPlantWithUnknownConstants) {
  for (OmegaMode mode : {OmegaMode::kScalar, OmegaMode::kPerAxis}) {
    const Vec3 omega = mode == OmegaMode::kScalar ? Vec3::Constant(0.7) : Vec3(0.6, 1.0, 0.8);
    const double early = predictor_error_rms(mode, omega, 0.0, 1.0);
    const double late = predictor_error_rms(mode, omega, 35.0, 40.0);
    EXPECT_GT(early, 0.02) << "the uncertainty must show before adaptation";
    EXPECT_LT(late, 0.1 * early) << "mode " << static_cast<int>(mode);
  }
}

TEST(RobustMrac, RejectsInvalidParameters) {
  MracParams p;
  p.reference_poles_radps = Vec3(30.0, -1.0, 8.0);
  EXPECT_THROW(RobustMrac(p, kDt), std::invalid_argument);
  p = MracParams{};
  p.omega_min = 0.0;
  EXPECT_THROW(RobustMrac(p, kDt), std::invalid_argument);
  p = MracParams{};
  p.omega_init = 5.0;
  EXPECT_THROW(RobustMrac(p, kDt), std::invalid_argument);
  try {
    p = MracParams{};
    p.gamma_sigma = -1.0;
    p.validate(kDt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma_sigma = -1: expected a number in [0, 1000000000)"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace rotorftc::control
