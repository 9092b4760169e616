#include "rotorftc/estimation/complementary.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/estimation/so3.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::estimation {

ComplementaryEstimator::ComplementaryEstimator(const ComplementaryParams& params,
                                               const sensors::ImuParams& imu,
                                               const sensors::MagParams& mag, double gravity_mps2)
    : p_(params), r_(imu.position_m), mag_(mag), g_(gravity_mps2) {}

void ComplementaryEstimator::reset(const EstimatorInput& in, StateEstimate* out) {
  q_ = in.truth.q_WB;  // aligned on the ground
  p_W_ = in.truth.p_W_m;
  v_W_ = in.truth.v_W_mps;
  bias_ = Vec3::Zero();
  omega_ = in.sensors.imu.gyro_B_radps;
  accel_ = in.sensors.imu.accel_B_mps2;
  t_s_ = in.sensors.accel_t_s;
  imu_seen_ = in.sensors.imu_count;
  fix_seen_ = in.sensors.fix_count;
  last_fix_t_s_ = t_s_;
  head_ = count_ = 0;
  write(out);
}

void ComplementaryEstimator::propagate(const sensors::SensorFrame& f, double dt) {
  omega_ = f.imu.gyro_B_radps - bias_;
  accel_ = specific_force_at_com(f.imu.accel_B_mps2, omega_, r_);
  Vec3 e = Vec3::Zero();  // the rotation (body) that would align the references
  const double fn = accel_.norm();
  if (omega_.norm() < p_.spin_rate_radps && fn > 1e-6) {
    // Specific force measured (up in the body when hovering) against the one gravity gives.
    const Vec3 up_est = q_.conjugate() * Vec3(0.0, 0.0, -1.0);
    e += p_.tilt_gain * (accel_ / fn).cross(up_est);
  }
  if (f.has_mag && mag_.field_W_uT.norm() > 0.0) {
    // Yaw only: the horizontal field in the world frame against the reference's.
    const Vec3 m_W = q_ * f.mag_B_uT;
    const Vec3 ref = mag_.field_W_uT;
    const double yaw_err = std::atan2(m_W.y(), m_W.x()) - std::atan2(ref.y(), ref.x());
    const Vec3 z_B = q_.conjugate() * Vec3(0.0, 0.0, 1.0);
    e -= p_.yaw_gain * math::wrap_pi(yaw_err) * z_B;
  }
  // The correction rotates the estimate towards the measurement; the bias integrates it.
  bias_ -= p_.bias_gain * e * dt;
  q_ = (q_ * quat_exp((omega_ + e) * dt)).normalized();
  const Vec3 a_W = q_ * accel_ + Vec3(0.0, 0.0, g_);
  p_W_ += v_W_ * dt + 0.5 * a_W * dt * dt;
  v_W_ += a_W * dt;
}

void ComplementaryEstimator::correct_position(const sensors::SensorFrame& f) {
  // The position estimate of the fix's own time (the newest at or before it).
  Vec3 then = p_W_;
  for (int k = count_ - 1; k >= 0; --k) {
    const auto u = static_cast<std::size_t>((head_ + k) % kHistory);
    if (hist_t_[u] <= f.fix_t_s + 1e-9) {
      then = hist_p_[u];
      break;
    }
  }
  const Vec3 r = f.fix_p_W_m - then;
  // Gains as rates over the interval since the last fix (capped: at most the whole residual).
  const double dt = std::clamp(f.fix_t_s - last_fix_t_s_, 0.0, 1.0);
  last_fix_t_s_ = f.fix_t_s;
  const Vec3 dp = std::min(1.0, p_.position_gain * dt) * r;
  p_W_ += dp;
  v_W_ += p_.velocity_gain * dt * r;
  for (int k = 0; k < count_; ++k) hist_p_[static_cast<std::size_t>((head_ + k) % kHistory)] += dp;
}

void ComplementaryEstimator::update(const EstimatorInput& in, StateEstimate* out) {
  const sensors::SensorFrame& f = in.sensors;
  if (f.imu_count != imu_seen_) {
    imu_seen_ = f.imu_count;
    const double dt = f.accel_t_s - t_s_;
    if (dt > 0.0) {
      propagate(f, dt);
      t_s_ = f.accel_t_s;
      if (count_ == kHistory) {
        head_ = (head_ + 1) % kHistory;
        --count_;
      }
      const auto u = static_cast<std::size_t>((head_ + count_++) % kHistory);
      hist_t_[u] = t_s_;
      hist_p_[u] = p_W_;
    }
  }
  if (f.fix_count != fix_seen_ && f.has_fix) {
    fix_seen_ = f.fix_count;
    correct_position(f);
  }
  write(out);
}

void ComplementaryEstimator::write(StateEstimate* out) const {
  out->t_s = t_s_;
  out->p_W_m = p_W_;
  out->v_W_mps = v_W_;
  out->q_WB = q_;
  out->euler_rad = math::euler_from_quat(q_);
  out->omega_B_radps = omega_;
  out->gyro_B_radps = omega_;
  out->accel_B_mps2 = accel_;
}

}  // namespace rotorftc::estimation
