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

#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

enum class AntiWindup {
  kNone,
  kConditional,      // stop integrating an axis while its output is limited and e pushes outward
  kBackCalculation,  // int' = Ki e + k_aw (a_achievable - a_d)   (Astrom and Hagglund)
};

struct PositionPidParams {
  Vec3 kp_1ps2{5.0, 5.0, 12.0};             // Kp per axis (NED x, y, z)
  Vec3 ki_1ps3{2.0, 2.0, 8.0};              // Ki
  Vec3 kd_1ps{4.0, 4.0, 7.0};               // Kd
  Vec3 integral_limit_mps2{3.0, 3.0, 4.0};  // |Ki int(e)| per axis
  AntiWindup anti_windup = AntiWindup::kBackCalculation;
  double back_calculation_gain_1ps = 2.0;  // k_aw
  bool velocity_feedforward = true;        // Kd (v_ref - v); false: -Kd v only
  bool drag_feedforward = false;           // add (k/m) v from the vehicle model to a_d
  double tilt_max_rad = 0.6;               // limit on the angle between thrust and vertical
  double thrust_min_N = 0.5;               // Eq. 9 lower bound (kept > 0 for the inversion)
  double thrust_max_fraction = 1.0;        // of 4 b Omega_max^2 (Eq. 9)
  double min_vertical_accel_mps2 = 1.0;    // thrust's vertical part never below this (g - zdd)
  // Under the thrust limit this much horizontal acceleration keeps priority over the vertical
  // demand; the vertical demand comes next and the rest of the horizontal last.
  double horizontal_priority_accel_mps2 = 1.0;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = PositionPidParams;
    v.vec3("kp_1ps2", &P::kp_1ps2, "1/s^2", Range::closed_open(0, 1e4),
           "position PID Kp per axis (NED x, y, z; Eq. 26)");
    v.vec3("ki_1ps3", &P::ki_1ps3, "1/s^3", Range::closed_open(0, 1e4), "position PID Ki");
    v.vec3("kd_1ps", &P::kd_1ps, "1/s", Range::closed_open(0, 1e4),
           "position PID Kd (on the measurement)");
    v.vec3("integral_limit_mps2", &P::integral_limit_mps2, "m/s^2", Range::closed_open(0, 1e4),
           "limit of |Ki int(e)| per axis");
    v.enumeration("anti_windup", &P::anti_windup,
                  {{"none", AntiWindup::kNone},
                   {"conditional", AntiWindup::kConditional},
                   {"back_calculation", AntiWindup::kBackCalculation}},
                  "integral anti-windup (Fig. 5)");
    v.number("back_calculation_gain_1ps", &P::back_calculation_gain_1ps, "1/s",
             Range::closed_open(0, 1e4), "back-calculation gain k_aw");
    v.boolean("velocity_feedforward", &P::velocity_feedforward,
              "Kd acts on v_ref - v (else on -v only)");
    v.boolean("drag_feedforward", &P::drag_feedforward, "add the model's drag (k/m) v to a_d");
    v.number("tilt_max_rad", &P::tilt_max_rad, "rad", Range::open(0, 0.5 * kPi),
             "tilt limit of the thrust vector");
    v.number("thrust_min_N", &P::thrust_min_N, "N", Range::open(0, 1e5),
             "lower thrust limit, below the maximum thrust");
    v.number("thrust_max_fraction", &P::thrust_max_fraction, "", Range::open_closed(0, 1),
             "upper thrust limit, fraction of the rotors' maximum thrust (Eq. 9)");
    v.number("min_vertical_accel_mps2", &P::min_vertical_accel_mps2, "m/s^2", Range::open(0, 100),
             "the thrust's vertical part never asks for less than this (g - zdd)");
    v.number("horizontal_priority_accel_mps2", &P::horizontal_priority_accel_mps2, "m/s^2",
             Range::closed_open(0, 100),
             "under the thrust limit, this much horizontal acceleration keeps priority over the "
             "vertical demand");
  }
  void validate() const { param::check_fields(*this); }
};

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
