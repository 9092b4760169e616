#pragma once
// The quadrotor plant (MODEL.md section 4-5): 6-DOF rigid body in NED/FRD plus four first-order
// rotors. The plant is a const description; its state lives outside it (PlantState).
#include "rotorftc/model/mixer.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::model {

struct PlantState {
  Vec3 p_W_m = Vec3::Zero();             // position of the centre of mass, NED (m)
  Vec3 v_W_mps = Vec3::Zero();           // velocity, NED (m/s)
  Quat q_WB = Quat::Identity();          // attitude, body FRD -> world NED
  Vec3 omega_B_radps = Vec3::Zero();     // body rates p, q, r (rad/s)
  Vec4 rotor_speed_rpm = Vec4::Zero();   // Omega_1..4 (rpm)
};

struct PlantInput {
  Vec4 rotor_cmd_rpm = Vec4::Zero();        // u_i, saturated by the plant to [min, max]
  Vec4 effectiveness = Vec4::Ones();        // 1 - f_i (Eq. 12)
  Vec3 wind_W_mps = Vec3::Zero();           // air velocity, NED (mean wind + turbulence)
  Vec3 wind_rate_B_radps = Vec3::Zero();    // rotational turbulence (air rates), body
};

/// Flat state for the integrators: [p(3) v(3) q(w,x,y,z)(4) omega(3) pad(1) rotor(4)].
/// The pad (always 0) puts the rotor block at an even index: the integrator writes the state
/// two doubles at a time, and a rotor block straddling those pairs made every derivative's load
/// of it miss store forwarding (about 20 ns a step; docs/performance.md).
inline constexpr int kStateSize = 18;
inline constexpr int kPosition = 0, kVelocity = 3, kQuaternion = 6, kRate = 10, kRotor = 14;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

StateVector pack(const PlantState& s);
PlantState unpack(const StateVector& x);

class QuadrotorPlant {
 public:
  /// Validates the parameters (throws std::invalid_argument).
  explicit QuadrotorPlant(const VehicleParams& params);

  /// Time derivative of the flat state (Eq. 1-5, corrected as in MODEL.md).
  StateVector derivative(const StateVector& x, const PlantInput& in) const;

  /// Wrench [T, Mx, My, Mz] produced by the rotors at their current speeds (Eq. 7, 11).
  Wrench rotor_wrench(const Vec4& rotor_speed_rpm, const Vec4& effectiveness) const {
    return mixer_.wrench(rotor_speed_rpm, effectiveness);
  }

  /// Specific force (what an accelerometer senses) in the body frame (m/s^2).
  Vec3 specific_force_B(const PlantState& s, const PlantInput& in) const;

  /// Hover state at `p_W_m`: level, at rest, rotors at hover speed for the given effectiveness
  /// (exact solution of Eq. 7 for T = m g and zero moments, Omega clamped to the limits).
  PlantState hover_state(const Vec3& p_W_m, double yaw_rad = 0.0,
                         const Vec4& effectiveness = Vec4::Ones()) const;

  const VehicleParams& params() const { return params_; }
  const Mixer& mixer() const { return mixer_; }

 private:
  VehicleParams params_;
  Mixer mixer_;
  Vec3 inv_inertia_;
};

}  // namespace rotorftc::model
