// Mean wind plus Dryden turbulence (MIL-F-8785C, Simulink Dryden block conventions), with the
// shaping filters discretised exactly (docs/environment.md).
#include "rotorftc/environment/wind.hpp"
#include "rotorftc/math/require.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rotorftc::environment {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;
constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kOutZ1 = 1.22474487139158904910;  // sqrt(3/2): weight of z1 in v and w
constexpr double kOutZ2 = (1.0 - kSqrt3) / 2.0;    // weight of z2 in v and w

constexpr double kMinHeightFt = 10.0;     // MIL-F-8785C low-altitude model clamps h at 10 ft
constexpr double kLowTopFt = 1000.0;      // low-altitude model up to here
constexpr double kHighBottomFt = 2000.0;  // high-altitude model from here
constexpr double kRescaleHeightM = 0.01;  // recompute the scales when height moves > 1 cm
constexpr double kMaxStepRatio = 50.0;    // h = dt V / L beyond this: e^-h is below 2e-22
constexpr double kSeriesBelow = 1.0;      // x = 2h below which Q uses its Taylor series
constexpr int kSeriesTerms = 20;          // 1/20! < 1e-18: full double precision for x < 1
constexpr double kMinMeanForAxes = 0.1;   // m/s of horizontal mean wind to define the u axis

// MIL-F-8785C Fig. 7 (as tabulated by Simulink's Dryden block and JSBSim's FGWinds): high-altitude
// turbulence intensity sigma (ft/s) against altitude (ft), one row per probability of exceedance.
constexpr int kTableCols = 12;
constexpr double kTableAltFt[kTableCols] = {500,   1750,  3750,  7500,  15000, 25000,
                                            35000, 45000, 55000, 65000, 75000, 80000};
struct ExceedanceRow {
  double prob;
  double sigma_fps[kTableCols];
};
constexpr ExceedanceRow kTable[] = {
    {2e-1, {3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
    {1e-1, {4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
    {1e-2, {6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0}},
    {1e-3, {8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0}},
    {1e-4, {11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1}},
    {1e-5, {15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1}},
    {1e-6, {18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2}},
};
constexpr int kDefaultRow = 2;  // 1e-2, the Simulink default

// Taylor coefficients (-1)^j / (j! (j + shift)) of P2(x)/x^2 (shift 2) and 2 P3(x)/x^3 (shift 3).
struct SeriesCoeffs {
  double c[kSeriesTerms];
};
constexpr SeriesCoeffs series_coeffs(int shift) {
  SeriesCoeffs s{};
  double factorial = 1.0, sign = 1.0;
  for (int j = 0; j < kSeriesTerms; ++j) {
    s.c[j] = sign / (factorial * (j + shift));
    factorial *= j + 1;
    sign = -sign;
  }
  return s;
}
constexpr SeriesCoeffs kP2Series = series_coeffs(2);
constexpr SeriesCoeffs kP3Series = series_coeffs(3);

double horner(const SeriesCoeffs& s, double x) {
  double sum = s.c[kSeriesTerms - 1];
  for (int j = kSeriesTerms - 2; j >= 0; --j) sum = sum * x + s.c[j];
  return sum;
}

const ExceedanceRow* find_row(double prob) {
  for (const ExceedanceRow& row : kTable)
    if (std::abs(prob - row.prob) <= 1e-9 * row.prob) return &row;
  return nullptr;
}

// Linear interpolation in altitude, held constant outside the table.
double high_altitude_sigma_fps(const ExceedanceRow& row, double h_ft) {
  if (h_ft <= kTableAltFt[0]) return row.sigma_fps[0];
  for (int i = 1; i < kTableCols; ++i) {
    if (h_ft <= kTableAltFt[i]) {
      const double t = (h_ft - kTableAltFt[i - 1]) / (kTableAltFt[i] - kTableAltFt[i - 1]);
      return row.sigma_fps[i - 1] + t * (row.sigma_fps[i] - row.sigma_fps[i - 1]);
    }
  }
  return row.sigma_fps[kTableCols - 1];
}

}  // namespace

void DrydenParams::validate() const {
  param::check_fields(*this);
  require(find_row(prob_exceedance) != nullptr, "prob_exceedance", prob_exceedance,
          "one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6 (MIL-F-8785C Fig. 7 rows)");
}

double log_profile_speed(double w20_mps, double height_m, double roughness_length_m) {
  const double h = std::min(height_m, kLowTopFt * kFtToM);
  if (!(h > roughness_length_m)) return 0.0;  // also NaN heights
  return w20_mps * std::log(h / roughness_length_m) / std::log(20.0 * kFtToM / roughness_length_m);
}

void WindParams::validate() const {
  param::check_fields(*this);
  const double speed = mean_W_mps.norm();
  require(speed <= 100, "mean_mps", speed, "a wind speed |mean| <= 100 m/s");
  require(profile == MeanWindProfile::kConstant || speed == 0.0, "mean_mps", speed,
          "[0, 0, 0] with profile log (the profile gives the mean wind)");
  param::with_prefix("dryden.", [&] { dryden.validate(); });
}

DrydenScales dryden_scales(const DrydenParams& p, double height_m) {
  double h_ft = height_m / kFtToM;
  if (!(h_ft >= kMinHeightFt)) h_ft = kMinHeightFt;  // also maps NaN to the clamp

  const double sigma_w_low = 0.1 * p.w20_mps;
  if (h_ft <= kLowTopFt) {
    // Low altitude (MIL-F-8785C): one pow, d^1.2 = d (d^0.2), d^0.4 = (d^0.2)^2.
    const double d = 0.177 + 0.000823 * h_ft;
    const double d02 = std::pow(d, 0.2);
    const double L_u_ft = h_ft / (d * d02);
    const double sigma_u = sigma_w_low / (d02 * d02);
    return {sigma_u, sigma_u, sigma_w_low, L_u_ft * kFtToM, L_u_ft * kFtToM, h_ft * kFtToM};
  }

  const ExceedanceRow* row = find_row(p.prob_exceedance);
  if (row == nullptr) row = &kTable[kDefaultRow];
  if (h_ft >= kHighBottomFt) {
    const double sigma = high_altitude_sigma_fps(*row, h_ft) * kFtToM;
    const double L = p.scale_length_high_m;
    return {sigma, sigma, sigma, L, L, L};
  }

  // 1000..2000 ft: linear blend from the low-altitude values at 1000 ft (where d = 1, so
  // L = 1000 ft and sigma_u = sigma_v = sigma_w) to the high-altitude values at 2000 ft.
  const double t = (h_ft - kLowTopFt) / (kHighBottomFt - kLowTopFt);
  const double L_low = kLowTopFt * kFtToM;
  const double sigma_high = high_altitude_sigma_fps(*row, kHighBottomFt) * kFtToM;
  const double L = L_low + t * (p.scale_length_high_m - L_low);
  const double sigma = sigma_w_low + t * (sigma_high - sigma_w_low);
  return {sigma, sigma, sigma, L, L, L};
}

DrydenPairStep dryden_pair_step(double h) {
  // Normalised Qd = [[P1, P2/sqrt2], [P2/sqrt2, P3]](x = 2h), with P_k the regularised lower
  // incomplete gamma function: P1 = 1 - e^-x, P2 = 1 - e^-x (1 + x), P3 = 1 - e^-x (1 + x + x^2/2).
  const double x = 2.0 * h;
  const double decay = std::exp(-h);
  const double p1 = -std::expm1(-x);
  double p2, p3;
  if (x < kSeriesBelow) {
    // P2 = x^2 sum_j (-x)^j / (j! (j+2)),  P3 = x^3/2 sum_j (-x)^j / (j! (j+3)): no cancellation.
    p2 = x * x * horner(kP2Series, x);
    p3 = 0.5 * x * x * x * horner(kP3Series, x);
  } else {
    const double e2 = decay * decay;
    p2 = 1.0 - e2 * (1.0 + x);
    p3 = 1.0 - e2 * (1.0 + x + 0.5 * x * x);
  }
  return {decay, kSqrt2 * h * decay, p1, kInvSqrt2 * p2, p3};
}

WindModel::WindModel(const WindParams& params, std::uint64_t seed) : params_(params) {
  params_.validate();
  const Vec3& m = params_.mean_W_mps;
  const double horizontal = std::hypot(m.x(), m.y());
  if (params_.profile == MeanWindProfile::kLog) {
    const double a = params_.log_profile.direction_rad;
    e_u_W_ = Vec3(std::cos(a), std::sin(a), 0.0);
  } else if (horizontal > kMinMeanForAxes) {
    e_u_W_ = Vec3(m.x() / horizontal, m.y() / horizontal, 0.0);
  }
  mean_W_ = params_.mean_W_mps;
  e_v_W_ = Vec3(-e_u_W_.y(), e_u_W_.x(), 0.0);
  update_threshold_s_ = (1.0 / params_.dryden.sample_rate_hz) * (1.0 - 1e-9);
  reset(seed);
}

void WindModel::reset(std::uint64_t seed) {
  rng_.reseed(seed);  // a stream seed: the caller derives it (Stream::kTurbulence)
  turbulence_W_.setZero();
  state_u_ = 0.0;
  state_v_[0] = state_v_[1] = 0.0;
  state_w_[0] = state_w_[1] = 0.0;
  time_since_update_s_ = 0.0;
  scales_valid_ = false;
  mean_valid_ = false;
  initialised_ = false;
}

void WindModel::refresh_mean(const Vec3& p_W_m) {
  const double height_m = params_.dryden.ground_altitude_m - p_W_m.z();
  if (mean_valid_ && std::abs(height_m - mean_height_m_) <= kRescaleHeightM) return;
  mean_W_ = log_profile_speed(params_.dryden.w20_mps, height_m,
                              params_.log_profile.roughness_length_m) *
            e_u_W_;
  mean_height_m_ = height_m;
  mean_valid_ = std::isfinite(height_m);
}

Vec3 WindModel::step(double dt_s, const Vec3& p_W_m, const Vec3& v_W_mps) {
  if (params_.profile == MeanWindProfile::kLog) refresh_mean(p_W_m);
  if (!params_.dryden.enabled) return mean_W_;
  if (dt_s > 0.0) time_since_update_s_ += dt_s;  // negative or NaN steps do not advance time
  if (!initialised_) {
    initialise(p_W_m);
  } else if (time_since_update_s_ >= update_threshold_s_) {
    update(time_since_update_s_, p_W_m, v_W_mps);
  }
  return mean_W_ + turbulence_W_;
}

void WindModel::refresh_scales(double height_m) {
  scales_ = dryden_scales(params_.dryden, height_m);
  scales_height_m_ = height_m;
  scales_valid_ = std::isfinite(height_m);
  inv_L_u_ = 1.0 / scales_.L_u_m;
  inv_L_v_ = 1.0 / scales_.L_v_m;
  inv_L_w_ = 1.0 / scales_.L_w_m;
}

void WindModel::initialise(const Vec3& p_W_m) {
  // Draw the normalised states from their stationary distribution: no start-up transient.
  refresh_scales(params_.dryden.ground_altitude_m - p_W_m.z());
  state_u_ = rng_.normal();
  for (double* z : {state_v_, state_w_}) {
    const double n1 = rng_.normal();
    const double n2 = rng_.normal();
    z[0] = n1;
    z[1] = kInvSqrt2 * (n1 + n2);  // unit variance, correlation 1/sqrt(2) with z[0]
  }
  time_since_update_s_ = 0.0;
  initialised_ = true;
  compose_output();
}

void WindModel::update(double step_s, const Vec3& p_W_m, const Vec3& v_W_mps) {
  const double height_m = params_.dryden.ground_altitude_m - p_W_m.z();
  if (!scales_valid_ || !(std::abs(height_m - scales_height_m_) <= kRescaleHeightM))
    refresh_scales(height_m);

  // Air-relative speed w.r.t. the mean wind, floored (as V -> 0 the gusts freeze).
  double airspeed = (v_W_mps - mean_W_).norm();
  if (!(airspeed >= params_.dryden.min_airspeed_mps)) airspeed = params_.dryden.min_airspeed_mps;
  const double distance_m = step_s * airspeed;

  // u: z+ = a z + sqrt(1 - a^2) n, a = e^-h, h = dt V / L_u.
  const double h_u = std::min(distance_m * inv_L_u_, kMaxStepRatio);
  state_u_ = std::exp(-h_u) * state_u_ + std::sqrt(-std::expm1(-2.0 * h_u)) * rng_.normal();
  advance_pair(state_v_, std::min(distance_m * inv_L_v_, kMaxStepRatio));
  advance_pair(state_w_, std::min(distance_m * inv_L_w_, kMaxStepRatio));

  time_since_update_s_ = 0.0;
  compose_output();
}

void WindModel::advance_pair(double* z, double h) {
  const DrydenPairStep s = dryden_pair_step(h);
  // 2x2 Cholesky of the normalised process-noise covariance.
  const double l11 = std::sqrt(s.q11);
  const double l21 = l11 > 0.0 ? s.q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, s.q22 - l21 * l21));
  const double n1 = rng_.normal();
  const double n2 = rng_.normal();
  const double z1 = s.decay * z[0] + l11 * n1;
  const double z2 = s.coupling * z[0] + s.decay * z[1] + l21 * n1 + l22 * n2;
  z[0] = z1;
  z[1] = z2;
}

void WindModel::compose_output() {
  const double u = scales_.sigma_u_mps * state_u_;
  const double v = scales_.sigma_v_mps * (kOutZ1 * state_v_[0] + kOutZ2 * state_v_[1]);
  const double w = scales_.sigma_w_mps * (kOutZ1 * state_w_[0] + kOutZ2 * state_w_[1]);
  turbulence_W_ = u * e_u_W_ + v * e_v_W_;
  turbulence_W_.z() = w;
}

}  // namespace rotorftc::environment
