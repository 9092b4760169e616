#pragma once
// The multirotor plant (docs/model.md): 6-DOF rigid body in NED/FRD plus n first-order rotors
// (1 <= n <= kMaxRotors) placed as the vehicle's geometry says. The plant is a const
// description; its state lives outside it (PlantState).
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::model {

struct PlantState {
  Vec3 p_W_m = Vec3::Zero();          // position of the centre of mass, NED (m)
  Vec3 v_W_mps = Vec3::Zero();        // velocity, NED (m/s)
  Quat q_WB = Quat::Identity();       // attitude, body FRD -> world NED
  Vec3 omega_B_radps = Vec3::Zero();  // body rates p, q, r (rad/s)
  RotorVector rotor_speed_rpm;        // Omega_1..n (rpm); empty = every rotor at rest
};

struct PlantInput {
  RotorVector rotor_cmd_rpm;  // u_i (rpm), within each rotor's limits (the simulator saturates)
  RotorVector effectiveness;  // 1 - f_i (Eq. 12); empty = every rotor healthy
  Vec3 wind_W_mps = Vec3::Zero();  // air velocity, NED (mean wind + turbulence)
};

/// Flat state for the integrators: [p(3) v(3) q(w,x,y,z)(4) omega(3) pad(1) rotor(N)]. The
/// simulator uses StateVectorN<N> at the vehicle's own rotor count for 4, 6 and 8 rotors (so a
/// quadrotor integrates 18 numbers, not 22) and StateVector, N = kMaxRotors with rotors past n
/// held at 0, otherwise. The pad (always 0) puts the rotor block at an even index: the
/// integrator writes the state two doubles at a time, and a rotor block straddling those pairs
/// made every derivative's load of it miss store forwarding (docs/performance.md).
inline constexpr int kPosition = 0, kVelocity = 3, kQuaternion = 6, kRate = 10, kPad = 13,
                     kRotor = 14;
inline constexpr int kStateSize = kRotor + kMaxRotors;
template <int N>
using StateVectorN = Eigen::Matrix<double, kRotor + N, 1>;
using StateVector = StateVectorN<kMaxRotors>;
using RotorBlock = Eigen::Matrix<double, kMaxRotors, 1>;

StateVector pack(const PlantState& s);
PlantState unpack(const StateVector& x, int n_rotors);

/// pack/unpack at a rotor block of N (n_rotors <= N; rotors past n_rotors are 0).
template <int N>
StateVectorN<N> pack_n(const PlantState& s) {
  StateVectorN<N> x = StateVectorN<N>::Zero();
  x.template segment<3>(kPosition) = s.p_W_m;
  x.template segment<3>(kVelocity) = s.v_W_mps;
  x[kQuaternion] = s.q_WB.w();
  x[kQuaternion + 1] = s.q_WB.x();
  x[kQuaternion + 2] = s.q_WB.y();
  x[kQuaternion + 3] = s.q_WB.z();
  x.template segment<3>(kRate) = s.omega_B_radps;
  x.segment(kRotor, s.rotor_speed_rpm.size()) = s.rotor_speed_rpm;
  return x;
}
template <int N>
void unpack_n(const StateVectorN<N>& x, int n_rotors, PlantState* s) {
  s->p_W_m = x.template segment<3>(kPosition);
  s->v_W_mps = x.template segment<3>(kVelocity);
  s->q_WB = Quat(x[kQuaternion], x[kQuaternion + 1], x[kQuaternion + 2], x[kQuaternion + 3]);
  s->omega_B_radps = x.template segment<3>(kRate);
  if (n_rotors == N)
    s->rotor_speed_rpm = x.template segment<N>(kRotor);
  else
    s->rotor_speed_rpm = x.segment(kRotor, n_rotors);
}

class MultirotorPlant {
 public:
  /// The input of one integration step in the form the derivative uses: B diag(e) and the
  /// motor targets padded to kMaxRotors. Built once per step (RK4 evaluates four derivatives).
  struct StepInput {
    Eigen::Matrix<double, 4, kMaxRotors> B_eff = Eigen::Matrix<double, 4, kMaxRotors>::Zero();
    // Force across z_B per Omega^2 with e (canted rotors; zero and unused for axial ones).
    Eigen::Matrix<double, 2, kMaxRotors> lateral_eff = Eigen::Matrix<double, 2, kMaxRotors>::Zero();
    RotorBlock target_rpm = RotorBlock::Zero();  // K u_i
    Vec3 wind_W_mps = Vec3::Zero();
  };

  /// Validates the parameters (throws std::invalid_argument).
  explicit MultirotorPlant(const VehicleParams& params);

  StepInput prepare(const PlantInput& in) const;
  /// The same into an existing StepInput (the simulator's: no temporary per control step).
  void prepare(const PlantInput& in, StepInput* out) const;
  /// Time derivative of the flat state (docs/model.md, Eq. 1-5 generalised).
  StateVector derivative(const StateVector& x, const StepInput& in) const;
  /// The same at a rotor block of N = 4, 6 or 8 (instantiated in multirotor.cpp), N >= the
  /// rotor count: what the simulator integrates.
  template <int N>
  StateVectorN<N> derivative_n(const StateVectorN<N>& x, const StepInput& in) const {
    return airframe_.axial() ? derivative_axes_n<N, true>(x, in)
                             : derivative_axes_n<N, false>(x, in);
  }
  /// derivative_n with the rotor axes fixed at compile time: Axial (every rotor along -z_B, the
  /// plant's airframe().axial()) keeps the scalar forms of the axial model and nothing else,
  /// the simulator's hot path (Stepper and integrate_n pick it once per physics step); else
  /// the general form with the force across z_B and the full moment balance.
  template <int N, bool Axial>
  StateVectorN<N> derivative_axes_n(const StateVectorN<N>& x, const StepInput& in) const;
  StateVector derivative(const StateVector& x, const PlantInput& in) const {
    return derivative(x, prepare(in));
  }

  /// Wrench [T, Mx, My, Mz] of the rotors at their current speeds (Eq. 7, 11), without the
  /// spin-up reaction torque.
  Wrench rotor_wrench(const RotorVector& rotor_speed_rpm, const RotorVector& effectiveness) const {
    return airframe_.wrench(rotor_speed_rpm, effectiveness);
  }

  /// Body force of the rotors (N, FRD): [F_x, F_y, -T] (F_x, F_y nonzero for canted rotors).
  Vec3 rotor_force_B(const RotorVector& rotor_speed_rpm, const RotorVector& effectiveness) const;

  /// Specific force (what an accelerometer senses) in the body frame (m/s^2).
  Vec3 specific_force_B(const PlantState& s, const PlantInput& in) const;

  /// Hover state at `p_W_m`: level, at rest, rotors at hover speed for the given effectiveness
  /// (Airframe::hover_speed_rpm for T = m g).
  PlantState hover_state(const Vec3& p_W_m, double yaw_rad = 0.0) const;
  PlantState hover_state(const Vec3& p_W_m, double yaw_rad, const RotorVector& effectiveness) const;

  const VehicleParams& params() const { return params_; }
  const Airframe& airframe() const { return airframe_; }
  int n_rotors() const { return airframe_.n_rotors(); }

 private:
  VehicleParams params_;
  Airframe airframe_;
  Vec3 inv_inertia_;
  RotorBlock omega0_ = RotorBlock::Zero();         // motor bandwidth per rotor, 0 past n
  RotorBlock spin_reaction_ = RotorBlock::Zero();  // s_i J_T (2 pi / 60) if modelled, else 0
  RotorBlock spin_gyro_ = RotorBlock::Zero();      // s_i J_T (2 pi / 60): rotor angular momentum
  // Angular momentum per rpm along each rotor's axis (Airframe::momentum_per_rpm), 0 past n:
  // the general form of spin_gyro_ (which is its -z component) for canted rotors.
  Eigen::Matrix<double, 3, kMaxRotors> momentum_ = Eigen::Matrix<double, 3, kMaxRotors>::Zero();
};

}  // namespace rotorftc::model
