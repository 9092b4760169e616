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
  streak_rotor_ = -1;
  streak_ = 0;
  status_ = FaultMonitorStatus{};
}

bool FaultMonitor::is_isolated(int i) const {
  for (int k = 0; k < status_.n_isolated; ++k)
    if (status_.isolated[k] == i) return true;
  return false;
}

void FaultMonitor::declare(double t_s, int i, double e) {
  if (i < 0 || i >= a_.n_rotors() || is_isolated(i) || status_.n_isolated >= kMaxRotors) return;
  status_.isolated[status_.n_isolated++] = i;
  if (status_.first_detection_s < 0) status_.first_detection_s = t_s;
  e_hat_[i] = std::clamp(e, 0.0, 1.0);
}

Vec3 FaultMonitor::nonrotor_moment(const Vec3& w, const RotorVector& rpm) const {
  // model::moment_balance(I, k, w, 0, h) for axial rotors, in the order this residual has
  // always used (the envelope's numbers; moment_balance adds the drag before the gyroscopic
  // term, a last-bit difference). Canted rotors: the general balance.
  const model::RigidBody& b = a_.body();
  if (!a_.axial())
    return model::moment_balance(b.inertia_kgm2, b.drag_rotational_Nms2, w, Vec3::Zero(),
                                 a_.rotor_momentum(rpm));
  const Vec3& I = b.inertia_kgm2;
  double omega_r = 0.0;
  for (int i = 0; i < a_.n_rotors(); ++i) omega_r += a_.spin()[i] * rpm[i];
  omega_r *= kRpmToRadps;
  const double JT = a_.rotor_inertia_kgm2();
  const Vec3 drag = b.drag_rotational_Nms2.cwiseProduct(w.cwiseProduct(w.cwiseAbs()));
  return Vec3((I[1] - I[2]) * w[1] * w[2] + JT * w[1] * omega_r - drag[0],
              (I[2] - I[0]) * w[0] * w[2] - JT * w[0] * omega_r - drag[1],
              (I[0] - I[1]) * w[0] * w[1] - drag[2]);
}

void FaultMonitor::update(double t_s, const Vec3& gyro, const Vec3& accel, const RotorVector& rpm) {
  const int n = a_.n_rotors();
  const double mass = a_.body().mass_kg;
  status_.new_fault = -1;
  status_.new_fault2 = -1;
  // C(s) on every signal (state is [y, ydot]; the new input held over the step).
  dist_.update(nonrotor_moment(gyro, rpm));
  gyro_.update(gyro);
  accel_.update(accel);
  for (int i = 0; i < n; ++i) {
    const double u = rpm[i] * rpm[i];
    const double y = ad_(0, 0) * w2_y_[i] + ad_(0, 1) * w2_yd_[i] + bd_[0] * u;
    w2_yd_[i] = ad_(1, 0) * w2_y_[i] + ad_(1, 1) * w2_yd_[i] + bd_[1] * u;
    w2_y_[i] = y;
  }
  // Residual in accelerations.
  Wrench pred = Wrench::Zero();
  for (int i = 0; i < n; ++i) pred += a_.B().col(i) * (e_hat_[i] * w2_y_[i]);
  Eigen::Vector4d r;
  r[0] = sqrt_wT_ * (-accel_.y().z() - pred[0] / mass);
  r.tail<3>() = gyro_.ydot() - inv_I_.cwiseProduct(dist_.y() + pred.tail<3>());
  const double rr = r.squaredNorm();
  status_.wdot_f_radps2 = gyro_.ydot();
  status_.residual_moment_radps2 = r.tail<3>();
  status_.residual_thrust_mps2 = sqrt_wT_ > 0 ? r[0] / sqrt_wT_ : 0.0;
  status_.residual_norm = std::sqrt(rr);

  // Signatures h_j of every observable rotor.
  const double w2min_frac = params_.min_speed_fraction * params_.min_speed_fraction;
  Eigen::Vector4d h[kMaxRotors];
  bool ok[kMaxRotors] = {};  // initialised: with -fPIC GCC 12 warns maybe-uninitialized
  for (int j = 0; j < n; ++j) {
    const double w2max = a_.speed_max_rpm()[j] * a_.speed_max_rpm()[j];
    ok[j] = w2_y_[j] >= w2min_frac * w2max;  // a slow rotor tells nothing
    h[j][0] = sqrt_wT_ * a_.B()(0, j) * w2_y_[j] / mass;
    h[j].tail<3>() = inv_I_.cwiseProduct(a_.B().col(j).tail<3>()) * w2_y_[j];
    ok[j] = ok[j] && h[j].squaredNorm() > 0.0;
  }
  // Estimation of the isolated rotors: joint least squares on the observable ones (1 or 2).
  {
    int I[2], ni = 0;
    for (int k = 0; k < status_.n_isolated && ni < 2; ++k)
      if (ok[status_.isolated[k]]) I[ni++] = status_.isolated[k];
    if (ni == 1) {
      const double de = h[I[0]].dot(r) / h[I[0]].squaredNorm();
      e_hat_[I[0]] = std::clamp(e_hat_[I[0]] + gain_ * de, 0.0, 1.0);
    } else if (ni == 2) {
      const double g11 = h[I[0]].squaredNorm(), g22 = h[I[1]].squaredNorm();
      const double g12 = h[I[0]].dot(h[I[1]]);
      const double b1 = h[I[0]].dot(r), b2 = h[I[1]].dot(r);
      const double det = g11 * g22 - g12 * g12;
      if (det > 1e-9 * g11 * g22) {
        e_hat_[I[0]] = std::clamp(e_hat_[I[0]] + gain_ * (g22 * b1 - g12 * b2) / det, 0.0, 1.0);
        e_hat_[I[1]] = std::clamp(e_hat_[I[1]] + gain_ * (g11 * b2 - g12 * b1) / det, 0.0, 1.0);
      }
    }
  }
  // Single-rotor hypotheses.
  int best = -1;
  double best_chi = 0.0, best_de = 0.0;
  for (int j = 0; j < n; ++j) {
    if (!ok[j] || is_isolated(j)) continue;
    const double hh = h[j].squaredNorm();
    const double hr = h[j].dot(r);
    const double de = hr / hh;
    const double chi = rr > 0.0 ? hr * hr / (hh * rr) : 0.0;
    if (de < 0.0 && chi > best_chi) {
      best = j;
      best_chi = chi;
      best_de = de;
    }
  }
  status_.candidate = best;
  status_.candidate_de = best_de;
  status_.candidate_explained = best_chi;
  status_.candidate2 = -1;
  const bool big = status_.residual_norm >= params_.residual_floor_radps2;
  int raise_a = -1, raise_b = -1;
  double de_a = 0.0, de_b = 0.0;
  if (best >= 0 && best_de <= -params_.detection_threshold && best_chi >= params_.explained_min &&
      big && status_.n_isolated < params_.max_faults) {
    raise_a = best;
    de_a = best_de;
  } else if (params_.pair_hypotheses && big && best_chi < params_.explained_min &&
             status_.n_isolated + 2 <= params_.max_faults) {
    // Pairs (two rotors at once, e.g. two opposing ones): 2-parameter least squares.
    double best_pair_chi = 0.0;
    for (int j = 0; j < n; ++j) {
      if (!ok[j] || is_isolated(j)) continue;
      for (int k = j + 1; k < n; ++k) {
        if (!ok[k] || is_isolated(k)) continue;
        const double g11 = h[j].squaredNorm(), g22 = h[k].squaredNorm(), g12 = h[j].dot(h[k]);
        const double det = g11 * g22 - g12 * g12;
        if (!(det > 1e-6 * g11 * g22)) continue;
        const double b1 = h[j].dot(r), b2 = h[k].dot(r);
        const double d1 = (g22 * b1 - g12 * b2) / det, d2 = (g11 * b2 - g12 * b1) / det;
        const double chi = rr > 0.0 ? (d1 * b1 + d2 * b2) / rr : 0.0;
        if (d1 <= -params_.detection_threshold && d2 <= -params_.detection_threshold &&
            chi >= params_.explained_min && chi > best_pair_chi) {
          best_pair_chi = chi;
          raise_a = j;
          raise_b = k;
          de_a = d1;
          de_b = d2;
        }
      }
    }
    if (raise_a >= 0) {
      status_.candidate = raise_a;
      status_.candidate2 = raise_b;
      status_.candidate_de = de_a;
      status_.candidate_explained = best_pair_chi;
    }
  }
  const int key =
      raise_a < 0 ? -1 : raise_a * kMaxRotors + (raise_b < 0 ? kMaxRotors - 1 : raise_b);
  if (raise_a >= 0) {
    streak_ = (key == streak_rotor_) ? streak_ + 1 : 1;
    streak_rotor_ = key;
  } else {
    streak_ = 0;
    streak_rotor_ = -1;
  }
  if (streak_ >= params_.persistence) {
    status_.isolated[status_.n_isolated++] = raise_a;
    status_.new_fault = raise_a;
    e_hat_[raise_a] = std::clamp(e_hat_[raise_a] + de_a, 0.0, 1.0);
    if (raise_b >= 0) {
      status_.isolated[status_.n_isolated++] = raise_b;
      status_.new_fault2 = raise_b;
      e_hat_[raise_b] = std::clamp(e_hat_[raise_b] + de_b, 0.0, 1.0);
    }
    if (status_.first_detection_s < 0) status_.first_detection_s = t_s;
    streak_ = 0;
    streak_rotor_ = -1;
  }
}

}  // namespace rotorftc::control::ftc
