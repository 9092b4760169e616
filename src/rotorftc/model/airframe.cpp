#include "rotorftc/model/airframe.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/QR>

namespace rotorftc::model {

Airframe::Airframe(const VehicleParams& p) : n_((p.validate(), p.n_rotors())) {
  B_.resize(4, n_);
  lateral_.resize(2, n_);
  axes_.resize(3, n_);
  positions_.resize(3, n_);
  momentum_.resize(3, n_);
  speed_min_rpm_.resize(n_);
  speed_max_rpm_.resize(n_);
  spin_.resize(n_);
  omega0_.resize(n_);
  body_ = RigidBody{p.mass_kg, p.gravity_mps2, p.inertia_kgm2, p.drag_rotational_Nms2};
  rotor_inertia_ = p.rotor_inertia_kgm2;
  const double jt = p.rotor_inertia_kgm2 * kRpmToRadps;
  for (int i = 0; i < n_; ++i) {
    const RotorSpec& r = p.rotors[static_cast<std::size_t>(i)];
    const double b = p.thrust_coeff(i), d = p.torque_coeff(i);
    const double s = r.spin == Spin::kCcw ? 1.0 : -1.0;
    const Vec3 a = p.thrust_axis(i);
    const bool up = a == Vec3(0.0, 0.0, -1.0);
    if (up) {  // the axial rotor in its scalar form (the numbers since issue 1, signed zeros too)
      B_(0, i) = b;
      B_(1, i) = -r.position_m.y() * b;
      B_(2, i) = r.position_m.x() * b;
      B_(3, i) = s * d;
    } else {  // PX4: thrust = ct a, moment = ct (r x a) - ct km a (km > 0 for ccw)
      B_(0, i) = -a.z() * b;
      B_.col(i).tail<3>() = r.position_m.cross(a) * b - a * (s * d);
    }
    lateral_(0, i) = a.x() * b;
    lateral_(1, i) = a.y() * b;
    axes_.col(i) = a;
    positions_.col(i) = r.position_m;
    momentum_.col(i) = a * (s * jt);
    lateral_force_ = lateral_force_ || a.x() != 0.0 || a.y() != 0.0;
    axial_ = axial_ && up;
    speed_min_rpm_[i] = p.speed_min_rpm(i);
    speed_max_rpm_[i] = p.speed_max_rpm(i);
    spin_[i] = s;
    omega0_[i] = p.motor_bandwidth(i);
  }
  compute_bounds();
}

void Airframe::check_speed_limits(int n, const RotorVector& lo, const RotorVector& hi) {
  if (lo.size() != n || hi.size() != n)
    param::fail("speed_limits", std::to_string(hi.size()) + " rotors",
                std::to_string(n) + " limits, one per rotor");
  for (int i = 0; i < n; ++i)
    if (!(lo[i] >= 0.0) || !(hi[i] > lo[i]) || !std::isfinite(hi[i])) {
      std::string v = "[";  // (appended: GCC 12 warns falsely on "[" + ... chains)
      v += param::format_number(lo[i]);
      v += ", ";
      v += param::format_number(hi[i]);
      v += "]";
      param::fail("speed_limits." + std::to_string(i), v,
                  "finite limits with 0 <= min < max (rpm)");
    }
}

void Airframe::set_speed_limits(const RotorVector& lo, const RotorVector& hi) {
  check_speed_limits(n_, lo, hi);
  speed_min_rpm_ = lo;
  speed_max_rpm_ = hi;
  compute_bounds();
}

void Airframe::compute_bounds() {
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
