#include "rotorftc/control/ftc/fault_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control::ftc {

void FaultMonitorParams::validate(double dt_s) const {
  filter.validate(dt_s);
  detail::require(detection_threshold > 0 && detection_threshold < 1,
                  "ftc.fdi.detection_threshold", detection_threshold, "a loss in (0, 1)");
  detail::require(explained_min > 0 && explained_min <= 1, "ftc.fdi.explained_min",
                  explained_min, "a fraction in (0, 1]");
  detail::require(residual_floor_radps2 >= 0, "ftc.fdi.residual_floor_radps2",
                  residual_floor_radps2, "an acceleration >= 0");
  detail::require(persistence >= 1 && persistence <= 1000, "ftc.fdi.persistence", persistence,
                  "a sample count in [1, 1000]");
  detail::require(min_speed_fraction >= 0 && min_speed_fraction < 1, "ftc.fdi.min_speed_fraction",
                  min_speed_fraction, "a fraction in [0, 1)");
  detail::require(estimation_time_constant_s >= dt_s && estimation_time_constant_s < 100,
                  "ftc.fdi.estimation_time_constant_s", estimation_time_constant_s,
                  "a time constant of at least one step, below 100 s");
  detail::require(thrust_weight >= 0 && thrust_weight < 1e3, "ftc.fdi.thrust_weight",
                  thrust_weight, "a weight in [0, 1e3)");
  detail::require(lost_threshold >= 0 && lost_threshold < 0.5, "ftc.fdi.lost_threshold",
                  lost_threshold, "an effectiveness in [0, 0.5)");
  detail::require(max_faults >= 1 && max_faults <= kMaxRotors, "ftc.fdi.max_faults", max_faults,
                  "a count in [1, 8]");
}

FaultMonitor::FaultMonitor(const Airframe& airframe, const FaultMonitorParams& params, double dt_s)
    : a_((airframe.validate(), airframe)),
      params_((params.validate(dt_s), params)),
      dt_s_(dt_s),
      gyro_(params.filter, dt_s),
      accel_(params.filter, dt_s),
      dist_(params.filter, dt_s) {
  ad_ = gyro_.Ad();
  bd_ = gyro_.Bd();
  inv_I_ = a_.inertia_kgm2.cwiseInverse();
  sqrt_wT_ = std::sqrt(params_.thrust_weight);
  gain_ = dt_s / params_.estimation_time_constant_s;
  reset(Vec3::Zero(), RotorVector::Zero(a_.n_rotors), -a_.gravity_mps2);
}

void FaultMonitor::reset(const Vec3& gyro, const RotorVector& rpm, double az) {
  const int n = a_.n_rotors;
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
  if (i < 0 || i >= a_.n_rotors || is_isolated(i) || status_.n_isolated >= kMaxRotors) return;
  status_.isolated[status_.n_isolated++] = i;
  if (status_.first_detection_s < 0) status_.first_detection_s = t_s;
  e_hat_[i] = std::clamp(e, 0.0, 1.0);
}

Vec3 FaultMonitor::nonrotor_moment(const Vec3& w, const RotorVector& rpm) const {
  const Vec3& I = a_.inertia_kgm2;
  double omega_r = 0.0;
  for (int i = 0; i < a_.n_rotors; ++i) omega_r += a_.spin[i] * rpm[i];
  omega_r *= kRpmToRadps;
  const double JT = a_.rotor_inertia_kgm2;
  const Vec3 drag = a_.drag_rotational_Nms2.cwiseProduct(w.cwiseProduct(w.cwiseAbs()));
  return Vec3((I[1] - I[2]) * w[1] * w[2] + JT * w[1] * omega_r - drag[0],
              (I[2] - I[0]) * w[0] * w[2] - JT * w[0] * omega_r - drag[1],
              (I[0] - I[1]) * w[0] * w[1] - drag[2]);
}

void FaultMonitor::update(double t_s, const Vec3& gyro, const Vec3& accel, const RotorVector& rpm) {
  const int n = a_.n_rotors;
  status_.new_fault = -1;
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
  for (int i = 0; i < n; ++i) pred += a_.B.col(i) * (e_hat_[i] * w2_y_[i]);
  Eigen::Vector4d r;
  r[0] = sqrt_wT_ * (-accel_.y().z() - pred[0] / a_.mass_kg);
  r.tail<3>() = gyro_.ydot() - inv_I_.cwiseProduct(dist_.y() + pred.tail<3>());
  const double rr = r.squaredNorm();
  status_.wdot_f_radps2 = gyro_.ydot();
  status_.residual_moment_radps2 = r.tail<3>();
  status_.residual_thrust_mps2 = sqrt_wT_ > 0 ? r[0] / sqrt_wT_ : 0.0;
  status_.residual_norm = std::sqrt(rr);

  // Signatures of the single-rotor hypotheses.
  const double w2min_frac = params_.min_speed_fraction * params_.min_speed_fraction;
  int best = -1;
  double best_chi = 0.0, best_de = 0.0;
  for (int j = 0; j < n; ++j) {
    const double w2max = a_.speed_max_rpm[j] * a_.speed_max_rpm[j];
    if (w2_y_[j] < w2min_frac * w2max) continue;  // too slow to tell
    Eigen::Vector4d h;
    h[0] = sqrt_wT_ * a_.B(0, j) * w2_y_[j] / a_.mass_kg;
    h.tail<3>() = inv_I_.cwiseProduct(a_.B.col(j).tail<3>()) * w2_y_[j];
    const double hh = h.squaredNorm();
    if (!(hh > 0.0)) continue;
    const double hr = h.dot(r);
    const double de = hr / hh;
    if (is_isolated(j)) {  // estimation of an isolated rotor
      e_hat_[j] = std::clamp(e_hat_[j] + gain_ * de, 0.0, 1.0);
      continue;
    }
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
  const bool raise = best >= 0 && best_de <= -params_.detection_threshold &&
                     best_chi >= params_.explained_min &&
                     status_.residual_norm >= params_.residual_floor_radps2 &&
                     status_.n_isolated < params_.max_faults;
  if (raise) {
    streak_ = (best == streak_rotor_) ? streak_ + 1 : 1;
    streak_rotor_ = best;
  } else {
    streak_ = 0;
    streak_rotor_ = -1;
  }
  if (streak_ >= params_.persistence) {
    status_.isolated[status_.n_isolated++] = best;
    status_.new_fault = best;
    if (status_.first_detection_s < 0) status_.first_detection_s = t_s;
    e_hat_[best] = std::clamp(e_hat_[best] + best_de, 0.0, 1.0);
    streak_ = 0;
    streak_rotor_ = -1;
  }
}

}  // namespace rotorftc::control::ftc
