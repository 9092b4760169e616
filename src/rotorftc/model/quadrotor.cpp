#include "rotorftc/model/quadrotor.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::model {

StateVector pack(const PlantState& s) {
  StateVector x;
  x.segment<3>(0) = s.p_W_m;
  x.segment<3>(3) = s.v_W_mps;
  x[6] = s.q_WB.w();
  x[7] = s.q_WB.x();
  x[8] = s.q_WB.y();
  x[9] = s.q_WB.z();
  x.segment<3>(10) = s.omega_B_radps;
  x[13] = 0.0;
  x.segment<4>(kRotor) = s.rotor_speed_rpm;
  return x;
}

PlantState unpack(const StateVector& x) {
  PlantState s;
  s.p_W_m = x.segment<3>(0);
  s.v_W_mps = x.segment<3>(3);
  s.q_WB = Quat(x[6], x[7], x[8], x[9]);
  s.omega_B_radps = x.segment<3>(10);
  s.rotor_speed_rpm = x.segment<4>(kRotor);
  return s;
}

QuadrotorPlant::QuadrotorPlant(const VehicleParams& params)
    : params_((params.validate(), params)), mixer_(params_) {
  inv_inertia_ = params_.inertia_kgm2.cwiseInverse();
}

StateVector QuadrotorPlant::derivative(const StateVector& x, const PlantInput& in) const {
  const VehicleParams& P = params_;
  const Quat q(x[6], x[7], x[8], x[9]);
  const Vec3 v = x.segment<3>(3);
  const Vec3 w = x.segment<3>(10);
  const Vec4 rotor = x.segment<4>(kRotor);

  const Wrench U = mixer_.wrench(rotor, in.effectiveness);  // Eq. 7 with Eq. 11
  const Mat3 R_WB = q.toRotationMatrix();                   // unit-norm q assumed

  StateVector dx;
  dx[13] = 0.0;  // pad
  // Eq. 1: gravity, thrust along -z_B, drag on the air-relative velocity.
  const Vec3 drag_W = -P.drag_translational_Nspm.cwiseProduct(v - in.wind_W_mps);
  const Vec3 a_W = Vec3(0.0, 0.0, P.gravity_mps2) - (U[0] / P.mass_kg) * R_WB.col(2) +
                   drag_W / P.mass_kg;
  dx.segment<3>(0) = v;
  dx.segment<3>(3) = a_W;

  // Quaternion kinematics q_dot = 0.5 q (x) [0, omega_B] (equivalent to Eq. 3).
  const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const double p = w[0], qr = w[1], r = w[2];
  dx[6] = 0.5 * (-qx * p - qy * qr - qz * r);
  dx[7] = 0.5 * (qw * p + qy * r - qz * qr);
  dx[8] = 0.5 * (qw * qr - qx * r + qz * p);
  dx[9] = 0.5 * (qw * r + qx * qr - qy * p);

  // Eq. 2 (corrected): Euler's equations, p|p| drag on air-relative rates, rotor gyroscopics.
  const Vec3& I = P.inertia_kgm2;
  const double omega_r_radps =
      kRpmToRadps * (rotor[0] + rotor[1] - rotor[2] - rotor[3]);  // Eq. 4 corrected
  const Vec3 w_rel = w - in.wind_rate_B_radps;
  const Vec3 drag_M = -P.drag_rotational_Nms2.cwiseProduct(w_rel.cwiseProduct(w_rel.cwiseAbs()));
  const double JT = P.rotor_inertia_kgm2;
  dx[10] = ((I[1] - I[2]) * qr * r + U[1] + drag_M[0] + JT * qr * omega_r_radps) * inv_inertia_[0];
  dx[11] = ((I[2] - I[0]) * p * r + U[2] + drag_M[1] - JT * p * omega_r_radps) * inv_inertia_[1];
  dx[12] = ((I[0] - I[1]) * p * qr + U[3] + drag_M[2]) * inv_inertia_[2];

  // Eq. 5: first-order rotor lag towards the saturated command.
  const Vec4 u = mixer_.saturate(in.rotor_cmd_rpm);
  dx.segment<4>(kRotor) = P.motor_bandwidth_radps * (P.motor_gain * u - rotor);
  return dx;
}

Vec3 QuadrotorPlant::specific_force_B(const PlantState& s, const PlantInput& in) const {
  const Wrench U = mixer_.wrench(s.rotor_speed_rpm, in.effectiveness);
  const Vec3 drag_W = -params_.drag_translational_Nspm.cwiseProduct(s.v_W_mps - in.wind_W_mps);
  const Vec3 drag_B = s.q_WB.conjugate() * drag_W;
  return Vec3(0.0, 0.0, -U[0] / params_.mass_kg) + drag_B / params_.mass_kg;
}

PlantState QuadrotorPlant::hover_state(const Vec3& p_W_m, double yaw_rad,
                                       const Vec4& effectiveness) const {
  PlantState s;
  s.p_W_m = p_W_m;
  s.q_WB = math::quat_from_euler(Vec3(0.0, 0.0, yaw_rad));
  // Solve K diag(e) Omega^2 = [m g, 0, 0, 0] exactly.
  const Wrench U(params_.mass_kg * params_.gravity_mps2, 0.0, 0.0, 0.0);
  Mat4 Ke = mixer_.K();
  for (int i = 0; i < kNumRotors; ++i) Ke.col(i) *= effectiveness[i];
  const Vec4 w2 = Ke.fullPivLu().solve(U);
  for (int i = 0; i < kNumRotors; ++i)
    s.rotor_speed_rpm[i] = std::clamp(std::sqrt(std::max(w2[i], 0.0)),
                                      params_.rotor_speed_min_rpm, params_.rotor_speed_max_rpm);
  return s;
}

}  // namespace rotorftc::model
