#include "rotorftc/model/airframe.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/QR>

namespace rotorftc::model {

Airframe::Airframe(const VehicleParams& p) : n_((p.validate(), p.n_rotors())) {
  B_.resize(4, n_);
  speed_min_rpm_.resize(n_);
  speed_max_rpm_.resize(n_);
  spin_.resize(n_);
  omega0_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const RotorSpec& r = p.rotors[static_cast<std::size_t>(i)];
    const double b = p.thrust_coeff(i), d = p.torque_coeff(i);
    const double s = r.spin == Spin::kCcw ? 1.0 : -1.0;
    B_(0, i) = b;
    B_(1, i) = -r.position_m.y() * b;
    B_(2, i) = r.position_m.x() * b;
    B_(3, i) = s * d;
    speed_min_rpm_[i] = p.speed_min_rpm(i);
    speed_max_rpm_[i] = p.speed_max_rpm(i);
    spin_[i] = s;
    omega0_[i] = p.motor_bandwidth(i);
  }
  thrust_max_N_ = 0.0;
  for (int i = 0; i < n_; ++i) thrust_max_N_ += B_(0, i) * speed_max_rpm_[i] * speed_max_rpm_[i];
  for (int a = 0; a < 3; ++a) {
    double up = 0.0, down = 0.0;  // largest positive and negative moment about axis a
    for (int i = 0; i < n_; ++i) {
      const double c = B_(a + 1, i);
      const double hi2 = speed_max_rpm_[i] * speed_max_rpm_[i];
      const double lo2 = speed_min_rpm_[i] * speed_min_rpm_[i];
      up += c > 0 ? c * hi2 : c * lo2;
      down += c < 0 ? -c * hi2 : -c * lo2;
    }
    moment_max_Nm_[a] = std::max(std::min(up, down), 0.0);
  }
}

RotorVector Airframe::hover_speed_rpm(double thrust_N, const RotorVector& e) const {
  const Wrench U(thrust_N, 0.0, 0.0, 0.0);
  EffectivenessMatrix Be = B_;
  for (int i = 0; i < n_; ++i) Be.col(i) *= e[i];
  RotorVector w2(n_);
  if (n_ == 4)
    w2 = Eigen::Matrix4d(Be).fullPivLu().solve(U);
  else
    w2 = Be.completeOrthogonalDecomposition().solve(U);
  RotorVector out(n_);
  for (int i = 0; i < n_; ++i)
    out[i] = std::clamp(std::sqrt(std::max(w2[i], 0.0)), speed_min_rpm_[i], speed_max_rpm_[i]);
  return out;
}

}  // namespace rotorftc::model
