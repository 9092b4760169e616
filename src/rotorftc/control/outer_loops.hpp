#pragma once
// The parts every cascade-type controller shares (indi_mrac and indi, ndi, pid): the rate all
// loops run at, the position loop, allocation, the allocation -> position thrust feedback, holding
// the last command on non-finite input, and the 13 leading telemetry columns. A controller is an
// attitude loop and a rate (inner) loop between OuterLoops::position() and ::allocate():
//
//   if (!outer_.accept(in)) return outer_.last_cmd();        // hold on non-finite input
//   const PositionSetpoint sp = outer_.position(in);          // position loop, Eq. 26-27
//   const Vec3 R = <attitude loop>(in, sp);                   // body-rate command
//   const Vec3 M = <rate loop>(in, R);                        // moment command
//   const RotorVector& cmd = outer_.allocate(sp, M, yaw_error, R);
//   <rate loop>.commit(outer_.allocation().status());         // anti-windup, actuator model
//
// The keys are `controller.*` (CascadeParams): the cascade's gains, which ndi and pid reuse for
// their position loop and allocation (ftc_indi has its own under controller.ftc.*).
#include <initializer_list>
#include <string>
#include <vector>

#include "rotorftc/control/params.hpp"
#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/attitude_controller.hpp"
#include "rotorftc/control/available_thrust.hpp"
#include "rotorftc/control/controller.hpp"
#include "rotorftc/control/detail/cascade_telemetry.hpp"
#include "rotorftc/control/indi.hpp"
#include "rotorftc/control/mrac.hpp"
#include "rotorftc/control/position_pid.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control {

/// The shared outer loops of a cascade-type controller (see the top of this file).
class OuterLoops {
 public:
  /// `vehicle` is the controller's model; `outer` has been validated.
  OuterLoops(const model::VehicleParams& vehicle, const CascadeParams& outer);

  /// Start: position loop and thrust feedback reset, the last command the observed rotor
  /// speeds (hover when not measured). Returns those speeds (the inner loop's start).
  const RotorVector& reset(const ControllerObservation& obs);
  /// Every value the controller reads is finite; false: the controller holds last_cmd() and
  /// leaves its state untouched.
  bool accept(const ControllerObservation& in) {
    input_valid_ = observation_finite(in);
    return input_valid_;
  }
  /// The position loop under the available thrust of the last allocation.
  PositionSetpoint position(const ControllerObservation& in) {
    p_ref_W_m_ = in.ref.p_W_m;
    return position_.update(in.p_W_m, in.v_W_mps, in.ref, thrust_available_.limit_N());
  }
  /// Allocation of the setpoint's thrust (the Eq. 9 maximum while the position loop sits at
  /// the available thrust) with the moment M; feeds the available thrust back; the command.
  const RotorVector& allocate(const PositionSetpoint& sp, const Vec3& M, double yaw_error_rad,
                              const Vec3& rate_cmd_radps) {
    const double thrust = AvailableThrust::thrust_command_N(position_, sp.thrust_N);
    last_cmd_rpm_ = allocator_.allocate(thrust, M, yaw_error_rad);
    thrust_available_.update(allocator_.status().thrust_available_N);
    euler_cmd_rad_ = sp.euler_cmd_rad;
    rate_cmd_radps_ = rate_cmd_radps;
    return last_cmd_rpm_;
  }

  const RotorVector& last_cmd() const { return last_cmd_rpm_; }
  bool input_valid() const { return input_valid_; }
  double dt_s() const { return dt_s_; }
  int n_rotors() const { return allocator_.airframe().n_rotors(); }
  const Vec3& euler_cmd_rad() const { return euler_cmd_rad_; }
  const PositionPid& position_loop() const { return position_; }
  const Allocator& allocation() const { return allocator_; }
  const CascadeParams& params() const { return params_; }

  /// The 13 leading telemetry names, then the controller's own.
  static std::vector<std::string> telemetry_names(std::initializer_list<const char*> own);
  /// Writes the 13 leading values; the controller writes its own after them.
  void put_telemetry(detail::TelemetryWriter& w) const {
    detail::put_cascade_telemetry(w, p_ref_W_m_, euler_cmd_rad_, rate_cmd_radps_,
                                  allocator_.status().wrench_limited);
  }

 private:
  CascadeParams params_;
  double dt_s_;
  PositionPid position_;
  Allocator allocator_;
  AvailableThrust thrust_available_;
  RotorVector hover_rpm_;
  RotorVector last_cmd_rpm_;
  bool input_valid_ = true;
  Vec3 p_ref_W_m_ = Vec3::Zero();
  Vec3 euler_cmd_rad_ = Vec3::Zero();
  Vec3 rate_cmd_radps_ = Vec3::Zero();
};

}  // namespace rotorftc::control
