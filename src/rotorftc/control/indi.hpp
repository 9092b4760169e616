#pragma once
// Incremental nonlinear dynamic inversion of the rotational dynamics (Eq. 13-19).
//
//     U_c(k) = U_fb + G^-1 (v - xdot_f),   G = diag(1/Ixx, 1/Iyy, 1/Izz)          (Eq. 18)
//
// xdot_f is the derivative of the gyro rates through C(s) (Eq. 17, 19), read from the filter
// state. Two choices of U_fb (IndiFeedback):
//  - kCommandedMoment: the paper's U_c(k-1), the previous commanded moment after the limits.
//  - kFilteredActuator: mainstream INDI (Smeur et al. 2016): the moment of the actuators, from a
//    first-order model of the rotors (Eq. 5, bandwidth omega_0) driven by the rotor commands, or
//    from measured rotor speeds when given, mapped through Eq. 7 and passed through the same
//    C(s) as the gyro rates, so that both sides of the increment carry the same delay.
#include "rotorftc/control/params.hpp"
#include "rotorftc/control/second_order_filter.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control {

struct IndiStatus {
  Vec3 rates_f_radps = Vec3::Zero();  // gyro rates through C(s)
  Vec3 xdot_f_radps2 = Vec3::Zero();  // filtered angular acceleration (Eq. 19)
  Vec3 moment_fb_Nm = Vec3::Zero();   // U_fb used in Eq. 18
  Vec3 moment_cmd_Nm = Vec3::Zero();  // Eq. 18 output, before the limits
  RotorVector actuator_model_rpm;     // rotor speeds of the actuator model
};

class IndiRateController {
 public:
  /// `vehicle` is the controller's model of the vehicle (inertia, rotors, omega_0).
  IndiRateController(const IndiParams& params, const model::VehicleParams& vehicle, double dt_s);

  /// Steady start: filters at rest at the given rates and actuator moment, model at `rotor_rpm`.
  void reset(const Vec3& gyro_B_radps, const RotorVector& rotor_rpm);

  /// Eq. 18 for one controller step. `v_radps2` is the pseudo-control (desired angular
  /// acceleration). When `has_rotor_speed` the measured speeds may replace the actuator model.
  /// Returns the moment command (N m, body) before the limits.
  Vec3 update(const Vec3& gyro_B_radps, const Vec3& v_radps2, const RotorVector& rotor_speed_rpm,
              bool has_rotor_speed);

  /// Tells the controller what was sent after allocation: the moment after the limits (used as
  /// U_c(k-1) by kCommandedMoment) and the rotor commands (drive the actuator model).
  /// The commands are within the rotor limits (the allocator guarantees it).
  void commit(const Vec3& moment_applied_Nm, const RotorVector& rotor_cmd_rpm);

  /// Eq. 18 on its own: U_fb + G^-1 (v - xdot) with G^-1 = diag(inertia).
  static Vec3 increment(const Vec3& moment_fb_Nm, const Vec3& v_radps2, const Vec3& xdot_radps2,
                        const Vec3& inertia_kgm2) {
    return moment_fb_Nm + inertia_kgm2.cwiseProduct(v_radps2 - xdot_radps2);
  }

  const IndiStatus& status() const { return status_; }
  const IndiParams& params() const { return params_; }

 private:
  Vec3 actuator_moment(const RotorVector& rotor_rpm) const {
    return airframe_.wrench(rotor_rpm).tail<3>();  // Eq. 7, healthy effectiveness
  }

  IndiParams params_;
  Vec3 inertia_;
  model::Airframe airframe_;
  double motor_gain_;
  RotorVector actuator_decay_;       // exp(-omega_0 dt) per rotor: exact ZOH step of Eq. 5
  SecondOrderFilter gyro_filter_;    // C(s) on the gyro rates
  SecondOrderFilter moment_filter_;  // the same C(s) on the actuator moment
  RotorVector actuator_rpm_;
  Vec3 moment_applied_ = Vec3::Zero();
  IndiStatus status_;
};

}  // namespace rotorftc::control
