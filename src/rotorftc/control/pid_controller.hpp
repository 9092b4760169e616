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

struct QuaternionAttitudeParams {
  Vec3 gain_1ps{6.5, 6.5, 2.8};             // PX4 MC_ROLL_P, MC_PITCH_P, MC_YAW_P
  double yaw_weight = 0.4;                  // PX4 MC_YAW_WEIGHT
  Vec3 rate_limit_radps{3.84, 3.84, 3.49};  // PX4 MC_ROLLRATE_MAX, _PITCHRATE_MAX, _YAWRATE_MAX
  bool yaw_rate_feedforward = true;         // the reference's yaw rate about the world z axis

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = QuaternionAttitudeParams;
    v.vec3("gain_1ps", &P::gain_1ps, "1/s", Range::closed_open(0, 1e3),
           "P gains on the quaternion attitude error (roll, pitch, yaw)");
    v.number("yaw_weight", &P::yaw_weight, "", Range::closed(0, 1),
             "share of the yaw error mixed into the reduced (roll/pitch first) attitude command");
    v.vec3("rate_limit_radps", &P::rate_limit_radps, "rad/s", Range::open(0, 100),
           "body-rate set-point limits");
    v.boolean("yaw_rate_feedforward", &P::yaw_rate_feedforward,
              "add the reference yaw rate (about the world z axis) to the rate set-point");
  }
};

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

struct RatePidParams {
  Vec3 kp_1ps{30.0, 30.0, 8.0};
  Vec3 ki_1ps2{200.0, 200.0, 8.0};
  Vec3 kd{0.15, 0.15, 0.0};
  Vec3 kff_1ps{0.0, 0.0, 0.0};
  Vec3 integral_limit_radps2{60.0, 60.0, 5.0};
  double i_factor_rate_radps = 6.981;  // PX4: 400 deg/s
  SecondOrderFilterParams dterm_filter{188.5, 0.707};

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = RatePidParams;
    v.vec3("kp_1ps", &P::kp_1ps, "1/s", Range::closed_open(0, 1e4),
           "rate P gain (moment = J x gain x error)");
    v.vec3("ki_1ps2", &P::ki_1ps2, "1/s^2", Range::closed_open(0, 1e5), "rate I gain");
    v.vec3("kd", &P::kd, "", Range::closed_open(0, 100),
           "rate D gain on the measured angular acceleration");
    v.vec3("kff_1ps", &P::kff_1ps, "1/s", Range::closed_open(0, 1e4),
           "feed-forward gain on the rate set-point");
    v.vec3("integral_limit_radps2", &P::integral_limit_radps2, "rad/s^2",
           Range::closed_open(0, 1e5), "limit of the integrator per axis (times J: N m)");
    v.number("i_factor_rate_radps", &P::i_factor_rate_radps, "rad/s", Range::open(0, 1e3),
             "rate error at which the I gain falls to zero (PX4's I-term attenuation)");
    v.section("dterm_filter", &P::dterm_filter);
  }
  void validate(double dt_s) const;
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

struct PidParams {
  QuaternionAttitudeParams attitude;
  RatePidParams rate;

  template <class V>
  static void fields(V& v) {
    v.section("attitude", &PidParams::attitude);
    v.section("rate", &PidParams::rate);
  }
  void validate(double dt_s) const;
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
