#pragma once
// The cascade a PX4 user flies (`controller.type: pid`, docs/baselines.md): the cascade's
// position PID and thrust/attitude inversion (controller.position.*), then PX4's multicopter
// attitude controller (mc_att_control, AttitudeControl::update) and rate controller
// (mc_rate_control, RateControl::update), mixed through the same Allocator (any rotor count):
//
//  attitude: qd_red = the shortest rotation from the body z axis to the desired one, applied to q;
//            qd = qd_red * yaw part of (qd_red^-1 qd_full) scaled by the yaw weight;
//            e_q = 2 Im(canonical(q^-1 qd)),  R = K_att e_q (K_att,yaw / yaw weight)
//                  + q^-1 e_z psi_dot_ref,  limited per axis
//  rate:     M = J (Kp e + I - Kd omega_dot_f + Kff R),  e = R - omega
//            I += i_factor Ki e dt, not in the direction of an axis allocation could not give,
//            |I| <= integral limit; i_factor = max(0, 1 - (e / i_factor_rate)^2)
//
// PX4 outputs normalised torque; here the gains multiply the controller's model inertia J, so
// they are in angular-acceleration units (Kp 1/s, Ki 1/s^2, Kd dimensionless, Kff 1/s) and carry
// over between airframes the way a PX4 tune does after normalising by the vehicle's authority.
// omega_dot_f is the derivative of the gyro rates through a second-order low-pass (PX4's
// IMU_DGYRO_CUTOFF filter), read from the filter state.
#include "rotorftc/control/params.hpp"
#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/available_thrust.hpp"
#include "rotorftc/control/outer_loops.hpp"
#include "rotorftc/control/controller.hpp"
#include "rotorftc/control/position_pid.hpp"
#include "rotorftc/control/saturation.hpp"
#include "rotorftc/control/second_order_filter.hpp"
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct QuaternionAttitudeStatus {
  Vec3 error_B = Vec3::Zero();         // 2 Im(q^-1 qd), after the yaw weighting
  Vec3 rate_cmd_radps = Vec3::Zero();  // after the limits
  double yaw_error_rad = 0.0;          // full (unweighted) heading error, for allocation
};

/// PX4's AttitudeControl::update on Eigen quaternions (body FRD -> world NED).
class QuaternionAttitudeControl {
 public:
  explicit QuaternionAttitudeControl(const QuaternionAttitudeParams& params);
  /// Body-rate set-point for attitude q and desired attitude qd, with the yaw-rate feedforward
  /// about the world z axis.
  Vec3 update(const Quat& q, const Quat& qd, double yaw_rate_ff_radps);
  const QuaternionAttitudeStatus& status() const { return status_; }

 private:
  QuaternionAttitudeParams params_;
  Vec3 gain_;  // yaw gain divided by the yaw weight (PX4 compensates the weight's scaling)
  QuaternionAttitudeStatus status_;
};

struct RatePidStatus {
  Vec3 error_radps = Vec3::Zero();
  Vec3 integral_radps2 = Vec3::Zero();
  Vec3 accel_f_radps2 = Vec3::Zero();  // filtered angular acceleration (the D input)
  Vec3 output_radps2 = Vec3::Zero();   // Kp e + I - Kd omega_dot + Kff R
  AxisSaturation saturation;           // as last reported by allocation
};

/// PX4's RateControl in angular-acceleration units. Allocation-free.
class RatePid {
 public:
  RatePid(const RatePidParams& params, double dt_s);
  void reset(const Vec3& gyro_B_radps);
  /// The commanded angular acceleration (rad/s^2; the controller multiplies it by J).
  Vec3 update(const Vec3& gyro_B_radps, const Vec3& rate_cmd_radps);
  /// Integrates the last error, except in the direction of an axis allocation could not give.
  void update_integral(const AxisSaturation& saturation);
  const RatePidStatus& status() const { return status_; }
  const RatePidParams& params() const { return params_; }

 private:
  RatePidParams params_;
  double dt_s_;
  SecondOrderFilter filter_;
  Vec3 integral_ = Vec3::Zero();
  RatePidStatus status_;
};

class PidController final : public Controller {
 public:
  /// Rate, position loop, allocation and available-thrust feedback from `outer` (the cascade's
  /// keys), attitude and rate loops from `pid`; `vehicle` is the controller's model.
  PidController(const model::VehicleParams& vehicle, const CascadeParams& outer,
                const PidParams& pid);

  void reset(const ControllerObservation& obs) override;
  RotorVector update(const ControllerObservation& obs) override;
  double dt_s() const override { return outer_.dt_s(); }
  int n_rotors() const override { return outer_.n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return outer_.euler_cmd_rad(); }
  std::vector<std::string> telemetry_names() const override;
  void write_telemetry(double* out) const override;

  const RatePid& rate() const { return rate_; }
  const QuaternionAttitudeControl& attitude() const { return attitude_; }
  const Allocator& allocation() const { return outer_.allocation(); }
  bool input_valid() const { return outer_.input_valid(); }

 private:
  OuterLoops outer_;
  PidParams pid_;
  Vec3 inertia_;
  Vec3 tolerance_Nm_;
  QuaternionAttitudeControl attitude_;
  RatePid rate_;
  Vec3 moment_cmd_Nm_ = Vec3::Zero();
};

}  // namespace rotorftc::control
