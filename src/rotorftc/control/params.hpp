#pragma once
// The parameters of the cascade-type controllers (indi_mrac, indi, ndi, pid) and of their parts,
// each with its keys in fields(): what a scenario holds of them (scenario.hpp includes this, not
// the controllers). The classes they configure are declared in their own headers.
#include <limits>

#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct SecondOrderFilterParams {
  double natural_freq_radps = 50.0;  // omega_n (Eq. 17)
  double damping = 0.55;             // zeta (Eq. 17)

  template <class V>
  static void fields(V& v) {
    v.number("natural_freq_radps", &SecondOrderFilterParams::natural_freq_radps, "rad/s",
             param::Range::open(0, 1e4),
             "omega_n of C(s) (Eq. 17); below the Nyquist rate pi / dt");
    v.number("damping", &SecondOrderFilterParams::damping, "", param::Range::open(0, 10),
             "zeta of C(s) (Eq. 17)");
  }
  /// Field ranges plus omega_n dt < pi (dt_s is the discretisation step). Throws
  /// std::invalid_argument "key = value: expected ...".
  void validate(double dt_s) const;
};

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

struct AttitudeParams {
  Vec3 gain_1ps{7.0, 7.0, 3.0};          // roll, pitch, yaw P gains (1/s)
  Vec3 rate_limit_radps{3.0, 3.0, 1.5};  // |p|, |q|, |r| command limits
  bool euler_rate_feedforward = true;    // add the commanded Euler rates

  template <class V>
  static void fields(V& v) {
    v.vec3("gain_1ps", &AttitudeParams::gain_1ps, "1/s", param::Range::closed_open(0, 1e3),
           "Euler-angle P gains (roll, pitch, yaw)");
    v.vec3("rate_limit_radps", &AttitudeParams::rate_limit_radps, "rad/s",
           param::Range::open(0, 100), "body-rate command limits");
    v.boolean("euler_rate_feedforward", &AttitudeParams::euler_rate_feedforward,
              "add the commanded Euler rates");
  }
  void validate() const { param::check_fields(*this); }
};

enum class IndiFeedback {
  kCommandedMoment,   // paper: U_fb = U_c(k-1)
  kFilteredActuator,  // Smeur et al.: U_fb = C(s) [moment of the actuator state]
};

struct IndiParams {
  IndiFeedback feedback = IndiFeedback::kFilteredActuator;
  SecondOrderFilterParams filter;        // C(s), Eq. 17
  bool use_measured_rotor_speed = true;  // kFilteredActuator: prefer measured speeds when given

  template <class V>
  static void fields(V& v) {
    v.enumeration("feedback", &IndiParams::feedback,
                  {{"commanded_moment", IndiFeedback::kCommandedMoment},
                   {"filtered_actuator", IndiFeedback::kFilteredActuator}},
                  "U_fb in Eq. 18: previous commanded moment (paper) or filtered actuator moment "
                  "(Smeur et al.)");
    v.section("filter", &IndiParams::filter);
    v.boolean(
        "use_measured_rotor_speed", &IndiParams::use_measured_rotor_speed,
        "filtered_actuator: use measured rotor speeds when rotor telemetry is fitted (sensors.rotor_speed.rate_hz > 0)");
  }
  void validate(double dt_s) const;
};

enum class OmegaMode {
  kScalar,   // the paper: one omega for all three axes
  kPerAxis,  // diag(omega_p, omega_q, omega_r)
};

struct MracParams {
  bool enabled = true;  // false: "INDI alone", v = A_m x + k_g R with estimates frozen
  OmegaMode omega_mode = OmegaMode::kScalar;
  Vec3 reference_poles_radps{30.0, 30.0, 8.0};  // a in A_m = -diag(a)
  Vec3 lyapunov_q{1.0, 1.0, 1.0};               // Q = diag(q)
  double gamma_theta = 50.0;                    // adaptation gains (Eq. 23)
  double gamma_sigma = 200.0;
  double gamma_omega = 0.0;
  double theta_max_1ps = 5.0;      // |theta_hat| <= theta_max (rad/s^2 per rad/s)
  double sigma_max_radps2 = 50.0;  // |sigma_hat| <= sigma_max
  double omega_min = 0.5;          // omega_L
  double omega_max = 2.0;          // omega_U
  double omega_init = 1.0;
  double projection_tolerance = 0.1;  // eps in Eq. 24

  template <class V>
  static void fields(V& v) {
    using param::Range;
    v.boolean("enabled", &MracParams::enabled,
              "robust MRAC on (false: INDI alone, v = A_m x + k_g R)");
    v.enumeration("omega_mode", &MracParams::omega_mode,
                  {{"scalar", OmegaMode::kScalar}, {"per_axis", OmegaMode::kPerAxis}},
                  "omega estimate: the paper's scalar or per axis");
    v.vec3("reference_poles_radps", &MracParams::reference_poles_radps, "rad/s",
           Range::open(0, 1e3), "a in A_m = -diag(a) (Eq. 20); a dt < 1");
    v.vec3("lyapunov_q", &MracParams::lyapunov_q, "", Range::open(0, 1e6),
           "Q = diag(q) in A_m^T P + P A_m = -Q");
    v.number("gamma_theta", &MracParams::gamma_theta, "", Range::closed_open(0, 1e9),
             "adaptation gain of theta_hat (Eq. 23)");
    v.number("gamma_sigma", &MracParams::gamma_sigma, "", Range::closed_open(0, 1e9),
             "adaptation gain of sigma_hat");
    v.number("gamma_omega", &MracParams::gamma_omega, "", Range::closed_open(0, 1e9),
             "adaptation gain of omega_hat");
    v.number("theta_max_1ps", &MracParams::theta_max_1ps, "1/s", Range::open(0, 1e6),
             "projection bound of theta_hat (rad/s^2 per rad/s)");
    v.number("sigma_max_radps2", &MracParams::sigma_max_radps2, "rad/s^2", Range::open(0, 1e6),
             "projection bound of sigma_hat");
    // omega_hat, the control effectiveness estimate, is a pure number: unit 1 everywhere (keys,
    // log columns omega_hat_*, figures).
    v.number("omega_min", &MracParams::omega_min, "1", Range::open(0, 1e3),
             "omega_L, lower bound of omega_hat (the sign of omega is known)");
    v.number("omega_max", &MracParams::omega_max, "1", Range::open(0, 1e3),
             "omega_U, upper bound of omega_hat, above omega_min");
    v.number("omega_init", &MracParams::omega_init, "1", Range::open(0, 1e3),
             "initial omega_hat, in [omega_min, omega_max]");
    v.number("projection_tolerance", &MracParams::projection_tolerance, "", Range::open(0, 1e3),
             "epsilon of Eq. 24");
  }
  /// Field ranges plus a dt < 1, omega_min < omega_max, omega_init in between.
  void validate(double dt_s) const;
};

enum class AllocationMode { kClamp, kThrustLast, kYawLast };

struct AllocationParams {
  AllocationMode mode = AllocationMode::kThrustLast;
  double yaw_error_budget_rad = 0.15;  // kYawLast: yaw error at which yaw takes full priority

  template <class V>
  static void fields(V& v) {
    v.enumeration("mode", &AllocationParams::mode,
                  {{"clamp", AllocationMode::kClamp},
                   {"thrust_last", AllocationMode::kThrustLast},
                   {"yaw_last", AllocationMode::kYawLast}},
                  "what gives way when the rotors saturate: clamp each rotor (the paper), thrust "
                  "last, or yaw last");
    v.number("yaw_error_budget_rad", &AllocationParams::yaw_error_budget_rad, "rad",
             param::Range::open_closed(0, kPi),
             "yaw_last: yaw error at which yaw takes full priority again");
  }
  void validate() const { param::check_fields(*this); }
};

struct CascadeParams {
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

  template <class V>
  static void fields(V& v) {
    using P = CascadeParams;
    v.number("rate_hz", &P::rate_hz, "Hz", param::Range::closed(10, 1e5),
             "rate of every controller loop (1 / (rate dt) must be an integer)");
    v.section("position", &P::position);
    v.section("attitude", &P::attitude);
    v.section("indi", &P::indi);
    v.section("mrac", &P::mrac);
    v.section("allocation", &P::allocation);
    v.boolean("thrust_limit_from_allocation", &P::thrust_limit_from_allocation,
              "the thrust that fits with the last moments limits the next step's thrust");
    v.number("thrust_available_filter_s", &P::thrust_available_filter_s, "s",
             param::Range::closed_open(0, 100),
             "low-pass time constant of the available-thrust estimate fed to the position loop");
  }

  double dt_s() const { return 1.0 / rate_hz; }
  /// Throws std::invalid_argument "key = value: expected ..." with the key below `controller.`.
  void validate() const;
};

struct NdiParams {
  Vec3 rate_gain_1ps{30.0, 30.0, 8.0};  // K in nu = K (R - omega)
  Vec3 rate_integral_gain_1ps2{0.0, 0.0, 0.0};
  Vec3 rate_integral_limit_radps2{60.0, 60.0, 10.0};
  bool gyroscopic = true;       // omega x H of the spinning rotors
  bool rotational_drag = true;  // k_rot omega|omega| of the model
  bool use_measured_rotor_speed = true;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = NdiParams;
    v.vec3("rate_gain_1ps", &P::rate_gain_1ps, "1/s", Range::open(0, 1e3),
           "K in nu = K (R - omega): the rate-loop poles (INDI's MRAC reference poles)");
    v.vec3("rate_integral_gain_1ps2", &P::rate_integral_gain_1ps2, "1/s^2",
           Range::closed_open(0, 1e5),
           "Ki of an optional integral of the rate error (0: pure NDI)");
    v.vec3("rate_integral_limit_radps2", &P::rate_integral_limit_radps2, "rad/s^2",
           Range::closed_open(0, 1e5), "limit of |Ki int(R - omega)| per axis");
    v.boolean("gyroscopic", &P::gyroscopic,
              "invert the rotors' gyroscopic moment omega x H (J_T of the model)");
    v.boolean("rotational_drag", &P::rotational_drag,
              "invert the model's rotational drag k omega|omega|");
    v.boolean("use_measured_rotor_speed", &P::use_measured_rotor_speed,
              "H from measured rotor speeds when rotor telemetry is fitted "
              "(sensors.rotor_speed.rate_hz > 0; else the rotor model)");
  }
  /// Field ranges plus K dt < 1 (the rate loop must be slower than the controller).
  void validate(double dt_s) const;
};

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

}  // namespace rotorftc::control
