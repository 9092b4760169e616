#include "rotorftc/estimation/ekf.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/estimation/so3.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::estimation {

void ErrorStateKf::predict(const Vec3& gyro, const Vec3& accel, double dt) {
  const Vec3 w = gyro - x_.gyro_bias_radps;
  const Vec3 f = specific_force_at_com(accel - x_.accel_bias_mps2, w, n_.imu_position_m);
  const Mat3 R = x_.q_WB.toRotationMatrix();
  const Vec3 a = R * f + Vec3(0.0, 0.0, n_.gravity_mps2);
  x_.p_W_m += x_.v_W_mps * dt + 0.5 * a * dt * dt;
  x_.v_W_mps += a * dt;
  x_.q_WB = (x_.q_WB * quat_exp(w * dt)).normalized();

  Mat15 F = Mat15::Identity();
  const Mat3 I = Mat3::Identity();
  const Mat3 Rf = R * skew(f);
  F.block<3, 3>(0, 3) = I * dt;
  F.block<3, 3>(0, 6) = -0.5 * Rf * dt * dt;
  F.block<3, 3>(0, 12) = -0.5 * R * dt * dt;
  F.block<3, 3>(3, 6) = -Rf * dt;
  F.block<3, 3>(3, 12) = -R * dt;
  F.block<3, 3>(6, 6) = quat_exp(w * dt).toRotationMatrix().transpose();
  F.block<3, 3>(6, 9) = -I * dt;
  Vec15 q = Vec15::Zero();
  q.segment<3>(3).setConstant(n_.accel_density * n_.accel_density * dt);
  q.segment<3>(6).setConstant(n_.gyro_density * n_.gyro_density * dt);
  q.segment<3>(9).setConstant(n_.gyro_walk * n_.gyro_walk * dt);
  q.segment<3>(12).setConstant(n_.accel_walk * n_.accel_walk * dt);
  P_ = F * P_ * F.transpose();
  P_.diagonal() += q;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

double ErrorStateKf::update3(const Vec3& residual, const Eigen::Matrix<double, 3, 15>& H,
                             const Vec3& r_var) {
  Mat3 S = H * P_ * H.transpose();
  S.diagonal() += r_var;
  const Mat3 S_inv = S.inverse();
  const Eigen::Matrix<double, 15, 3> K = P_ * H.transpose() * S_inv;
  const Vec15 dx = K * residual;
  const Mat15 IKH = Mat15::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * r_var.asDiagonal() * K.transpose();  // Joseph form
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  x_.p_W_m += dx.segment<3>(0);
  x_.v_W_mps += dx.segment<3>(3);
  x_.q_WB = (x_.q_WB * quat_exp(dx.segment<3>(6))).normalized();
  x_.gyro_bias_radps += dx.segment<3>(9);
  x_.accel_bias_mps2 += dx.segment<3>(12);
  return residual.dot(S_inv * residual);
}

double ErrorStateKf::update_position(const Vec3& z, const Vec3& sigma) {
  Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
  H.block<3, 3>(0, 0).setIdentity();
  return update3(z - x_.p_W_m, H, sigma.cwiseProduct(sigma));
}

double ErrorStateKf::update_velocity(const Vec3& z, double sigma) {
  Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
  H.block<3, 3>(0, 3).setIdentity();
  return update3(z - x_.v_W_mps, H, Vec3::Constant(sigma * sigma));
}

double ErrorStateKf::update_mag(const Vec3& z, const Vec3& field_W, double sigma) {
  const Vec3 h = x_.q_WB.conjugate() * field_W;
  Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
  H.block<3, 3>(0, 6) = skew(h);  // R^T m with R = R_est Exp(dtheta): h + h x dtheta
  return update3(z - h, H, Vec3::Constant(sigma * sigma));
}

Eigen::Matrix<double, 9, 1> ErrorStateKf::error9(const NominalState& est, const Vec3& p,
                                                 const Vec3& v, const Quat& q) {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = p - est.p_W_m;
  e.segment<3>(3) = v - est.v_W_mps;
  e.segment<3>(6) = quat_log(est.q_WB.conjugate() * q);
  return e;
}

EkfEstimator::EkfEstimator(const EkfParams& params, const sensors::ImuParams& imu,
                           const sensors::PositionFixParams& fix, const sensors::MagParams& mag,
                           double gravity_mps2)
    : p_(params),
      fix_(fix.resolved()),
      mag_(mag),
      kf_(ErrorStateKf::Noise{
          imu.gyro_noise_density_radps_rthz * params.process_noise_scale,
          imu.accel_noise_density_mps2_rthz * params.process_noise_scale,
          std::max(imu.gyro_bias_walk_radps2_rthz, params.min_gyro_bias_walk_radps2_rthz),
          std::max(imu.accel_bias_walk_mps3_rthz, params.min_accel_bias_walk_mps3_rthz),
          imu.position_m, gravity_mps2}),
      hist_(static_cast<std::size_t>(kHistory)) {}

void EkfEstimator::push(double t_s, const Vec3& gyro, const Vec3& accel, double dt) {
  if (count_ == kHistory) {
    head_ = (head_ + 1) % kHistory;
    --count_;
  }
  Step& s = at(count_++);
  s.t_s = t_s;
  s.x = kf_.state();
  s.P = kf_.covariance();
  s.gyro = gyro;
  s.accel = accel;
  s.dt = dt;
}

int EkfEstimator::find(double t_s) {
  for (int k = count_ - 1; k > 0; --k)
    if (at(k).t_s <= t_s + 1e-9) return k;
  return 0;
}

void EkfEstimator::replay_from(int k) {
  for (int i = k + 1; i < count_; ++i) {
    Step& s = at(i);
    kf_.predict(s.gyro, s.accel, s.dt);
    s.x = kf_.state();
    s.P = kf_.covariance();
  }
}

void EkfEstimator::reset(const EstimatorInput& in, StateEstimate* out) {
  const auto sq = [](double v) { return v * v; };
  NominalState x;
  x.p_W_m = in.truth.p_W_m;  // aligned on the ground: the filter starts at the initial state
  x.v_W_mps = in.truth.v_W_mps;
  x.q_WB = in.truth.q_WB;
  Vec15 d;
  d << Vec3::Constant(sq(p_.initial_position_sigma_m)),
      Vec3::Constant(sq(p_.initial_velocity_sigma_mps)),
      Vec3::Constant(sq(p_.initial_attitude_sigma_rad)),
      Vec3::Constant(sq(p_.initial_gyro_bias_sigma_radps)),
      Vec3::Constant(sq(p_.initial_accel_bias_sigma_mps2));
  kf_.init(x, d.asDiagonal());
  const sensors::SensorFrame& f = in.sensors;
  last_gyro_ = f.imu.gyro_B_radps;
  last_accel_ = f.imu.accel_B_mps2;
  last_t_s_ = f.accel_t_s;
  imu_seen_ = f.imu_count;
  fix_seen_ = f.fix_count;
  mag_seen_ = f.mag_count;
  head_ = count_ = 0;
  push(last_t_s_, last_gyro_, last_accel_, 0.0);
  write(f, out);
}

void EkfEstimator::update(const EstimatorInput& in, StateEstimate* out) {
  const sensors::SensorFrame& f = in.sensors;
  if (f.imu_count != imu_seen_) {
    imu_seen_ = f.imu_count;
    const double dt = f.accel_t_s - last_t_s_;
    const Vec3 g = 0.5 * (last_gyro_ + f.imu.gyro_B_radps);
    const Vec3 a = 0.5 * (last_accel_ + f.imu.accel_B_mps2);
    last_gyro_ = f.imu.gyro_B_radps;
    last_accel_ = f.imu.accel_B_mps2;
    if (dt > 0.0) {
      kf_.predict(g, a, dt);
      last_t_s_ = f.accel_t_s;
      push(last_t_s_, g, a, dt);
    }
  }
  const auto apply_at = [&](double t_s, auto&& update) {
    const int k = find(t_s);
    Step& s = at(k);
    kf_.init(s.x, s.P);
    update();
    s.x = kf_.state();
    s.P = kf_.covariance();
    replay_from(k);
  };
  if (f.fix_count != fix_seen_ && f.has_fix) {
    fix_seen_ = f.fix_count;
    const double h = std::max(fix_.noise_m, 1e-6), vz = std::max(fix_.noise_vertical_m, 1e-6);
    apply_at(f.fix_t_s, [&] {
      kf_.update_position(f.fix_p_W_m, Vec3(h, h, vz));
      if (f.has_fix_velocity) kf_.update_velocity(f.fix_v_W_mps, fix_.velocity_noise_mps);
    });
  }
  if (f.mag_count != mag_seen_ && f.has_mag) {
    mag_seen_ = f.mag_count;
    apply_at(f.mag_t_s,
             [&] { kf_.update_mag(f.mag_B_uT, mag_.field_W_uT, std::max(mag_.noise_uT, 1e-3)); });
  }
  write(f, out);
}

void EkfEstimator::write(const sensors::SensorFrame&, StateEstimate* out) const {
  const NominalState& x = kf_.state();
  out->t_s = last_t_s_;
  out->p_W_m = x.p_W_m;
  out->v_W_mps = x.v_W_mps;
  out->q_WB = x.q_WB;
  out->euler_rad = math::euler_from_quat(x.q_WB);
  out->omega_B_radps = last_gyro_ - x.gyro_bias_radps;
  out->gyro_B_radps = out->omega_B_radps;
  out->accel_B_mps2 = specific_force_at_com(last_accel_ - x.accel_bias_mps2, out->omega_B_radps,
                                            kf_.noise().imu_position_m);
}

}  // namespace rotorftc::estimation
