#include "rotorftc/model/multirotor.hpp"

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::model {

StateVector pack(const PlantState& s) { return pack_n<kMaxRotors>(s); }

PlantState unpack(const StateVector& x, int n_rotors) {
  PlantState s;
  unpack_n<kMaxRotors>(x, n_rotors, &s);
  return s;
}

namespace {

// model::moment_balance (rigid_body.hpp) for rotor momentum h = (0, 0, hz), every rotor axial:
// the same balance and the same numbers (the products of the zero h_x, h_y left out: they cost
// a tenth of a physics step), (((e + M) - d) + g) per axis with g = (-q hz, p hz, 0).
inline Vec3 moment_balance_axial(const Vec3& I, const Vec3& k, const Vec3& w, const Wrench& U,
                                 double hz) {
  const Vec3 d = k.cwiseProduct(w.cwiseProduct(w.cwiseAbs()));
  return Vec3((((I[1] - I[2]) * w[1] * w[2] + U[1]) - d[0]) - w[1] * hz,
              (((I[2] - I[0]) * w[0] * w[2] + U[2]) - d[1]) + w[0] * hz,
              ((I[0] - I[1]) * w[0] * w[1] + U[3]) - d[2]);
}

}  // namespace

MultirotorPlant::MultirotorPlant(const VehicleParams& params)
    : params_((params.validate(), params)), airframe_(params_) {
  inv_inertia_ = params_.inertia_kgm2.cwiseInverse();
  const double jt = params_.rotor_inertia_kgm2 * kRpmToRadps;
  for (int i = 0; i < n_rotors(); ++i) {
    omega0_[i] = airframe_.motor_bandwidth_radps()[i];
    spin_gyro_[i] = airframe_.spin()[i] * jt;
    spin_reaction_[i] = params_.rotor_reaction_torque ? spin_gyro_[i] : 0.0;
    momentum_.col(i) = airframe_.momentum_per_rpm().col(i);
  }
}

MultirotorPlant::StepInput MultirotorPlant::prepare(const PlantInput& in) const {
  StepInput s;
  prepare(in, &s);
  return s;
}

void MultirotorPlant::prepare(const PlantInput& in, StepInput* s) const {
  const int n = n_rotors();
  const bool healthy = in.effectiveness.size() == 0;
  const bool at_rest = in.rotor_cmd_rpm.size() == 0;
  const bool lateral = airframe_.has_lateral_force();
  for (int i = 0; i < n; ++i) {
    const double e = healthy ? 1.0 : in.effectiveness[i];
    s->B_eff.col(i) = airframe_.B().col(i) * e;
    if (lateral) s->lateral_eff.col(i) = airframe_.lateral_B().col(i) * e;
    s->target_rpm[i] = at_rest ? 0.0 : params_.motor_gain * in.rotor_cmd_rpm[i];
  }
  s->wind_W_mps = in.wind_W_mps;
}

StateVector MultirotorPlant::derivative(const StateVector& x, const StepInput& in) const {
  StateVector dx = StateVector::Zero();
  switch (n_rotors()) {  // the rotor block at its real size for the common counts
    case 4:
      dx.head<kRotor + 4>() = derivative_n<4>(x.head<kRotor + 4>(), in);
      return dx;
    case 6:
      dx.head<kRotor + 6>() = derivative_n<6>(x.head<kRotor + 6>(), in);
      return dx;
    default:
      return derivative_n<kMaxRotors>(x, in);  // padded: rotors past n stay at 0
  }
}

template <int N, bool Axial>
StateVectorN<N> MultirotorPlant::derivative_axes_n(const StateVectorN<N>& x,
                                                   const StepInput& in) const {
  static_assert(N <= kMaxRotors);
  const VehicleParams& P = params_;
  const Quat q(x[kQuaternion], x[kQuaternion + 1], x[kQuaternion + 2], x[kQuaternion + 3]);
  const Vec3 v = x.template segment<3>(kVelocity);
  const Vec3 w = x.template segment<3>(kRate);
  using Block = Eigen::Matrix<double, N, 1>;
  const Block rotor = x.template segment<N>(kRotor);

  const Block w2 = rotor.cwiseProduct(rotor);
  const Wrench U = in.B_eff.leftCols<N>() * w2;  // Eq. 7 with Eq. 11
  const Mat3 R_WB = q.toRotationMatrix();        // unit-norm q assumed

  StateVectorN<N> dx;
  dx[kPad] = 0.0;
  // Eq. 1: gravity, thrust along -z_B (and across it from canted rotors), drag on the
  // air-relative velocity.
  const Vec3 drag_W = -P.drag_translational_Nspm.cwiseProduct(v - in.wind_W_mps);
  Vec3 a_W = Vec3(0.0, 0.0, P.gravity_mps2) - (U[0] / P.mass_kg) * R_WB.col(2) + drag_W / P.mass_kg;
  if (!Axial && airframe_.has_lateral_force()) {
    const Eigen::Vector2d F = in.lateral_eff.leftCols<N>() * w2;
    a_W += (R_WB.col(0) * F[0] + R_WB.col(1) * F[1]) / P.mass_kg;
  }
  dx.template segment<3>(kPosition) = v;
  dx.template segment<3>(kVelocity) = a_W;

  // Quaternion kinematics q_dot = 0.5 q (x) [0, omega_B] (equivalent to Eq. 3).
  const double qw = x[kQuaternion], qx = x[kQuaternion + 1], qy = x[kQuaternion + 2],
               qz = x[kQuaternion + 3];
  const double p = w[0], qr = w[1], r = w[2];
  dx[kQuaternion] = 0.5 * (-qx * p - qy * qr - qz * r);
  dx[kQuaternion + 1] = 0.5 * (qw * p + qy * r - qz * qr);
  dx[kQuaternion + 2] = 0.5 * (qw * qr - qx * r + qz * p);
  dx[kQuaternion + 3] = 0.5 * (qw * r + qx * qr - qy * p);

  // Eq. 5: first-order rotor lag towards the command (rotors past n stay at 0).
  const Block rotor_dot = omega0_.head<N>().cwiseProduct(in.target_rpm.head<N>() - rotor);
  dx.template segment<N>(kRotor) = rotor_dot;

  // Eq. 2 (corrected): Euler's equations with p|p| drag and the rotors' angular momentum
  // h = J_T (2 pi / 60) sum s_i Omega_i a_i (model/rigid_body.hpp), plus the optional spin-up
  // reaction -s_i J_T dOmega_i/dt a_i. Axial rotors: h = -J_T Omega_r z_B with
  // Omega_r = (2 pi / 60) sum s_i Omega_i, the reaction about z_B only.
  if constexpr (Axial) {
    const double hz = -spin_gyro_.head<N>().dot(rotor);  // -J_T Omega_r (N m s)
    const double reaction =
        params_.rotor_reaction_torque ? spin_reaction_.head<N>().dot(rotor_dot) : 0.0;
    const Vec3 M = moment_balance_axial(P.inertia_kgm2, P.drag_rotational_Nms2, w, U, hz);
    dx[kRate] = M[0] * inv_inertia_[0];
    dx[kRate + 1] = M[1] * inv_inertia_[1];
    dx[kRate + 2] = (M[2] + reaction) * inv_inertia_[2];
  } else {
    const Vec3 h = momentum_.leftCols<N>() * rotor;
    Vec3 M = moment_balance(P.inertia_kgm2, P.drag_rotational_Nms2, w, U.tail<3>(), h);
    if (params_.rotor_reaction_torque) M -= momentum_.leftCols<N>() * rotor_dot;
    dx.template segment<3>(kRate) = M.cwiseProduct(inv_inertia_);
  }
  return dx;
}

template StateVectorN<4> MultirotorPlant::derivative_axes_n<4, true>(const StateVectorN<4>&,
                                                                     const StepInput&) const;
template StateVectorN<4> MultirotorPlant::derivative_axes_n<4, false>(const StateVectorN<4>&,
                                                                      const StepInput&) const;
template StateVectorN<6> MultirotorPlant::derivative_axes_n<6, true>(const StateVectorN<6>&,
                                                                     const StepInput&) const;
template StateVectorN<6> MultirotorPlant::derivative_axes_n<6, false>(const StateVectorN<6>&,
                                                                      const StepInput&) const;
template StateVectorN<8> MultirotorPlant::derivative_axes_n<8, true>(const StateVectorN<8>&,
                                                                     const StepInput&) const;
template StateVectorN<8> MultirotorPlant::derivative_axes_n<8, false>(const StateVectorN<8>&,
                                                                      const StepInput&) const;

Vec3 MultirotorPlant::rotor_force_B(const RotorVector& speed, const RotorVector& e) const {
  const Wrench U = e.size() == 0 ? airframe_.wrench(speed) : airframe_.wrench(speed, e);
  Vec3 F(0.0, 0.0, -U[0]);
  if (airframe_.has_lateral_force())
    for (int i = 0; i < n_rotors(); ++i)
      F.head<2>() +=
          airframe_.lateral_B().col(i) * (speed[i] * speed[i] * (e.size() != 0 ? e[i] : 1.0));
  return F;
}

Vec3 MultirotorPlant::specific_force_B(const PlantState& s, const PlantInput& in) const {
  const Vec3 F = rotor_force_B(s.rotor_speed_rpm, in.effectiveness);
  const Vec3 drag_W = -params_.drag_translational_Nspm.cwiseProduct(s.v_W_mps - in.wind_W_mps);
  const Vec3 drag_B = s.q_WB.conjugate() * drag_W;
  return F / params_.mass_kg + drag_B / params_.mass_kg;
}

PlantState MultirotorPlant::hover_state(const Vec3& p_W_m, double yaw_rad) const {
  return hover_state(p_W_m, yaw_rad, RotorVector::Ones(n_rotors()));
}

PlantState MultirotorPlant::hover_state(const Vec3& p_W_m, double yaw_rad,
                                        const RotorVector& effectiveness) const {
  PlantState s;
  s.p_W_m = p_W_m;
  s.q_WB = math::quat_from_euler(Vec3(0.0, 0.0, yaw_rad));
  s.rotor_speed_rpm =
      airframe_.hover_speed_rpm(params_.mass_kg * params_.gravity_mps2, effectiveness);
  return s;
}

}  // namespace rotorftc::model
