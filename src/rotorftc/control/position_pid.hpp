#pragma once
// Position loop (Eq. 26-27): PID per axis with the derivative on the measurement, anti-windup on
// the integral (Fig. 5, ref. [29]), then the exact inversion of Eq. 1 from the desired
// acceleration to thrust and roll/pitch commands (docs/controller.md; replaces the garbled Eq. 28),
// with tilt and thrust limits (Eq. 9).
//
//   a_d = a_ref + Kp e + Ki int(e) + Kd (v_ref - v),   e = p_ref - p   (NED, per axis)
//
// The D term acts on the measured velocity v, the derivative of the measured position; the
// reference velocity enters as a feedforward from the trajectory (exact, not differenced). A step
// in p_ref therefore never kicks the D term (derivative on measurement), and on a smooth
// trajectory Kd (v_ref - v) is exactly Kd de/dt, which keeps the error dynamics of Eq. 26.
#include <limits>

#include "rotorftc/control/params.hpp"
#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

/// Thrust (N) and roll, pitch (rad) that produce a given acceleration at a given yaw.
struct ThrustAttitude {
  double thrust_N = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

/// Exact inversion of Eq. 1 without drag: with A = -m xdd/T, B = -m ydd/T, C = m (g - zdd)/T and
/// T = m sqrt(xdd^2 + ydd^2 + (zdd - g)^2): phi = asin(A spsi - B cpsi),
/// theta = atan2(A cpsi + B spsi, C). Needs g - zdd > 0 (the thrust points up).
ThrustAttitude invert_thrust_attitude(const Vec3& a_W_mps2, double sin_yaw, double cos_yaw,
                                      double mass_kg, double gravity_mps2);

struct PositionSetpoint {
  double thrust_N = 0.0;
  Vec3 euler_cmd_rad = Vec3::Zero();        // [phi_c, theta_c, psi_c]
  Vec3 euler_rate_ff_radps = Vec3::Zero();  // [0, 0, psi_c rate]
};

struct PositionStatus {
  Vec3 error_m = Vec3::Zero();                // p_ref - p
  Vec3 integral_mps2 = Vec3::Zero();          // Ki int(e) (acceleration units)
  Vec3 accel_desired_mps2 = Vec3::Zero();     // a_d before limits
  Vec3 accel_achievable_mps2 = Vec3::Zero();  // a_d after the tilt and thrust limits
  double thrust_limit_N = 0.0;                // limit used this step
  bool tilt_limited = false;
  bool thrust_limited = false;
};

class PositionPid {
 public:
  /// `vehicle` supplies m, g, the thrust bound (Eq. 9) and, if wanted, the drag model.
  PositionPid(const PositionPidParams& params, const model::VehicleParams& vehicle, double dt_s);

  void reset(const Vec3& integral_mps2 = Vec3::Zero());

  /// One step: measured position and velocity (NED), reference point. Never throws.
  /// `thrust_available_N` (from allocation, e.g. with a weakened rotor at its limit) lowers the
  /// thrust limit below Eq. 9 for this step.
  PositionSetpoint update(const Vec3& p_W_m, const Vec3& v_W_mps, const TrajectoryPoint& ref,
                          double thrust_available_N = std::numeric_limits<double>::infinity());

  const PositionStatus& status() const { return status_; }
  const PositionPidParams& params() const { return params_; }
  double thrust_max_N() const { return thrust_max_N_; }

 private:
  PositionPidParams params_;
  double dt_s_, mass_kg_, g_, thrust_max_N_, tan_tilt_max_;
  Vec3 drag_per_mass_;
  Vec3 integral_ = Vec3::Zero();
  double yaw_cached_rad_ = 0.0, sin_yaw_ = 0.0, cos_yaw_ = 1.0;
  PositionStatus status_;
};

}  // namespace rotorftc::control
