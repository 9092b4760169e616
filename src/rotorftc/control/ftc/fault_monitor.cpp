#include "rotorftc/control/ftc/fault_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control::ftc {

void FaultMonitorParams::validate(double dt_s) const {
  param::check_fields(*this);
  param::with_prefix("filter.", [&] { filter.validate(dt_s); });
  detail::require(estimation_time_constant_s >= dt_s, "estimation_time_constant_s",
                  estimation_time_constant_s, "a time constant of at least one control step");
}

FaultMonitor::FaultMonitor(const model::Airframe& airframe, const FaultMonitorParams& params,
                           double dt_s)
    : a_(airframe),
      params_((params.validate(dt_s), params)),
      dt_s_(dt_s),
      gyro_(params.filter, dt_s),
      accel_(params.filter, dt_s),
      dist_(params.filter, dt_s) {
  ad_ = gyro_.Ad();
  bd_ = gyro_.Bd();
  inv_I_ = a_.body().inertia_kgm2.cwiseInverse();
  sqrt_wT_ = std::sqrt(params_.thrust_weight);
  gain_ = dt_s / params_.estimation_time_constant_s;
  reset(Vec3::Zero(), RotorVector::Zero(a_.n_rotors()), -a_.body().gravity_mps2);
}

void FaultMonitor::reset(const Vec3& gyro, const RotorVector& rpm, double az) {
  const int n = a_.n_rotors();
  RotorVector r = rpm;
  if (r.size() != n) r = RotorVector::Zero(n);
  gyro_.reset(gyro);
  accel_.reset(Vec3(0.0, 0.0, az));
  dist_.reset(nonrotor_moment(gyro, r));
  w2_y_ = r.cwiseProduct(r);
  w2_yd_ = RotorVector::Zero(n);
  e_hat_ = RotorVector::Ones(n);
  clear_s_ = RotorVector::Zero(n);
  streak_rotor_ = -1;
  streak_ = 0;
  k_M_ = Vec3::Ones();
  x_lp_.setZero();
  y_lp_.setZero();
  sxx_.setZero();
  sxy_.setZero();
  adapt_frozen_until_s_ = -1.0;
  adapt_started_ = false;
  k_T_ = 1.0;
  sxx_T_ = 0.0;
  sxy_T_ = 0.0;
  status_ = FaultMonitorStatus{};
}

bool FaultMonitor::is_isolated(int i) const {
  for (int k = 0; k < status_.n_isolated; ++k)
    if (status_.isolated[k] == i) return true;
  return false;
}

void FaultMonitor::isolate(int i) {
  status_.isolated[status_.n_isolated++] = i;
  status_.ever_isolated |= 1u << i;
}

void FaultMonitor::declare(double t_s, int i, double e) {
  if (i < 0 || i >= a_.n_rotors() || is_isolated(i) || status_.n_isolated >= kMaxRotors) return;
  isolate(i);
  if (status_.first_detection_s < 0) status_.first_detection_s = t_s;
  e_hat_[i] = std::clamp(e, 0.0, 1.0);
}

Vec3 FaultMonitor::nonrotor_moment(const Vec3& w, const RotorVector& rpm) const {
  // The rotational dynamics with no applied moment: the one function the plant flies with.
  const model::RigidBody& b = a_.body();
  return model::moment_balance(b.inertia_kgm2, b.drag_rotational_Nms2, w, Vec3::Zero(),
                               a_.rotor_momentum(rpm));
}

namespace {

// Two-rotor least squares: min |r - de_j h_j - de_k h_k|^2 through the normal equations
// [g11 g12; g12 g22] [de_j; de_k] = [b1; b2]. de = num / det (kept apart so that callers scale
// the numerator first, as they always have).
struct PairFit {
  double g11, g22, b1, b2, det, num1, num2;
  bool well_posed(double tol) const { return det > tol * g11 * g22; }
};
PairFit fit_pair(const Eigen::Vector4d& hj, const Eigen::Vector4d& hk, const Eigen::Vector4d& r) {
  PairFit f;
  f.g11 = hj.squaredNorm();
  f.g22 = hk.squaredNorm();
  const double g12 = hj.dot(hk);
  f.b1 = hj.dot(r);
  f.b2 = hk.dot(r);
  f.det = f.g11 * f.g22 - g12 * g12;
  f.num1 = f.g22 * f.b1 - g12 * f.b2;
  f.num2 = f.g11 * f.b2 - g12 * f.b1;
  return f;
}

}  // namespace

void FaultMonitor::filter_signals(const Vec3& gyro, const Vec3& accel, const RotorVector& rpm) {
  // C(s) on every signal (state is [y, ydot]; the new input held over the step).
  dist_.update(nonrotor_moment(gyro, rpm));
  gyro_.update(gyro);
  accel_.update(accel);
  for (int i = 0; i < a_.n_rotors(); ++i) {
    const double u = rpm[i] * rpm[i];
    const double y = ad_(0, 0) * w2_y_[i] + ad_(0, 1) * w2_yd_[i] + bd_[0] * u;
    w2_yd_[i] = ad_(1, 0) * w2_y_[i] + ad_(1, 1) * w2_yd_[i] + bd_[1] * u;
    w2_y_[i] = y;
  }
}

Wrench FaultMonitor::rotor_prediction() const {
  Wrench pred = Wrench::Zero();
  for (int i = 0; i < a_.n_rotors(); ++i) pred += a_.B().col(i) * (e_hat_[i] * w2_y_[i]);
  return pred;
}

Eigen::Vector4d FaultMonitor::residual(const Wrench& pred) {
  const double mass = a_.body().mass_kg;
  Eigen::Vector4d r;
  // (k_T is 1 without adapt_thrust; the product is then exact.)
  r[0] = sqrt_wT_ * (-accel_.y().z() - k_T_ * pred[0] / mass);
  // Without adaptation the moment row keeps its form (I^-1 (d + B w) summed first), to the bit.
  if (params_.adapt_moment)
    r.tail<3>() = gyro_.ydot() - inv_I_.cwiseProduct(dist_.y()) -
                  k_M_.cwiseProduct(inv_I_.cwiseProduct(pred.tail<3>()));
  else
    r.tail<3>() = gyro_.ydot() - inv_I_.cwiseProduct(dist_.y() + pred.tail<3>());
  status_.wdot_f_radps2 = gyro_.ydot();
  status_.residual_moment_radps2 = r.tail<3>();
  status_.residual_thrust_mps2 = sqrt_wT_ > 0 ? r[0] / sqrt_wT_ : 0.0;
  status_.residual_norm = std::sqrt(r.squaredNorm());
  // What the declared uncertainty could leave in r (per axis, then the norm):
  //  - thrust: the rotors' modelled specific force times the mass and b errors (every rotor
  //    pushes the same way, so independent b errors add up like a common one);
  //  - moments, a common b error and the inertia error: the net modelled angular acceleration
  //    of the rotors times both, the rest (Euler, gyroscopic, drag) times the inertia error;
  //  - moments, independent b errors: each rotor's own modelled share, summed as magnitudes:
  //    they do not cancel in hover, where the net modelled moment is zero;
  //  - moments, centre of mass: an offset c of the thrust T gives c x (0, 0, -T), at most
  //    com_offset_m T about x and about y;
  //  - rotor speeds, a motor bandwidth error (speeds from the controller's own motor model): the
  //    model lags by 1 / omega0_model, the motor by 1 / omega0, so a square changing at
  //    d(Omega^2)/dt is off by about u_bw |d(Omega^2)/dt| / omega0_model; each rotor's share of
  //    thrust and moments as a magnitude.
  const ModelUncertainty& u = params_.uncertainty;
  if (u.mass > 0 || u.inertia > 0 || u.thrust_coefficient > 0 || u.rotor_thrust_coefficient > 0 ||
      u.com_offset_m > 0 || u.motor_bandwidth > 0) {
    const double bT = sqrt_wT_ * (u.mass + u.thrust_coefficient + u.rotor_thrust_coefficient) *
                      std::abs(pred[0] / mass);
    Vec3 bM = (u.inertia + u.thrust_coefficient) *
                  inv_I_.cwiseProduct(pred.tail<3>()).cwiseProduct(k_M_).cwiseAbs() +
              u.inertia * inv_I_.cwiseProduct(dist_.y()).cwiseAbs();
    if (u.rotor_thrust_coefficient > 0)
      bM += u.rotor_thrust_coefficient * moment_share(e_hat_.cwiseProduct(w2_y_));
    double bT_motor = 0.0;
    if (u.motor_bandwidth > 0) {
      RotorVector dw2(a_.n_rotors());
      for (int i = 0; i < a_.n_rotors(); ++i) {
        dw2[i] =
            u.motor_bandwidth * std::abs(w2_yd_[i]) / a_.motor_bandwidth_radps()[i] * e_hat_[i];
        bT_motor += std::abs(a_.B()(0, i) * dw2[i]);
      }
      bM += moment_share(dw2);
    }
    const double thrust = std::abs(pred[0]);
    bM.x() += u.com_offset_m * thrust * inv_I_.x();
    bM.y() += u.com_offset_m * thrust * inv_I_.y();
    const double bMn = bM.norm();  // (as norm, then squared: the form before the new terms)
    const double bTt = u.motor_bandwidth > 0 ? bT + sqrt_wT_ * bT_motor / mass : bT;
    status_.residual_bound = std::sqrt(bTt * bTt + bMn * bMn);
    bound_rows_ << bTt, bM;
  } else {
    status_.residual_bound = 0.0;
  }
  return r;
}

Vec3 FaultMonitor::moment_share(const RotorVector& w2) const {
  Vec3 share = Vec3::Zero();
  for (int i = 0; i < a_.n_rotors(); ++i) share += (a_.B().col(i).tail<3>() * w2[i]).cwiseAbs();
  return inv_I_.cwiseProduct(share).cwiseProduct(k_M_);
}

void FaultMonitor::signatures(Signatures* sig) const {
  const double mass = a_.body().mass_kg;
  const double w2min_frac = params_.min_speed_fraction * params_.min_speed_fraction;
  for (int j = 0; j < a_.n_rotors(); ++j) {
    const double w2max = a_.speed_max_rpm()[j] * a_.speed_max_rpm()[j];
    bool ok = w2_y_[j] >= w2min_frac * w2max;  // a slow rotor tells nothing
    Eigen::Vector4d& h = sig->h[j];
    h[0] = sqrt_wT_ * k_T_ * a_.B()(0, j) * w2_y_[j] / mass;
    h.tail<3>() = inv_I_.cwiseProduct(a_.B().col(j).tail<3>()) * w2_y_[j];
    if (params_.adapt_moment) h.tail<3>() = h.tail<3>().cwiseProduct(k_M_);
    sig->ok[j] = ok && h.squaredNorm() > 0.0;
  }
}

void FaultMonitor::estimate_isolated(const Signatures& sig, const Eigen::Vector4d& r) {
  // Joint least squares on the observable isolated rotors (1 or 2).
  int I[2], ni = 0;
  for (int k = 0; k < status_.n_isolated && ni < 2; ++k)
    if (sig.ok[status_.isolated[k]]) I[ni++] = status_.isolated[k];
  if (ni == 1) {
    const Eigen::Vector4d& h = sig.h[I[0]];
    const double de = h.dot(r) / h.squaredNorm();
    e_hat_[I[0]] = std::clamp(e_hat_[I[0]] + gain_ * de, 0.0, 1.0);
  } else if (ni == 2) {
    const PairFit f = fit_pair(sig.h[I[0]], sig.h[I[1]], r);
    if (f.well_posed(1e-9)) {
      e_hat_[I[0]] = std::clamp(e_hat_[I[0]] + gain_ * f.num1 / f.det, 0.0, 1.0);
      e_hat_[I[1]] = std::clamp(e_hat_[I[1]] + gain_ * f.num2 / f.det, 0.0, 1.0);
    }
  }
}

// Revision: an observable isolated rotor whose estimate has stayed at or above
// clear_effectiveness for clear_time_s is cleared (one per step). Its estimate goes back to 1,
// since the estimate of a rotor that is not isolated is not fitted.
void FaultMonitor::revise(const Signatures& sig) {
  status_.cleared = -1;
  if (!(params_.clear_effectiveness > 0.0)) return;
  for (int k = 0; k < status_.n_isolated; ++k) {
    const int i = status_.isolated[k];
    clear_s_[i] = sig.ok[i] && e_hat_[i] >= params_.clear_effectiveness ? clear_s_[i] + dt_s_ : 0.0;
    if (status_.cleared < 0 && clear_s_[i] >= params_.clear_time_s - 1e-9) status_.cleared = i;
  }
  if (status_.cleared < 0) return;
  const int i = status_.cleared;
  int m = 0;
  for (int k = 0; k < status_.n_isolated; ++k)
    if (status_.isolated[k] != i) status_.isolated[m++] = status_.isolated[k];
  status_.n_isolated = m;
  e_hat_[i] = 1.0;
  clear_s_[i] = 0.0;
}

FaultMonitor::Hypothesis FaultMonitor::best_single(const Signatures& sig,
                                                   const Eigen::Vector4d& r) const {
  const double rr = r.squaredNorm();
  Hypothesis best;
  for (int j = 0; j < a_.n_rotors(); ++j) {
    if (!sig.ok[j] || is_isolated(j)) continue;
    const double hh = sig.h[j].squaredNorm();
    const double hr = sig.h[j].dot(r);
    const double de = hr / hh;
    const double chi = rr > 0.0 ? hr * hr / (hh * rr) : 0.0;
    if (de < 0.0 && chi > best.explained) {
      best.a = j;
      best.explained = chi;
      best.de_a = de;
    }
  }
  return best;
}

// Each row of the model-error part of r is within its bound b, so its component along h_j is at
// most sum_rows |h_j| b (Hoelder), an apparent loss of that over |h_j|^2; the floor (noise, what
// is not modelled) adds floor / |h_j|. A loss beyond both is evidence the declared uncertainty
// cannot explain, whatever the other rows hold: the test of fdi.hypothesis_bound.
double FaultMonitor::hypothesis_threshold(const Signatures& sig, int j) const {
  const Eigen::Vector4d& h = sig.h[j];
  const double hh = h.squaredNorm();
  return (h.cwiseAbs().dot(bound_rows_) + params_.residual_floor_radps2 * std::sqrt(hh)) / hh;
}

FaultMonitor::Hypothesis FaultMonitor::best_pair(const Signatures& sig,
                                                 const Eigen::Vector4d& r) const {
  // Pairs (two rotors at once, e.g. two opposing ones): 2-parameter least squares.
  const double rr = r.squaredNorm();
  const double thr = params_.detection_threshold;
  Hypothesis best;
  for (int j = 0; j < a_.n_rotors(); ++j) {
    if (!sig.ok[j] || is_isolated(j)) continue;
    for (int k = j + 1; k < a_.n_rotors(); ++k) {
      if (!sig.ok[k] || is_isolated(k)) continue;
      const PairFit f = fit_pair(sig.h[j], sig.h[k], r);
      if (!f.well_posed(1e-6)) continue;
      const double d1 = f.num1 / f.det, d2 = f.num2 / f.det;
      const double chi = rr > 0.0 ? (d1 * f.b1 + d2 * f.b2) / rr : 0.0;
      if (d1 <= -thr && d2 <= -thr && chi >= params_.explained_min && chi > best.explained)
        best = Hypothesis{j, k, d1, d2, chi};
    }
  }
  return best;
}

void FaultMonitor::confirm(double t_s, const Hypothesis& raise) {
  const int key =
      raise.a < 0 ? -1 : raise.a * kMaxRotors + (raise.b < 0 ? kMaxRotors - 1 : raise.b);
  if (raise.a >= 0) {
    streak_ = (key == streak_rotor_) ? streak_ + 1 : 1;
    streak_rotor_ = key;
  } else {
    streak_ = 0;
    streak_rotor_ = -1;
  }
  if (streak_ < params_.persistence) return;
  isolate(raise.a);
  status_.new_fault = raise.a;
  e_hat_[raise.a] = std::clamp(e_hat_[raise.a] + raise.de_a, 0.0, 1.0);
  if (raise.b >= 0) {
    isolate(raise.b);
    status_.new_fault2 = raise.b;
    e_hat_[raise.b] = std::clamp(e_hat_[raise.b] + raise.de_b, 0.0, 1.0);
  }
  if (status_.first_detection_s < 0) status_.first_detection_s = t_s;
  adapt_frozen_until_s_ = t_s + params_.adapt_hold_s;
  streak_ = 0;
  streak_rotor_ = -1;
}

// y = wdot_f - I^-1 d_f = k x with x = I^-1 B_M diag(e_hat) w_f, per axis: both high-passed
// (first order, adapt_highpass_s) so that a bias of the non-rotor model does not enter k; then
// k = S_xy / S_xx over exponentially weighted sums, where S_xx shows excitation. The sums are
// frozen for adapt_hold_s after a residual the detector could act on (above the floor plus the
// declared uncertainty's bound), while a detection builds up and after an isolation: a fault's
// own residual is not a model error, and a loss must not be absorbed into the scale before it is
// detected. After that, the scale and an isolated rotor's estimate are fitted side by side.
void FaultMonitor::adapt_moment_scale(double t_s, const Wrench& pred) {
  const Vec3 x = inv_I_.cwiseProduct(pred.tail<3>());
  const Vec3 y = gyro_.ydot() - inv_I_.cwiseProduct(dist_.y());
  if (!adapt_started_) {
    x_lp_ = x;
    y_lp_ = y;
    adapt_started_ = true;
  }
  const double ah = std::min(1.0, dt_s_ / params_.adapt_highpass_s);
  x_lp_ += ah * (x - x_lp_);
  y_lp_ += ah * (y - y_lp_);
  const Vec3 xh = x - x_lp_, yh = y - y_lp_;
  if (t_s < adapt_frozen_until_s_) return;
  const double a = std::min(1.0, dt_s_ / params_.adapt_time_constant_s);
  sxx_ += a * (xh.cwiseProduct(xh) - sxx_);
  sxy_ += a * (xh.cwiseProduct(yh) - sxy_);
  const double ex2 = params_.adapt_min_excitation_radps2 * params_.adapt_min_excitation_radps2;
  const double step = params_.adapt_rate_limit_1ps * dt_s_;
  for (int k = 0; k < 3; ++k) {
    if (sxx_[k] <= ex2) continue;
    double kk = std::clamp(sxy_[k] / sxx_[k], params_.adapt_min, params_.adapt_max);
    if (step > 0.0) kk = std::clamp(kk, k_M_[k] - step, k_M_[k] + step);
    k_M_[k] = kk;
  }
}

// A residual the detector could act on (above the floor and what the declared uncertainty
// explains) may be a fault, not model error to learn: a loss would otherwise be absorbed into the
// scales before it is detected.
void FaultMonitor::update_adapt_freeze(double t_s) {
  if (streak_ > 0 || residual_significant()) adapt_frozen_until_s_ = t_s + params_.adapt_hold_s;
}

// y = -a_z,f (measured specific force along the thrust, up) = k_T x with x = B_T diag(e_hat)
// w_f / m (modelled), by exponentially weighted least squares k_T = S_xy / S_xx. x is the
// rotors' own specific force, about g in flight, so it is excited whenever the rotors turn;
// below a quarter of g (rotors near idle) the scale is held.
void FaultMonitor::adapt_thrust_scale(double t_s, const Wrench& pred) {
  if (t_s < adapt_frozen_until_s_) return;
  const double x = pred[0] / a_.body().mass_kg;
  const double y = -accel_.y().z();
  const double a = std::min(1.0, dt_s_ / params_.adapt_thrust_time_constant_s);
  sxx_T_ += a * (x * x - sxx_T_);
  sxy_T_ += a * (x * y - sxy_T_);
  const double g = a_.body().gravity_mps2;
  if (sxx_T_ > 0.0625 * g * g)
    k_T_ = std::clamp(sxy_T_ / sxx_T_, params_.adapt_thrust_min, params_.adapt_thrust_max);
}

void FaultMonitor::update(double t_s, const Vec3& gyro, const Vec3& accel, const RotorVector& rpm) {
  status_.new_fault = -1;
  status_.new_fault2 = -1;
  filter_signals(gyro, accel, rpm);
  const Wrench pred = rotor_prediction();
  const Eigen::Vector4d r = residual(pred);
  if (params_.adapt_moment || params_.adapt_thrust) update_adapt_freeze(t_s);
  if (params_.adapt_moment) adapt_moment_scale(t_s, pred);
  if (params_.adapt_thrust) adapt_thrust_scale(t_s, pred);
  Signatures sig;
  signatures(&sig);
  estimate_isolated(sig, r);
  revise(sig);
  const Hypothesis single = best_single(sig, r);
  status_.candidate = single.a;
  status_.candidate_de = single.de_a;
  status_.candidate_explained = single.explained;
  status_.candidate2 = -1;
  const bool big = residual_significant();
  // The single-rotor test: |r| above the floor plus the whole bound, or (hypothesis_bound) the
  // candidate's fitted loss above what the bound and the floor can cause along its signature.
  const bool single_big =
      params_.hypothesis_bound && single.a >= 0
          ? status_.residual_norm >= params_.residual_floor_radps2 &&
                -single.de_a >= hypothesis_threshold(sig, single.a)
          : big;
  Hypothesis raise;
  if (single.a >= 0 && single.de_a <= -params_.detection_threshold &&
      single.explained >= params_.explained_min && single_big &&
      status_.n_isolated < params_.max_faults) {
    raise = single;
  } else if (params_.pair_hypotheses && big && single.explained < params_.explained_min &&
             status_.n_isolated + 2 <= params_.max_faults) {
    raise = best_pair(sig, r);
    if (raise.a >= 0) {
      status_.candidate = raise.a;
      status_.candidate2 = raise.b;
      status_.candidate_de = raise.de_a;
      status_.candidate_explained = raise.explained;
    }
  }
  confirm(t_s, raise);
}

}  // namespace rotorftc::control::ftc
