// Wind model: MIL-F-8785C scales against the formulas, the exact discretisation against the
// continuous Dryden model, long-run statistics, determinism, axes and the hot-path contract.
#include "rotorftc/environment/wind.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/allocation_counter.hpp"

using rotorftc::testing::g_allocations;

namespace rotorftc::environment {
namespace {

constexpr double kFt = 0.3048;  // m per ft, independent of the library's constant
constexpr double kE = 2.71828182845904523536;
constexpr std::uint64_t kSeed = 20240611;

// Low-altitude MIL-F-8785C formulas, written out independently (h in ft, W20 in m/s).
struct LowAltitude {
  double sigma_u, sigma_w, L_u_m, L_w_m;
};
LowAltitude low_altitude(double h_ft, double w20_mps) {
  const double d = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * w20_mps;
  return {sigma_w / std::pow(d, 0.4), sigma_w, h_ft / std::pow(d, 1.2) * kFt, h_ft * kFt};
}

void expect_rel(double actual, double expected, double rel, const char* what) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

DrydenParams enabled_dryden() {
  DrydenParams p;
  p.enabled = true;
  return p;
}

// --- dryden_scales ----------------------------------------------------------------------------

TEST(DrydenScales, MatchTheStandardsValuesForTheVehicleAtTwoMetres) {
  const DrydenScales s = dryden_scales(enabled_dryden(), 2.0);
  // MIL-F-8785C at the vehicle's 2 m (docs/environment.md): sigma_w = 1.5, sigma_u = sigma_v
  // = 2.94, L_u = 23, L_w = 3.05 (10 ft).
  EXPECT_NEAR(s.sigma_w_mps, 1.5, 1e-12);
  EXPECT_NEAR(s.sigma_u_mps, 2.94, 0.01);
  EXPECT_NEAR(s.sigma_v_mps, 2.94, 0.01);
  EXPECT_NEAR(s.L_u_m, 23.0, 0.1);
  EXPECT_NEAR(s.L_v_m, s.L_u_m, 1e-12);
  EXPECT_NEAR(s.L_w_m, 10.0 * kFt, 1e-12);
  const LowAltitude f = low_altitude(10.0, 15.0);  // 2 m = 6.6 ft, clamped to 10 ft
  expect_rel(s.sigma_u_mps, f.sigma_u, 1e-12, "sigma_u");
  expect_rel(s.L_u_m, f.L_u_m, 1e-12, "L_u");
}

TEST(DrydenScales, ClampHeightAtTenFeetIncludingBelowGround) {
  const DrydenParams p = enabled_dryden();
  const DrydenScales at10 = dryden_scales(p, 10.0 * kFt);
  for (double h_m : {0.0, 1.0, -5.0}) {
    const DrydenScales s = dryden_scales(p, h_m);
    EXPECT_DOUBLE_EQ(s.sigma_u_mps, at10.sigma_u_mps) << h_m;
    EXPECT_DOUBLE_EQ(s.L_u_m, at10.L_u_m) << h_m;
    EXPECT_DOUBLE_EQ(s.L_w_m, at10.L_w_m) << h_m;
  }
}

TEST(DrydenScales, FollowLowAltitudeFormulasAt500ft) {
  DrydenParams p = enabled_dryden();
  p.w20_mps = 7.5;
  const DrydenScales s = dryden_scales(p, 500.0 * kFt);
  const LowAltitude f = low_altitude(500.0, 7.5);
  expect_rel(s.sigma_w_mps, 0.75, 1e-12, "sigma_w");
  expect_rel(s.sigma_u_mps, f.sigma_u, 1e-12, "sigma_u");
  expect_rel(s.sigma_v_mps, f.sigma_u, 1e-12, "sigma_v");
  expect_rel(s.L_u_m, f.L_u_m, 1e-12, "L_u");
  expect_rel(s.L_v_m, f.L_u_m, 1e-12, "L_v");
  expect_rel(s.L_w_m, 500.0 * kFt, 1e-12, "L_w");
}

TEST(DrydenScales, InterpolateTheHighAltitudeTableAt3000ft) {
  // 1e-2 row: 6.9 ft/s at 1750 ft, 7.4 ft/s at 3750 ft; linear in altitude.
  const double sigma_fps = 6.9 + (3000.0 - 1750.0) / (3750.0 - 1750.0) * (7.4 - 6.9);
  const DrydenScales s = dryden_scales(enabled_dryden(), 3000.0 * kFt);
  for (double sigma : {s.sigma_u_mps, s.sigma_v_mps, s.sigma_w_mps})
    expect_rel(sigma, sigma_fps * kFt, 1e-12, "sigma");
  for (double L : {s.L_u_m, s.L_v_m, s.L_w_m}) expect_rel(L, 533.4, 1e-12, "L");
}

TEST(DrydenScales, HitTheOneInAHundredRowAtItsBreakpoints) {
  // MIL-F-8785C Fig. 7, 1e-2 row, ft/s at 3750, 7500, 15000 ft: 7.4, 6.7, 4.6 (1750 ft is below
  // 2000 ft).
  const double alt_ft[] = {3750.0, 7500.0, 15000.0};
  const double sigma_fps[] = {7.4, 6.7, 4.6};
  for (int i = 0; i < 3; ++i) {
    const DrydenScales s = dryden_scales(enabled_dryden(), alt_ft[i] * kFt);
    expect_rel(s.sigma_w_mps, sigma_fps[i] * kFt, 1e-12, "sigma");
  }
}

TEST(DrydenScales, UseTheRequestedExceedanceRow) {
  // MIL-F-8785C Fig. 7 values at table breakpoints for other probabilities.
  struct Case {
    double prob, alt_ft, sigma_fps;
  };
  const Case cases[] = {{2e-1, 3750.0, 1.5},  {1e-1, 3750.0, 3.3},  {1e-3, 3750.0, 10.6},
                        {1e-4, 7500.0, 15.1}, {1e-5, 7500.0, 23.6}, {1e-6, 15000.0, 30.7}};
  for (const Case& c : cases) {
    DrydenParams p = enabled_dryden();
    p.prob_exceedance = c.prob;
    EXPECT_NO_THROW(p.validate()) << c.prob;
    expect_rel(dryden_scales(p, c.alt_ft * kFt).sigma_u_mps, c.sigma_fps * kFt, 1e-12, "row");
  }
}

TEST(DrydenScales, BlendLinearlyAndContinuouslyBetween1000And2000ft) {
  const DrydenParams p = enabled_dryden();
  const double sigma_low = 0.1 * p.w20_mps;  // at 1000 ft: d = 1, sigma_u = sigma_w
  const double L_low = 1000.0 * kFt;         // at 1000 ft: L_u = L_w = h
  const double sigma_high = (6.9 + 250.0 / 2000.0 * 0.5) * kFt;  // table at 2000 ft
  const double L_high = p.scale_length_high_m;
  const DrydenScales mid = dryden_scales(p, 1500.0 * kFt);
  expect_rel(mid.sigma_u_mps, 0.5 * (sigma_low + sigma_high), 1e-12, "sigma at 1500 ft");
  expect_rel(mid.L_w_m, 0.5 * (L_low + L_high), 1e-12, "L at 1500 ft");

  constexpr double kEpsFt = 1e-6;
  for (double edge_ft : {1000.0, 2000.0}) {
    const DrydenScales below = dryden_scales(p, (edge_ft - kEpsFt) * kFt);
    const DrydenScales above = dryden_scales(p, (edge_ft + kEpsFt) * kFt);
    const double b[6] = {below.sigma_u_mps, below.sigma_v_mps, below.sigma_w_mps,
                         below.L_u_m,       below.L_v_m,       below.L_w_m};
    const double a[6] = {above.sigma_u_mps, above.sigma_v_mps, above.sigma_w_mps,
                         above.L_u_m,       above.L_v_m,       above.L_w_m};
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(a[i], b[i], 1e-6 * std::abs(b[i])) << edge_ft << " " << i;
  }
}

// --- exact discretisation ---------------------------------------------------------------------

// Composite Simpson rule of integral_0^h e^{-2u} u^k du.
double simpson_moment(int k, double h) {
  constexpr int kIntervals = 20000;
  const double step = h / kIntervals;
  double sum = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const double u = i * step;
    const double f = std::exp(-2.0 * u) * std::pow(u, k);
    sum += f * ((i == 0 || i == kIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  return sum * step / 3.0;
}

TEST(DrydenPairStep, ProcessNoiseMatchesQuadratureOfTheContinuousFilter) {
  // Normalised states z1 = sqrt(2 tau) y1, z2 = 2 sqrt(tau) y2 turn Qd = (1/tau) int e^{-2u}
  // [[1, u], [u, u^2]] du into [[2 I0, 2 sqrt2 I1], [2 sqrt2 I1, 4 I2]].
  for (double h : {1e-7, 1e-4, 1e-2, 0.3, 0.4999, 0.5, 0.5001, 1.0, 3.0, 12.0}) {
    const DrydenPairStep s = dryden_pair_step(h);
    expect_rel(s.q11, 2.0 * simpson_moment(0, h), 1e-9, "q11");
    expect_rel(s.q12, 2.0 * std::sqrt(2.0) * simpson_moment(1, h), 1e-9, "q12");
    expect_rel(s.q22, 4.0 * simpson_moment(2, h), 1e-9, "q22");
  }
}

TEST(DrydenPairStep, TransitionIsTheMatrixExponentialOfTheTwoLags) {
  // Unnormalised A dt = h [[-1, 0], [1, -1]]; exp by its Taylor series; then D Phi D^-1 with
  // D = diag(sqrt2, 2) (tau = 1).
  for (double h : {1e-3, 0.05, 0.7, 2.5}) {
    Eigen::Matrix2d A;
    A << -h, 0.0, h, -h;
    Eigen::Matrix2d term = Eigen::Matrix2d::Identity(), phi = Eigen::Matrix2d::Identity();
    for (int k = 1; k < 60; ++k) {
      term = term * A / static_cast<double>(k);
      phi += term;
    }
    const Eigen::Matrix2d D = Eigen::Vector2d(std::sqrt(2.0), 2.0).asDiagonal();
    const Eigen::Matrix2d phi_n = D * phi * D.inverse();
    const DrydenPairStep s = dryden_pair_step(h);
    EXPECT_NEAR(s.decay, phi_n(0, 0), 1e-14);
    EXPECT_NEAR(s.decay, phi_n(1, 1), 1e-14);
    EXPECT_NEAR(s.coupling, phi_n(1, 0), 1e-14);
    EXPECT_NEAR(0.0, phi_n(0, 1), 1e-14);
  }
}

Eigen::Matrix2d phi_of(const DrydenPairStep& s) {
  Eigen::Matrix2d phi;
  phi << s.decay, 0.0, s.coupling, s.decay;
  return phi;
}
Eigen::Matrix2d q_of(const DrydenPairStep& s) {
  Eigen::Matrix2d q;
  q << s.q11, s.q12, s.q12, s.q22;
  return q;
}

TEST(DrydenPairStep, KeepsTheStationaryCovarianceAndComposesOverSteps) {
  Eigen::Matrix2d P;  // unit variances, correlation 1/sqrt2
  P << 1.0, 1.0 / std::sqrt(2.0), 1.0 / std::sqrt(2.0), 1.0;
  for (double h : {1e-6, 0.01, 0.5, 4.0}) {
    const DrydenPairStep s = dryden_pair_step(h);
    const Eigen::Matrix2d P1 = phi_of(s) * P * phi_of(s).transpose() + q_of(s);
    EXPECT_LT((P1 - P).cwiseAbs().maxCoeff(), 1e-14) << h;
    // Two steps of h equal one step of 2h.
    const DrydenPairStep s2 = dryden_pair_step(2.0 * h);
    const Eigen::Matrix2d Q2 = phi_of(s) * q_of(s) * phi_of(s).transpose() + q_of(s);
    EXPECT_LT((Q2 - q_of(s2)).cwiseAbs().maxCoeff(), 1e-14 + 1e-12 * q_of(s2)(1, 1)) << h;
    EXPECT_LT((phi_of(s) * phi_of(s) - phi_of(s2)).cwiseAbs().maxCoeff(), 1e-15) << h;
  }
}

TEST(DrydenPairStep, OutputHasTheDrydenAutocorrelation) {
  // (1 + sqrt3 tau s)/(1 + tau s)^2 = sqrt3/(1 + tau s) + (1 - sqrt3)/(1 + tau s)^2, so the
  // output is sqrt3 y1 + (1 - sqrt3) y2 = (1/sqrt tau)(sqrt(3/2) z1 + (1 - sqrt3)/2 z2).
  // Its lag-k covariance c' Phi^k P c must be the Dryden R(xi)/sigma^2 = (1 - xi/2L) e^{-xi/L}.
  const Eigen::Vector2d c(std::sqrt(1.5), (1.0 - std::sqrt(3.0)) / 2.0);
  Eigen::Matrix2d P;
  P << 1.0, 1.0 / std::sqrt(2.0), 1.0 / std::sqrt(2.0), 1.0;
  constexpr double kH = 0.05;
  const Eigen::Matrix2d phi = phi_of(dryden_pair_step(kH));
  Eigen::Matrix2d phi_k = Eigen::Matrix2d::Identity();
  for (int k = 0; k <= 200; ++k) {
    const double x = k * kH;
    EXPECT_NEAR(c.dot(phi_k * P * c), (1.0 - 0.5 * x) * std::exp(-x), 1e-12) << k;
    phi_k = phi * phi_k;
  }
}

// --- long runs ------------------------------------------------------------------------------

struct Series {
  std::vector<double> n, e, d;
};

Series run(const WindParams& wp, std::uint64_t seed, double dt, int steps, const Vec3& p_W,
           const Vec3& v_W) {
  WindModel model(wp, seed);
  Series s;
  s.n.reserve(static_cast<std::size_t>(steps));
  s.e.reserve(static_cast<std::size_t>(steps));
  s.d.reserve(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    model.step(dt, p_W, v_W);
    const Vec3& t = model.turbulence_W_mps();
    s.n.push_back(t.x());
    s.e.push_back(t.y());
    s.d.push_back(t.z());
  }
  return s;
}

double mean(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  return m / static_cast<double>(x.size());
}

// Sample autocovariance at a lag (about the sample mean).
double autocov(const std::vector<double>& x, int lag) {
  const double m = mean(x);
  const std::size_t n = x.size() - static_cast<std::size_t>(lag);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    sum += (x[i] - m) * (x[i + static_cast<std::size_t>(lag)] - m);
  return sum / static_cast<double>(n);
}

double dryden_rho(double xi_over_L) { return (1.0 - 0.5 * xi_over_L) * std::exp(-xi_over_L); }

// Hovering at 2 m in a 10 m/s east wind: V = 10 m/s, u east, v south, w down.
constexpr double kWindEast = 10.0;
constexpr double kHeightM = 2.0;
constexpr double kStepRatio = 0.05;  // h = dt V / L of the component under test
constexpr int kSamples = 400000;     // T / tau = 2e4 correlation times
// Tolerances: the sample variance of a process with correlation rho has relative standard error
// sqrt(2 int rho^2 dt / T): sqrt(2 tau / T) = 1.0% for u (rho = e^-t/tau) and
// sqrt(1.25 tau / T) = 0.8% for v, w (int rho^2 = 5/8 tau); 5% is >= 5 standard errors. The
// autocorrelation estimates have standard errors ~ sqrt(tau / T) ~ 0.01: 0.04 is >= 4.
constexpr double kVarianceTol = 0.05;
constexpr double kRhoTol = 0.04;
constexpr double kMeanTol = 0.05;  // in units of sigma: standard error sqrt(2 tau / T) = 0.01

WindParams east_wind(double sample_rate_hz) {
  WindParams wp;
  wp.mean_W_mps = Vec3(0.0, kWindEast, 0.0);
  wp.dryden = enabled_dryden();
  wp.dryden.sample_rate_hz = sample_rate_hz;
  return wp;
}

TEST(WindModel, LongRunAlongWindAndLateralMatchSigmaAndDrydenCorrelation) {
  const DrydenScales sc = dryden_scales(enabled_dryden(), kHeightM);
  const double dt = kStepRatio * sc.L_u_m / kWindEast;
  const Series s =
      run(east_wind(1.0 / dt), kSeed, dt, kSamples, Vec3(0, 0, -kHeightM), Vec3::Zero());
  const double var_u = autocov(s.e, 0), var_v = autocov(s.n, 0);
  EXPECT_NEAR(var_u / (sc.sigma_u_mps * sc.sigma_u_mps), 1.0, kVarianceTol);
  EXPECT_NEAR(var_v / (sc.sigma_v_mps * sc.sigma_v_mps), 1.0, kVarianceTol);
  EXPECT_NEAR(mean(s.e) / sc.sigma_u_mps, 0.0, kMeanTol);
  EXPECT_NEAR(mean(s.n) / sc.sigma_v_mps, 0.0, kMeanTol);
  // u: exponential with correlation time L_u / V; lag tau = 1 / kStepRatio samples.
  const int lag_tau = static_cast<int>(std::lround(1.0 / kStepRatio));
  EXPECT_NEAR(autocov(s.e, lag_tau) / var_u, 1.0 / kE, kRhoTol);
  EXPECT_NEAR(autocov(s.e, 2 * lag_tau) / var_u, 1.0 / (kE * kE), kRhoTol);
  // v: Dryden lateral autocorrelation.
  for (int lag : {lag_tau / 2, lag_tau, 2 * lag_tau})
    EXPECT_NEAR(autocov(s.n, lag) / var_v, dryden_rho(lag * kStepRatio), kRhoTol) << lag;
  // Components are independent.
  double cross = 0.0;
  const double mu = mean(s.e), mv = mean(s.n);
  for (std::size_t i = 0; i < s.e.size(); ++i) cross += (s.e[i] - mu) * (s.n[i] - mv);
  EXPECT_NEAR(cross / static_cast<double>(s.e.size()) / std::sqrt(var_u * var_v), 0.0, kRhoTol);
}

TEST(WindModel, LongRunVerticalMatchesSigmaAndDrydenCorrelation) {
  const DrydenScales sc = dryden_scales(enabled_dryden(), kHeightM);
  const double dt = kStepRatio * sc.L_w_m / kWindEast;
  const Series s =
      run(east_wind(1.0 / dt), kSeed + 1, dt, kSamples, Vec3(0, 0, -kHeightM), Vec3::Zero());
  const double var_w = autocov(s.d, 0);
  EXPECT_NEAR(var_w / (sc.sigma_w_mps * sc.sigma_w_mps), 1.0, kVarianceTol);
  EXPECT_NEAR(mean(s.d) / sc.sigma_w_mps, 0.0, kMeanTol);
  const int lag_tau = static_cast<int>(std::lround(1.0 / kStepRatio));
  for (int lag : {lag_tau / 2, lag_tau, 2 * lag_tau, 3 * lag_tau})
    EXPECT_NEAR(autocov(s.d, lag) / var_w, dryden_rho(lag * kStepRatio), kRhoTol) << lag;
}

TEST(WindModel, StatisticsStayExactForStepsAsLongAsTheCorrelationTime) {
  // One update per correlation length (h = 1) at 3000 ft where L_u = L_v = L_w = 533.4 m: an
  // Euler discretisation would be far off; the exact one keeps variance sigma^2, rho_u(1) = 1/e
  // and rho_v(1) = rho_w(1) = 1/(2e). T / tau = 1e5; standard errors < 0.005.
  constexpr double kAltM = 3000.0 * kFt;
  constexpr int kN = 100000;
  const DrydenScales sc = dryden_scales(enabled_dryden(), kAltM);
  const double dt = sc.L_u_m / kWindEast;
  const Series s = run(east_wind(1.0 / dt), kSeed + 2, dt, kN, Vec3(0, 0, -kAltM), Vec3::Zero());
  const double sigma2 = sc.sigma_u_mps * sc.sigma_u_mps;
  const std::vector<double>* comps[3] = {&s.e, &s.n, &s.d};
  const double rho1[3] = {1.0 / kE, 0.5 / kE, 0.5 / kE};
  for (int c = 0; c < 3; ++c) {
    const double var = autocov(*comps[c], 0);
    EXPECT_NEAR(var / sigma2, 1.0, 0.03) << c;
    EXPECT_NEAR(autocov(*comps[c], 1) / var, rho1[c], 0.02) << c;
  }
}

TEST(WindModel, FirstSampleIsDrawnFromTheStationaryDistribution) {
  // No start-up transient: across independent seeds the very first sample already has variance
  // sigma^2 in every component (4000 iid samples: standard error sqrt(2/4000) = 2.2%; 10%
  // allowed). A wrong initial correlation of the (z1, z2) states would give 1.63 sigma^2.
  constexpr int kSeeds = 4000;
  const DrydenScales sc = dryden_scales(enabled_dryden(), kHeightM);
  const WindParams wp = east_wind(100.0);
  Vec3 sum2 = Vec3::Zero();
  for (int k = 0; k < kSeeds; ++k) {
    WindModel model(wp, static_cast<std::uint64_t>(k));
    model.step(0.001, Vec3(0, 0, -kHeightM), Vec3::Zero());
    sum2 += model.turbulence_W_mps().cwiseProduct(model.turbulence_W_mps());
  }
  const Vec3 var = sum2 / static_cast<double>(kSeeds);  // mean is zero by construction
  EXPECT_NEAR(var.y() / (sc.sigma_u_mps * sc.sigma_u_mps), 1.0, 0.10);  // u (east)
  EXPECT_NEAR(var.x() / (sc.sigma_v_mps * sc.sigma_v_mps), 1.0, 0.10);  // v (south)
  EXPECT_NEAR(var.z() / (sc.sigma_w_mps * sc.sigma_w_mps), 1.0, 0.10);  // w (down)
}

// Independent reference for one second-order component: unnormalised lag states y = (y1, y2)
// with tau dy1/dt = -y1 + n, tau dy2/dt = -y2 + y1, Qd from the closed-form integrals, the
// Cholesky factors from Eigen, output sigma sqrt(tau) (sqrt3 y1 + (1 - sqrt3) y2).
struct ReferencePair {
  Eigen::Vector2d y = Eigen::Vector2d::Zero();
  void init(double tau, math::Rng& rng) {
    Eigen::Matrix2d P;
    P << 0.5, 0.25, 0.25, 0.25;
    const double n1 = rng.normal();
    const double n2 = rng.normal();
    y = Eigen::Matrix2d(Eigen::Matrix2d(P / tau).llt().matrixL()) * Eigen::Vector2d(n1, n2);
  }
  void step(double h, double tau, math::Rng& rng) {
    Eigen::Matrix2d phi;
    phi << 1.0, 0.0, h, 1.0;
    const double e = std::exp(-2.0 * h);
    const double i0 = (1.0 - e) / 2.0;
    const double i1 = (1.0 - e * (1.0 + 2.0 * h)) / 4.0;
    const double i2 = (1.0 - e * (1.0 + 2.0 * h + 2.0 * h * h)) / 4.0;
    Eigen::Matrix2d Q;
    Q << i0, i1, i1, i2;
    const double n1 = rng.normal();
    const double n2 = rng.normal();
    y = std::exp(-h) * phi * y +
        Eigen::Matrix2d(Eigen::Matrix2d(Q / tau).llt().matrixL()) * Eigen::Vector2d(n1, n2);
  }
  double out(double sigma, double tau) const {
    return sigma * std::sqrt(tau) * (std::sqrt(3.0) * y.x() + (1.0 - std::sqrt(3.0)) * y.y());
  }
};

TEST(WindModel, MatchesAnIndependentReferenceImplementation) {
  // Hover at 2 m in a 10 m/s wind toward (0.6, 0.8): u along it, v = (-0.8, 0.6) (east of u),
  // w down. Documented draw order: u, v (2), w (2) at the first step and at every update.
  constexpr double kUpdate = 0.1;  // s
  WindParams wp = east_wind(1.0 / kUpdate);
  wp.mean_W_mps = Vec3(6.0, 8.0, 0.0);
  const LowAltitude f = low_altitude(10.0, wp.dryden.w20_mps);
  const double tau_u = f.L_u_m / 10.0, tau_w = f.L_w_m / 10.0;
  WindModel model(wp, kSeed);
  math::Rng rng(kSeed);  // the model's seed is its stream seed
  double zu = rng.normal();
  ReferencePair v, w;
  v.init(tau_u, rng);
  w.init(tau_w, rng);
  for (int k = 0; k < 2000; ++k) {
    if (k > 0) {
      const double a = std::exp(-kUpdate / tau_u);
      zu = a * zu + std::sqrt(1.0 - a * a) * rng.normal();
      v.step(kUpdate / tau_u, tau_u, rng);
      w.step(kUpdate / tau_w, tau_w, rng);
    }
    const double u_ref = f.sigma_u * zu;
    const double v_ref = v.out(f.sigma_u, tau_u);
    const Vec3 expected(0.6 * u_ref - 0.8 * v_ref, 0.8 * u_ref + 0.6 * v_ref,
                        w.out(f.sigma_w, tau_w));
    const Vec3 wind = model.step(kUpdate, Vec3(0, 0, -kHeightM), Vec3::Zero());
    ASSERT_LT((wind - wp.mean_W_mps - expected).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

// --- determinism, modes, axes ----------------------------------------------------------------

constexpr double kDt = 0.001;  // physics step
constexpr int kShortRun = 3000;
const Vec3 kPos(0.0, 0.0, -2.0);
const Vec3 kVel(3.0, -1.0, 0.5);

TEST(WindModel, SameSeedGivesBitIdenticalSequenceAndDifferentSeedsDiffer) {
  const WindParams wp = east_wind(100.0);
  const Series a = run(wp, kSeed, kDt, kShortRun, kPos, kVel);
  const Series b = run(wp, kSeed, kDt, kShortRun, kPos, kVel);
  const Series c = run(wp, kSeed + 1, kDt, kShortRun, kPos, kVel);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.e, b.e);
  EXPECT_EQ(a.d, b.d);
  EXPECT_NE(a.n, c.n);
  EXPECT_NE(a.e, c.e);
  EXPECT_NE(a.d, c.d);
}

TEST(WindModel, ResetRestartsTheSequence) {
  const WindParams wp = east_wind(100.0);
  const Series fresh = run(wp, kSeed, kDt, kShortRun, kPos, kVel);
  WindModel model(wp, kSeed + 7);
  for (int i = 0; i < 500; ++i) model.step(kDt, kPos, kVel);
  model.reset(kSeed);
  for (int i = 0; i < kShortRun; ++i) {
    model.step(kDt, kPos, kVel);
    ASSERT_EQ(model.turbulence_W_mps().x(), fresh.n[static_cast<std::size_t>(i)]) << i;
    ASSERT_EQ(model.turbulence_W_mps().z(), fresh.d[static_cast<std::size_t>(i)]) << i;
  }
}

TEST(WindModel, DisabledReturnsTheMeanWindExactly) {
  WindParams wp;
  wp.mean_W_mps = Vec3(1.25, -3.5, 0.75);
  WindModel model(wp, kSeed);
  for (int i = 0; i < 100; ++i) {
    const Vec3 w = model.step(kDt, kPos, kVel);
    ASSERT_EQ(w.x(), wp.mean_W_mps.x());
    ASSERT_EQ(w.y(), wp.mean_W_mps.y());
    ASSERT_EQ(w.z(), wp.mean_W_mps.z());
    ASSERT_EQ(model.turbulence_W_mps(), Vec3::Zero());
  }
}

TEST(WindModel, ReturnsMeanPlusTurbulenceAndStartsStationary) {
  const WindParams wp = east_wind(100.0);
  WindModel model(wp, kSeed);
  const Vec3 w = model.step(kDt, kPos, kVel);
  EXPECT_EQ(w, wp.mean_W_mps + model.turbulence_W_mps());
  // No start-up transient: the very first sample is already turbulent.
  EXPECT_GT(model.turbulence_W_mps().norm(), 0.0);
}

TEST(WindModel, HoldsBetweenUpdatesAtTheSampleRate) {
  // 100 Hz turbulence, 1 kHz physics: a new value on every 10th step, held in between.
  WindModel model(east_wind(100.0), kSeed);
  Vec3 last = model.step(kDt, kPos, kVel);
  for (int i = 1; i < kShortRun; ++i) {
    const Vec3 w = model.step(kDt, kPos, kVel);
    if (i % 10 == 0) {
      ASSERT_NE(w, last) << i;
    } else {
      ASSERT_EQ(w, last) << i;
    }
    last = w;
  }
}

TEST(WindModel, ManySmallStepsEqualOneStepPerUpdate) {
  const WindParams wp = east_wind(100.0);
  WindModel fine(wp, kSeed), coarse(wp, kSeed);
  fine.step(kDt, kPos, kVel);
  coarse.step(0.01, kPos, kVel);
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < 10; ++i) fine.step(kDt, kPos, kVel);
    coarse.step(0.01, kPos, kVel);
    ASSERT_LT((fine.turbulence_W_mps() - coarse.turbulence_W_mps()).norm(), 1e-9) << k;
  }
}

TEST(WindModel, HoveringUsesTheAirspeedFloor) {
  // No mean wind: at rest, V = |v| = 0 is floored to min_airspeed_mps, so hovering gives the
  // same sequence as flying at exactly the floor speed, and as any speed below it.
  WindParams wp;
  wp.dryden = enabled_dryden();
  wp.dryden.min_airspeed_mps = 2.0;
  const Series hover = run(wp, kSeed, kDt, kShortRun, kPos, Vec3::Zero());
  const Series at_floor = run(wp, kSeed, kDt, kShortRun, kPos, Vec3(0.0, 0.0, 2.0));
  const Series slow = run(wp, kSeed, kDt, kShortRun, kPos, Vec3(0.5, 0.0, 0.0));
  const Series fast = run(wp, kSeed, kDt, kShortRun, kPos, Vec3(4.0, 0.0, 0.0));
  EXPECT_EQ(hover.n, at_floor.n);
  EXPECT_EQ(hover.d, at_floor.d);
  EXPECT_EQ(hover.n, slow.n);
  EXPECT_NE(hover.n, fast.n);
  // Air-relative speed: moving with the mean wind is hovering in the air mass.
  WindParams drift = wp;
  drift.mean_W_mps = Vec3(0.0, 0.0, 1.0);  // vertical mean wind keeps the u axis north
  const Series drifting = run(drift, kSeed, kDt, kShortRun, kPos, Vec3(0.0, 0.0, 1.0));
  EXPECT_EQ(hover.n, drifting.n);
  EXPECT_EQ(hover.e, drifting.e);
}

TEST(WindModel, TurbulenceAxesFollowTheMeanWindDirection) {
  // Same seed and the same V = 10 m/s: the (u, v, w) sequences are identical, only the axes
  // rotate. North wind: u north, v east. East wind: u east, v south.
  WindParams north = east_wind(100.0), east = east_wind(100.0), slant = east_wind(100.0);
  north.mean_W_mps = Vec3(kWindEast, 0.0, 0.0);
  slant.mean_W_mps = Vec3(6.0, 8.0, 0.0);  // |.| = 10, u along (0.6, 0.8)
  const Series sn = run(north, kSeed, kDt, kShortRun, kPos, Vec3::Zero());
  const Series se = run(east, kSeed, kDt, kShortRun, kPos, Vec3::Zero());
  const Series ss = run(slant, kSeed, kDt, kShortRun, kPos, Vec3::Zero());
  for (std::size_t i = 0; i < sn.n.size(); ++i) {
    const double u = sn.n[i], v = sn.e[i];
    ASSERT_EQ(se.e[i], u) << i;
    ASSERT_EQ(se.n[i], -v) << i;
    ASSERT_EQ(se.d[i], sn.d[i]) << i;
    ASSERT_NEAR(0.6 * ss.n[i] + 0.8 * ss.e[i], u, 1e-12) << i;
    ASSERT_NEAR(-0.8 * ss.n[i] + 0.6 * ss.e[i], v, 1e-12) << i;
  }
}

TEST(WindModel, WeakMeanWindKeepsTheAxesNorth) {
  WindParams calm;
  calm.dryden = enabled_dryden();
  WindParams weak = calm;
  weak.mean_W_mps = Vec3(0.05, 0.05, 0.0);  // |horizontal| < 0.1 m/s; V floored in both
  const Series a = run(calm, kSeed, kDt, kShortRun, kPos, Vec3::Zero());
  const Series b = run(weak, kSeed, kDt, kShortRun, kPos, Vec3::Zero());
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.e, b.e);
}

TEST(WindModel, HeightIsGroundAltitudeMinusDown) {
  WindParams on_origin = east_wind(100.0), raised = east_wind(100.0);
  raised.dryden.ground_altitude_m = 50.0;
  const Series a = run(on_origin, kSeed, kDt, kShortRun, Vec3(0.0, 0.0, -60.0), kVel);
  const Series b = run(raised, kSeed, kDt, kShortRun, Vec3(0.0, 0.0, -10.0), kVel);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.d, b.d);
  const Series c = run(on_origin, kSeed, kDt, kShortRun, Vec3(0.0, 0.0, -10.0), kVel);
  EXPECT_NE(a.d, c.d);
}

TEST(WindModel, TracksHeightChanges) {
  // The first step only draws the stationary states (scaled at the first height); after a
  // climb from 2 m to 100 m every update uses the 100 m scales, so from then on the output is
  // that of a model that was at 100 m all along.
  const WindParams wp = east_wind(100.0);
  WindModel climbed(wp, kSeed), always(wp, kSeed);
  climbed.step(kDt, Vec3(0, 0, -2.0), kVel);
  always.step(kDt, Vec3(0, 0, -100.0), kVel);
  EXPECT_NE(climbed.turbulence_W_mps(), always.turbulence_W_mps());
  for (int i = 1; i < kShortRun; ++i) {
    climbed.step(kDt, Vec3(0, 0, -100.0), kVel);
    always.step(kDt, Vec3(0, 0, -100.0), kVel);
    if (i >= 10) {
      ASSERT_EQ(climbed.turbulence_W_mps(), always.turbulence_W_mps()) << i;
    }
  }
}

TEST(WindModel, StepAllocatesNothing) {
  WindModel model(east_wind(100.0), kSeed);
  Vec3 sum = Vec3::Zero();
  const long before = g_allocations.load();
  for (int i = 0; i < 5000; ++i) {
    const Vec3 p(0.01 * i, 0.0, -2.0 - 0.001 * i);  // moving: scales get recomputed too
    sum += model.step(kDt, p, kVel);
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(sum.allFinite());
}

TEST(WindModel, NonFiniteInputsDoNotThrowOrPoisonTheModel) {
  WindModel model(east_wind(100.0), kSeed);
  const double nan = std::nan("");
  for (int i = 0; i < 50; ++i) {
    EXPECT_NO_THROW(model.step(kDt, Vec3(0.0, 0.0, nan), Vec3(nan, 0.0, 0.0)));
    EXPECT_TRUE(model.turbulence_W_mps().allFinite());
    EXPECT_NO_THROW(model.step(nan, kPos, kVel));
  }
}

// --- validation -----------------------------------------------------------------------------

void expect_rejected(const WindParams& wp, const std::string& message_start) {
  try {
    wp.validate();
    ADD_FAILURE() << "accepted; expected: " << message_start;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(message_start, 0), 0u) << e.what();
  }
}

// --- logarithmic mean-wind profile ----------------------------------------------------------

// MIL-F-8785C / MIL-HDBK-1797: u(h) = W20 ln(h / z0) / ln(20 ft / z0), z0 = 0.15 ft (Category C).
// By hand at h = 2 m: ln(2 / 0.04572) = 3.77834, ln(6.096 / 0.04572) = 4.89284, ratio 0.772219,
// so W20 = 15 m/s gives 11.583 m/s.
TEST(LogProfile, GivesW20AtTwentyFeetAndTheHandValueAtTwoMetres) {
  const double z0 = 0.15 * kFt;
  EXPECT_NEAR(log_profile_speed(15.0, 20.0 * kFt, z0), 15.0, 1e-12);
  EXPECT_NEAR(log_profile_speed(15.0, 2.0, z0), 11.583, 1e-3);
  EXPECT_NEAR(log_profile_speed(15.0, 2.0, 2.0 * kFt), 15.0 * std::log(2.0 / 0.6096) /
                                                            std::log(20.0 / 2.0), 1e-12);
  // Nothing at or below the roughness length (or at a NaN height); held above 1000 ft.
  EXPECT_EQ(log_profile_speed(15.0, z0, z0), 0.0);
  EXPECT_EQ(log_profile_speed(15.0, -3.0, z0), 0.0);
  EXPECT_EQ(log_profile_speed(15.0, std::nan(""), z0), 0.0);
  EXPECT_EQ(log_profile_speed(15.0, 2000.0, z0), log_profile_speed(15.0, 1000.0 * kFt, z0));
  // It grows with height below 1000 ft.
  double last = 0.0;
  for (double h = 0.1; h < 300.0; h *= 1.5) {
    const double u = log_profile_speed(15.0, h, z0);
    EXPECT_GT(u, last) << h;
    last = u;
  }
}

WindParams log_profile_wind(double direction_rad) {
  WindParams wp;
  wp.profile = MeanWindProfile::kLog;
  wp.log_profile.direction_rad = direction_rad;
  wp.dryden = enabled_dryden();
  return wp;
}

TEST(LogProfile, CalmAirGetsTheProfileMeanAlongItsDirectionAndFollowsHeight) {
  WindParams wp = log_profile_wind(kPi / 2.0);  // towards east
  wp.dryden.enabled = false;
  WindModel model(wp, kSeed);
  const Vec3 at2 = model.step(kDt, Vec3(0, 0, -2.0), Vec3::Zero());
  EXPECT_NEAR(at2.x(), 0.0, 1e-12);
  EXPECT_NEAR(at2.y(), 11.583, 1e-3);
  EXPECT_EQ(at2.z(), 0.0);
  const Vec3 at20ft = model.step(kDt, Vec3(0, 0, -20.0 * kFt), Vec3::Zero());
  EXPECT_NEAR(at20ft.y(), 15.0, 1e-12);
  EXPECT_EQ(model.mean_W_mps(), at20ft);
}

// The gusts of a vehicle hovering in the profile's mean wind are those of the same constant mean
// wind: the shaping filters run at the airspeed the mean wind gives (11.6 m/s), not at the
// 1 m/s floor of still air.
TEST(LogProfile, TurbulenceUsesTheMeanWindAirspeedAndAxes) {
  const Vec3 p(0, 0, -2.0);
  const Series profile = run(log_profile_wind(kPi / 2.0), kSeed, kDt, kShortRun, p, Vec3::Zero());
  WindParams constant;
  constant.mean_W_mps = Vec3(0.0, log_profile_speed(15.0, 2.0, 0.15 * kFt), 0.0);
  constant.dryden = enabled_dryden();
  const Series same = run(constant, kSeed, kDt, kShortRun, p, Vec3::Zero());
  WindParams still;
  still.dryden = enabled_dryden();
  const Series floor = run(still, kSeed, kDt, kShortRun, p, Vec3::Zero());
  double differs = 0.0;
  for (std::size_t i = 0; i < profile.n.size(); ++i) {
    ASSERT_NEAR(profile.n[i], same.n[i], 1e-9) << i;
    ASSERT_NEAR(profile.e[i], same.e[i], 1e-9) << i;
    ASSERT_NEAR(profile.d[i], same.d[i], 1e-9) << i;
    differs = std::max(differs, std::abs(profile.d[i] - floor.d[i]));
  }
  EXPECT_GT(differs, 0.01);  // still air at the floor gives other gusts
}

TEST(LogProfile, ValidationRefusesAConstantMeanBesideTheProfile) {
  WindParams wp = log_profile_wind(0.0);
  wp.mean_W_mps = Vec3(3.0, 0.0, 0.0);
  expect_rejected(wp, "mean_mps = 3: expected [0, 0, 0] with profile log");
  wp = log_profile_wind(0.0);
  wp.log_profile.roughness_length_m = 0.0;
  expect_rejected(wp, "log_profile.roughness_length_m = 0: expected");
}

TEST(WindParams, DefaultsAreValid) {
  EXPECT_NO_THROW(WindParams().validate());
  EXPECT_NO_THROW(enabled_dryden().validate());
}

TEST(WindParams, ValidateNamesTheOffendingField) {
  WindParams wp;
  wp.dryden.w20_mps = -1;
  expect_rejected(wp, "dryden.w20_mps = -1: expected a number in [0, 100] m/s");
  wp = WindParams();
  wp.dryden.w20_mps = 101;
  expect_rejected(wp, "dryden.w20_mps = 101: expected");
  wp = WindParams();
  wp.dryden.prob_exceedance = 0.05;
  expect_rejected(wp, "dryden.prob_exceedance = 0.05: expected one of");
  wp = WindParams();
  wp.dryden.scale_length_high_m = 0;
  expect_rejected(wp, "dryden.scale_length_high_m = 0: expected");
  wp = WindParams();
  wp.dryden.min_airspeed_mps = 0;
  expect_rejected(wp, "dryden.min_airspeed_mps = 0: expected");
  wp = WindParams();
  wp.dryden.sample_rate_hz = 2e6;
  expect_rejected(wp, "dryden.sample_rate_hz = 2000000: expected");
  wp = WindParams();
  wp.dryden.ground_altitude_m = std::nan("");
  expect_rejected(wp, "dryden.ground_altitude_m = nan: expected a number in [-10000, 100000] m");
  wp = WindParams();
  wp.mean_W_mps = Vec3(0.0, std::nan(""), 0.0);
  expect_rejected(
      wp, "mean_mps[1] = nan: expected a list of 3 numbers [a, b, c], each in [-100, 100] m/s");
  wp = WindParams();
  wp.mean_W_mps = Vec3(80.0, 80.0, 0.0);
  expect_rejected(wp, "mean_mps = ");
}

TEST(WindParams, ConstructorRejectsInvalidParams) {
  WindParams wp;
  wp.dryden.min_airspeed_mps = -1;
  EXPECT_THROW((void)WindModel(wp, kSeed), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::environment
