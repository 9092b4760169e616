#pragma once
// The whole controller of Sec. 3 (Fig. 2): position PID -> attitude -> robust MRAC pseudo-control
// on INDI -> moment limits -> mixer -> rotor speed limits. All loops run at one rate.
#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/attitude_controller.hpp"
#include "rotorftc/control/indi.hpp"
#include "rotorftc/control/mrac.hpp"
#include "rotorftc/control/position_pid.hpp"
#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control {

struct ControllerParams {
  double rate_hz = 500.0;  // every loop, position included, runs at this rate
  PositionPidParams position;
  AttitudeParams attitude;
  IndiParams indi;
  MracParams mrac;
  AllocationParams allocation;
  // Allocation -> position loop: the thrust that fits with the moments (low-passed over
  // thrust_available_filter_s) is the position loop's thrust limit at the next step, so that it
  // sets the thrust direction and stops its integrator for the thrust the rotors can give (a
  // weakened rotor at its limit lowers it below Eq. 9). While that limit is active allocation is
  // asked for the Eq. 9 maximum, which it shifts down to what fits: the limiting rotor stays
  // pinned at its maximum instead of leaving thrust unused to the noise on the estimate.
  bool thrust_limit_from_allocation = true;
  double thrust_available_filter_s = 0.05;

  double dt_s() const { return 1.0 / rate_hz; }
  /// Throws std::invalid_argument "key = value: expected ...".
  void validate() const;
};

struct ControllerInput {
  double t_s = 0.0;
  Vec3 p_W_m = Vec3::Zero();          // position, NED
  Vec3 v_W_mps = Vec3::Zero();        // velocity, NED
  Vec3 euler_rad = Vec3::Zero();      // [phi, theta, psi] (true attitude)
  Vec3 gyro_B_radps = Vec3::Zero();   // measured body rates (noisy)
  Vec4 rotor_speed_rpm = Vec4::Zero();// measured rotor speeds, used only if has_rotor_speed
  bool has_rotor_speed = false;
};

/// Everything a user may want to log, one controller step.
struct ControllerStatus {
  double t_s = 0.0;
  bool input_valid = true;              // false: non-finite input, previous command held
  Vec3 p_ref_W_m = Vec3::Zero();
  Vec3 v_ref_W_mps = Vec3::Zero();
  Vec3 a_ref_W_mps2 = Vec3::Zero();
  Vec3 position_error_m = Vec3::Zero();
  Vec3 position_integral_mps2 = Vec3::Zero();
  Vec3 accel_cmd_mps2 = Vec3::Zero();   // a_d after tilt/thrust limits
  Vec3 euler_cmd_rad = Vec3::Zero();
  Vec3 euler_rate_cmd_radps = Vec3::Zero();
  Vec3 rate_cmd_radps = Vec3::Zero();   // R
  Vec3 xm_radps = Vec3::Zero();         // reference model
  Vec3 xhat_radps = Vec3::Zero();       // predictor
  Vec3 xdot_f_radps2 = Vec3::Zero();    // filtered angular acceleration
  Vec3 v_radps2 = Vec3::Zero();         // pseudo-control
  Vec3 u_ad_radps2 = Vec3::Zero();
  Vec3 theta_hat_1ps = Vec3::Zero();
  Vec3 sigma_hat_radps2 = Vec3::Zero();
  Vec3 omega_hat = Vec3::Ones();        // scalar mode: one value repeated
  Vec3 moment_indi_Nm = Vec3::Zero();   // Eq. 18 before limits
  double thrust_cmd_N = 0.0;            // after limits
  Vec3 moment_cmd_Nm = Vec3::Zero();    // after limits (Eq. 10)
  Vec4 rotor_cmd_rpm = Vec4::Zero();
  bool tilt_limited = false;
  bool thrust_limited = false;
  bool moment_limited = false;
  bool rotor_saturated = false;
};

class CascadeController {
 public:
  /// `vehicle` is the controller's model of the vehicle. Throws std::invalid_argument.
  CascadeController(const model::VehicleParams& vehicle, const ControllerParams& params);

  /// Start at rest-like conditions: integrators zero, filters steady at the input's rates,
  /// actuator model at the given speeds (hover speed if the input has none).
  void reset(const ControllerInput& in);

  /// One controller step (call every dt_s). Returns rotor speed commands (rpm). Never throws,
  /// allocates nothing.
  Vec4 update(const ControllerInput& in, const TrajectoryPoint& ref);

  const ControllerStatus& status() const { return status_; }
  const ControllerParams& params() const { return params_; }
  double dt_s() const { return dt_s_; }

 private:
  ControllerParams params_;
  double dt_s_;
  double hover_rpm_;
  PositionPid position_;
  AttitudeController attitude_;
  RobustMrac mrac_;
  IndiRateController indi_;
  Allocator allocator_;
  Vec4 last_cmd_rpm_;
  double thrust_available_N_;
  double thrust_filter_alpha_;
  ControllerStatus status_;
};

}  // namespace rotorftc::control
