#pragma once
// The parameters of ftc_indi and of its parts (fault monitor, latency predictor, WLS allocation,
// spinning equilibrium), each with its keys in fields(): what a scenario holds of them
// (scenario.hpp includes this, not the controller). docs/ftc.md describes them.
#include "rotorftc/control/params.hpp"

namespace rotorftc::control::ftc {

/// The model uncertainty the user declares (controller.ftc.uncertainty.*), as relative errors of
/// the controller's model: a residual the declared errors could cause never raises a fault.
struct ModelUncertainty {
  double mass = 0.0;                      // |m_model / m - 1|
  double inertia = 0.0;                   // |I_model / I - 1| (every axis)
  double thrust_coefficient = 0.0;        // |b_model / b - 1|, the same for every rotor
  double rotor_thrust_coefficient = 0.0;  // |b_model,i / b_i - 1|, each rotor on its own
  double com_offset_m = 0.0;              // |x|, |y| of the true CoM in the model's body frame (m)
  double motor_bandwidth = 0.0;           // |omega0_model / omega0 - 1| of the motor model

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = ModelUncertainty;
    v.number("mass", &P::mass, "", Range::closed(0, 1),
             "relative error of the model's mass a residual must exceed to raise a fault");
    v.number("inertia", &P::inertia, "", Range::closed(0, 1),
             "relative error of the model's inertia (every axis)");
    v.number("thrust_coefficient", &P::thrust_coefficient, "", Range::closed(0, 1),
             "relative error of the model's thrust coefficient b, common to every rotor (it "
             "scales the net modelled moment, which is zero in hover)");
    v.number("rotor_thrust_coefficient", &P::rotor_thrust_coefficient, "", Range::closed(0, 1),
             "relative error of each rotor's b on its own, independent between rotors: the "
             "moments' bound sums every rotor's share, which does not cancel in hover (a 10 % "
             "weak rotor looks like a 10 % loss)");
    v.number("com_offset_m", &P::com_offset_m, "m", Range::closed(0, 0.5),
             "how far the true centre of mass may lie from the model's, along body x and along "
             "y: a roll and pitch moment of up to this times the thrust");
    v.number("motor_bandwidth", &P::motor_bandwidth, "", Range::closed(0, 1),
             "relative error of the model's motor bandwidth: where the rotor speeds are the "
             "controller's own first-order model (no telemetry), a speed changing at dOmega^2/dt "
             "is off by up to this times dOmega^2/dt / bandwidth");
  }
};

struct FaultMonitorParams {
  SecondOrderFilterParams filter;      // C(s): 50 rad/s, 0.55 (the INDI filter)
  double detection_threshold = 0.15;   // apparent loss (of effectiveness) that raises a fault
  double explained_min = 0.8;          // fraction of |r|^2 the isolated rotor must explain
  double residual_floor_radps2 = 3.0;  // |r| below this never raises a fault
  int persistence = 3;                 // consecutive samples with the same rotor
  double min_speed_fraction = 0.2;     // rotor observable above this fraction of max speed
  double estimation_time_constant_s = 0.02;
  double thrust_weight = 0.1;    // weight of the accelerometer residual (vs rad/s^2)
  double lost_threshold = 0.05;  // e_hat below this: rotor lost
  // Hysteresis of the stop: a rotor stopped for an estimate below lost_threshold is used again
  // only once its estimate exceeds restart_threshold (0, or anything below lost_threshold:
  // lost_threshold, no hysteresis).
  double restart_threshold = 0.0;
  int max_faults = 2;            // rotors that can be isolated (1 or 2)
  bool pair_hypotheses = true;   // also fit pairs when no single rotor explains r
  // Revision: an isolated rotor whose estimate, while it is observable, stays at or above
  // clear_effectiveness for clear_time_s is cleared (the fault healed, or the evidence that
  // isolated it has reversed): taken off the isolated list with its estimate back at 1.
  // 0: an isolation is final.
  double clear_effectiveness = 0.0;
  double clear_time_s = 0.5;
  // The single-rotor test per hypothesis: a candidate rotor is raised when its fitted loss
  // exceeds what the declared uncertainty and the floor can cause along its own signature,
  // instead of when |r| exceeds the floor plus the norm of the whole bound.
  bool hypothesis_bound = false;
  // Moment effectiveness adaptation (adaptive INDI, after Smeur et al. 2016): per axis, the
  // scale k of the rotors' modelled angular acceleration I^-1 B_M diag(e_hat) w, fitted by
  // exponentially weighted least squares on the high-passed (bias-free) filtered signals
  // wdot_f - I^-1 d_f = k x_f. It absorbs an inertia or thrust-coefficient error of the model.
  ModelUncertainty uncertainty;  // not a key here: controller.ftc.uncertainty
  bool adapt_moment = false;
  double adapt_time_constant_s = 1.0;        // of the weighted sums
  double adapt_highpass_s = 0.2;             // time constant of the high-pass on both signals
  double adapt_min_excitation_radps2 = 1.0;  // RMS of the high-passed x below this: k held
  double adapt_hold_s = 0.3;                 // sums frozen this long after a detection
  double adapt_min = 0.5, adapt_max = 2.0;   // range of k
  // Largest rate of change of k (1/s; 0: none). A fault's first milliseconds, before any
  // detection can freeze the fit, otherwise move k from its learned value to either bound.
  double adapt_rate_limit_1ps = 0.0;
  // Collective thrust effectiveness: the scale k_T of the rotors' modelled specific force
  // B_T diag(e_hat) w / m that the accelerometer measures, k_T = (b / b_model)(m_model / m):
  // the mass and the thrust coefficient together. Exponentially weighted least squares on the
  // filtered (not high-passed: the steady deficit is what matters) signals, frozen with the
  // moment fit (adapt_hold_s).
  bool adapt_thrust = false;
  double adapt_thrust_time_constant_s = 10.0;
  double adapt_thrust_min = 0.5, adapt_thrust_max = 1.5;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = FaultMonitorParams;
    v.section("filter", &P::filter);
    v.number("detection_threshold", &P::detection_threshold, "", Range::open(0, 1),
             "apparent loss of effectiveness that raises a fault");
    v.number("explained_min", &P::explained_min, "", Range::open_closed(0, 1),
             "fraction of the squared residual the isolated rotor must explain");
    v.number("residual_floor_radps2", &P::residual_floor_radps2, "rad/s^2",
             Range::closed_open(0, param::kInf), "a residual below this never raises a fault");
    v.integer("persistence", &P::persistence, "samples", Range::closed(1, 1000),
              "consecutive samples that must blame the same rotor");
    v.number("min_speed_fraction", &P::min_speed_fraction, "", Range::closed_open(0, 1),
             "a rotor's loss is estimated only above this fraction of its maximum speed");
    v.number("estimation_time_constant_s", &P::estimation_time_constant_s, "s", Range::open(0, 100),
             "time constant of the effectiveness estimate (at least one control step)");
    v.number("thrust_weight", &P::thrust_weight, "", Range::closed_open(0, 1e3),
             "weight of the accelerometer (thrust) residual against the moment residual");
    v.number("lost_threshold", &P::lost_threshold, "", Range::closed_open(0, 0.5),
             "an estimated effectiveness below this counts as a lost rotor");
    v.number("restart_threshold", &P::restart_threshold, "", Range::closed_open(0, 1),
             "a rotor stopped as lost is used again only above this estimate (hysteresis; "
             "below lost_threshold: lost_threshold)");
    v.integer("max_faults", &P::max_faults, "", Range::closed(1, 2),
              "rotors that can be isolated (1 or 2)");
    v.boolean("pair_hypotheses", &P::pair_hypotheses,
              "fit pairs of rotors when no single rotor explains the residual");
    v.number("clear_effectiveness", &P::clear_effectiveness, "", Range::closed(0, 1),
             "an isolated rotor whose estimate stays at or above this for clear_time_s while it "
             "is observable is cleared (healed, or wrongly isolated); 0: isolation is final");
    v.number("clear_time_s", &P::clear_time_s, "s", Range::open(0, 1e3),
             "how long the estimate must stay at or above clear_effectiveness");
    v.boolean("hypothesis_bound", &P::hypothesis_bound,
              "raise a single-rotor fault when its fitted loss exceeds what the declared "
              "uncertainty and the floor can cause along that rotor's signature (instead of |r| "
              "above the floor plus the whole bound)");
    v.boolean("adapt_moment", &P::adapt_moment,
              "learn a per-axis scale of the modelled rotor moments (inertia and thrust "
              "coefficient error) from the high-passed angular acceleration");
    v.number("adapt_time_constant_s", &P::adapt_time_constant_s, "s", Range::open(0, 1e3),
             "time constant of the moment-scale least squares");
    v.number("adapt_highpass_s", &P::adapt_highpass_s, "s", Range::open(0, 1e3),
             "time constant of the high-pass on the signals the moment scale is fitted to");
    v.number("adapt_min_excitation_radps2", &P::adapt_min_excitation_radps2, "rad/s^2",
             Range::open(0, param::kInf),
             "RMS of the high-passed modelled rotor acceleration below which the scale is held");
    v.number("adapt_hold_s", &P::adapt_hold_s, "s", Range::closed_open(0, 1e3),
             "the moment-scale fit is frozen this long after a fault is suspected or isolated");
    v.number("adapt_min", &P::adapt_min, "", Range::open_closed(0, 1), "smallest moment scale");
    v.number("adapt_max", &P::adapt_max, "", Range::closed_open(1, 100), "largest moment scale");
    v.number("adapt_rate_limit_1ps", &P::adapt_rate_limit_1ps, "1/s", Range::closed_open(0, 1e6),
             "largest rate of change of the moment scale (0: none): a fault's first "
             "milliseconds, before a detection freezes the fit, cannot carry the scale far");
    v.boolean("adapt_thrust", &P::adapt_thrust,
              "learn the collective thrust effectiveness k_T = (b / b_model)(m_model / m) from the "
              "accelerometer; the thrust command, its limits, the spinning equilibrium and the "
              "ACAI use it");
    v.number("adapt_thrust_time_constant_s", &P::adapt_thrust_time_constant_s, "s",
             Range::open(0, 1e3), "time constant of the collective thrust fit");
    v.number("adapt_thrust_min", &P::adapt_thrust_min, "", Range::open_closed(0, 1),
             "smallest collective thrust scale");
    v.number("adapt_thrust_max", &P::adapt_thrust_max, "", Range::closed_open(1, 100),
             "largest collective thrust scale");
  }
  /// Field ranges, the filter's omega_n dt < pi and a time constant of at least dt_s.
  void validate(double dt_s) const;
};

/// The loop latencies the controller knows (controller.ftc.latency). They are the controller's
/// belief: the simulated ones are sensors.imu.delay_s, sensors.rotor_speed.delay_s and
/// actuator.delay_s, and may differ (an unknown delay is a latency left at 0 here).
struct LatencyParams {
  double gyro_s = 0.0;         // age of the gyro sample (and the estimator's attitude) on arrival
  double rotor_speed_s = 0.0;  // age of the rotor-speed telemetry on arrival
  double actuator_s = 0.0;     // command to motor (whole control steps, rounded up)
  // The scenario's own latencies instead of the three above (the flight builder copies
  // sensors.imu.delay_s, sensors.rotor_speed.delay_s when telemetry is fitted, actuator.delay_s).
  bool from_scenario = false;
  // How much later than that the gyro may be (an unknown delay up to this): the controller
  // compensates the upper end, gyro_s + gyro_uncertainty_s. Measured (docs/ftc.md 4a):
  // compensating up to 4 ms more than the truth costs a complete loss nothing, compensating
  // 2 ms less crashes a third of them.
  double gyro_uncertainty_s = 0.0;
  // How much further than that the rate loop's prediction reaches while spinning (phase lead
  // for the spinning hover's rate loop only; the fault monitor's signals stay matched at
  // gyro_s + gyro_uncertainty_s). Measured (docs/ftc.md 4a): on randomised vehicles a
  // prediction 2-4 control steps (4-8 ms) past the upper end of the delay keeps the spinning
  // hover's rate loop stable at that upper end (6 ms in campaigns/rotor_loss_robust.yaml); one
  // step (2 ms) leaves some of those flights to the limit cycle.
  double gyro_lead_s = 0.0;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = LatencyParams;
    v.number("gyro_s", &P::gyro_s, "s", Range::closed(0, 0.1),
             "known age of the gyro sample when the controller reads it (sensors.imu.delay_s)");
    v.number("rotor_speed_s", &P::rotor_speed_s, "s", Range::closed(0, 0.1),
             "known age of the rotor-speed telemetry (sensors.rotor_speed.delay_s)");
    v.number("actuator_s", &P::actuator_s, "s", Range::closed(0, 0.1),
             "known command-to-motor latency (actuator.delay_s), rounded up to control steps");
    v.boolean("from_scenario", &P::from_scenario,
              "the controller knows the scenario's latencies: sensors.imu.delay_s, "
              "sensors.rotor_speed.delay_s (telemetry fitted) and actuator.delay_s replace the "
              "three keys above, which must then be 0");
    v.number("gyro_uncertainty_s", &P::gyro_uncertainty_s, "s", Range::closed(0, 0.1),
             "how much later than gyro_s (or the scenario's sensors.imu.delay_s) the gyro may "
             "be; the controller compensates the upper end, gyro_s + this (over-compensating "
             "is benign, under-compensating is not: docs/ftc.md 4a)");
    v.number("gyro_lead_s", &P::gyro_lead_s, "s", Range::closed(0, 0.1),
             "how much further than gyro_s + gyro_uncertainty_s the rate loop's prediction "
             "reaches while spinning (yaw given up): phase lead for the spinning hover's rate "
             "loop only; the fault monitor's signals stay matched at gyro_s + "
             "gyro_uncertainty_s; rounded up to control steps");
  }
  /// The gyro latency the controller compensates: gyro_s plus gyro_uncertainty_s.
  double gyro_compensated_s() const { return gyro_s + gyro_uncertainty_s; }
  /// How far back the rate loop's prediction starts: gyro_compensated_s() plus gyro_lead_s.
  double gyro_predicted_s() const { return gyro_compensated_s() + gyro_lead_s; }
  /// Throws std::invalid_argument ("latency.KEY = value: expected ...") when a latency is more
  /// than LatencyPredictor::kMaxSteps control steps, or is set beside from_scenario.
  void validate(double dt_s) const;
};

struct WlsParams {
  double thrust_weight = 10.0;           // W_v for T/m (per m/s^2)
  Vec3 moment_weights{30.0, 30.0, 0.3};  // W_v for [p', q', r'] (per rad/s^2)
  double regularisation = 1e-4;          // eps on (u - u_pref), normalised units
  int max_iterations = 40;               // active-set iterations (each adds or frees a bound)

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = WlsParams;
    v.number("thrust_weight", &P::thrust_weight, "s^2/m", Range::closed_open(0, 1e6),
             "allocation weight of the thrust row (T/m)");
    v.vec3("moment_weights", &P::moment_weights, "s^2/rad", Range::closed_open(0, 1e6),
           "allocation weights of the roll, pitch and yaw rows (angular accelerations)");
    v.number("regularisation", &P::regularisation, "", Range::open(0, 1),
             "weight eps of the preferred rotor squares (normalised)");
    v.integer("max_iterations", &P::max_iterations, "", Range::closed(1, 1000),
              "active-set iterations of the allocation");
  }
  /// W_v for [T/m, p', q', r'].
  Wrench weights() const {
    return Wrench(thrust_weight, moment_weights[0], moment_weights[1], moment_weights[2]);
  }
  void validate() const { param::check_fields(*this); }
};

struct SpinDesign {
  double opposite_ratio = 0.75;         // rho: opposite rotor square / cross rotor square
  double failed_usable_fraction = 0.9;  // of the failed rotor's max speed (control margin)

  template <class V>
  static void fields(V& v) {
    v.number("opposite_ratio", &SpinDesign::opposite_ratio, "", param::Range::closed(0, 1),
             "spinning hover: opposite rotor's square / the cross rotors' square");
    v.number("failed_usable_fraction", &SpinDesign::failed_usable_fraction, "",
             param::Range::open_closed(0, 1),
             "spinning hover: usable fraction of the failed rotor's maximum speed");
  }
  void validate() const { param::check_fields(*this); }
};

/// Position loop while spinning: the gains of the nominal loop (softer horizontal gains changed
/// the complete-loss recovery by < 10 %), but 1.3 m/s^2 of horizontal acceleration keeps priority
/// over the vertical under the thrust limit (1.0 nominal): after a complete loss the drift of the
/// spin-up is then corrected while the vehicle climbs back (measured, docs/ftc.md).
inline PositionPidParams reduced_position_defaults() {
  PositionPidParams p;
  p.horizontal_priority_accel_mps2 = 1.3;
  return p;
}

/// Position gains with two rotors lost: much more horizontal damping (Kd 12 instead of 4 1/s;
/// settled RMSE 0.9 m at 5, 0.48 at 7, 0.23 at 10, 0.17-0.19 at 12, 0.12-0.13 at 15; docs/ftc.md).
inline PositionPidParams dual_position_defaults() {
  PositionPidParams p;
  p.kd_1ps = Vec3(12.0, 12.0, 7.0);
  return p;
}

struct FtcIndiParams {
  // Not a key: the scenario's controller.rate_hz (the registry copies it), one rate for every
  // controller so that the simulator's decimation stays one setting.
  double rate_hz = 500.0;
  PositionPidParams position;
  PositionPidParams position_reduced = reduced_position_defaults();  // gains while spinning
  double tilt_gain_1ps = 7.0;          // reduced-attitude P gain (rad/s per rad)
  double reduced_tilt_gain_1ps = 7.0;  // ... while spinning (kReducedAttitude)
  // Two rotors lost (e.g. two opposing ones: one moment axis left, the other reached only through
  // the spin coupling): a faster tilt loop and more position damping (measured, docs/ftc.md).
  double dual_loss_tilt_gain_1ps = 12.0;
  PositionPidParams position_dual = dual_position_defaults();
  double yaw_gain_1ps = 3.0;
  double tilt_rate_limit_radps = 4.0;  // |omega_cmd| perpendicular to n_B
  double yaw_rate_limit_radps = 1.5;
  // Rate loop nu = K (omega_cmd - omega), K scheduled on the fault: rate_gain_1ps while
  // spinning, while an isolated rotor's estimated effectiveness is below severe_effectiveness,
  // and for severe_hold_s after the monitor suspects a fault (its best single-rotor fit loses
  // more than suspect_loss and explains the residual, before the detection's threshold and
  // persistence) or isolates one: a complete loss gets the high gain within milliseconds, long
  // before the estimate has converged or the mode gives yaw up. held_rate_gain_1ps otherwise
  // (healthy, and a milder fault once its estimate has settled), the cascade's gain, which keeps
  // phase margin for a late gyro and an actuator model that leads the rotors (docs/ftc.md 7).
  Vec3 rate_gain_1ps{60.0, 60.0, 8.0};
  Vec3 held_rate_gain_1ps{30.0, 30.0, 8.0};
  double severe_effectiveness = 0.5;
  double suspect_loss = 0.05;
  double severe_hold_s = 0.015;
  // INDI form: true, M = I nu - D(omega, Omega) - I r_M: the modelled Euler and gyroscopic terms
  // D inverted at the current state, only the filtered residual r_M incremented (no filter delay
  // on the spin coupling); false, M = M_f + I (nu - wdot_f) (Smeur et al.).
  bool indi_model_terms = true;
  // Roll through pitch (and pitch through roll) when the moment saturates: with the spin, the
  // Euler and gyroscopic terms give p' = c_p q, q' = c_q p; the deficit of the allocated p' is
  // asked of q as (nu_p - p'_allocated) / c_p (|c| > coupling_min), low-passed and limited.
  bool coupling_assist = true;
  double coupling_min_1ps = 1.0;
  double coupling_rate_limit_radps = 2.0;
  double coupling_time_constant_s = 0.05;
  FaultMonitorParams fdi;
  ModelUncertainty uncertainty;  // copied into fdi.uncertainty
  LatencyParams latency;  // the loop latencies the controller knows and compensates
  WlsParams allocation;
  double reduced_yaw_weight = 0.0;  // allocation yaw weight in kReducedAttitude
  SpinDesign spin;
  bool spin_schedule = true;            // tilt n_B as the spin builds up (else at once)
  double spin_schedule_exponent = 2.0;  // n_B blend lambda = (spin / spin_eq)^exponent
  // Giving up yaw: ACAI with yaw (N and N m, the wrench space [T, Mx, My, Mz] of Du et al.) of
  // the estimated effectiveness, rotors below fdi.lost_threshold counted as lost. Below
  // yaw_acai_margin: reduced attitude; above yaw_acai_return again: yaw held. The margin is the
  // yaw moment the heading loop asks for in healthy flight (|Mz| 95th percentile 0.026 N m, 99th
  // 0.035, calm and in Dryden turbulence; docs/ftc.md): less authority than that about hover and
  // the heading cannot be held against what the flight needs.
  double yaw_acai_margin = 0.03;
  double yaw_acai_return = 0.06;
  // A switch condition must hold this long (estimator transient); giving yaw up, a step counts
  // more the further the ACAI is below the margin: max(1, (margin - ACAI) / margin) steps.
  double mode_persistence_s = 0.04;
  double thrust_margin = 0.05;  // fraction of available thrust kept for attitude
  // Reduced attitude: thrust limit = equilibrium thrust scaled until the busiest rotor reaches
  // this fraction of its maximum speed (headroom for the roll/pitch moments while spinning).
  double reduced_speed_headroom = 0.97;
  // Reduced attitude: remove the coning (the thrust axis circles the spin axis once per turn, so
  // the vehicle circles with p_c = -a_c / Omega^2, v_c = -(e_z x a_c) / Omega, a_c the horizontal
  // thrust component off the spin axis) from the position and velocity the position loop sees,
  // above this spin rate, so that it does not answer at the spin frequency.
  bool remove_coning = true;
  double coning_min_spin_radps = 5.0;

  template <class V>
  static void fields(V& v) {
    using param::kInf;
    using param::Range;
    using P = FtcIndiParams;
    v.section("position", &P::position);
    v.section("position_reduced", &P::position_reduced);
    v.section("position_dual", &P::position_dual);
    v.number("tilt_gain_1ps", &P::tilt_gain_1ps, "1/s", Range::open(0, 100),
             "reduced-attitude P gain: body-rate command per rad of thrust-axis error");
    v.number("reduced_tilt_gain_1ps", &P::reduced_tilt_gain_1ps, "1/s", Range::open(0, 100),
             "the same gain while spinning (yaw given up)");
    v.number("dual_loss_tilt_gain_1ps", &P::dual_loss_tilt_gain_1ps, "1/s", Range::open(0, 100),
             "the same gain with two rotors lost");
    v.number("yaw_gain_1ps", &P::yaw_gain_1ps, "1/s", Range::closed_open(0, 100),
             "heading P gain while yaw is held");
    v.number("tilt_rate_limit_radps", &P::tilt_rate_limit_radps, "rad/s", Range::open(0, kInf),
             "limit of the body-rate command perpendicular to the thrust axis");
    v.number("yaw_rate_limit_radps", &P::yaw_rate_limit_radps, "rad/s", Range::open(0, kInf),
             "limit of the yaw-rate command");
    v.vec3("rate_gain_1ps", &P::rate_gain_1ps, "1/s", Range::open(0, 1e3),
           "rate loop P gains: angular acceleration command per rad/s of rate error (while "
           "spinning, severe_hold_s after a suspected or isolated fault, or an isolated rotor's "
           "estimate below severe_effectiveness)");
    v.vec3("held_rate_gain_1ps", &P::held_rate_gain_1ps, "1/s", Range::open(0, 1e3),
           "rate loop P gains otherwise: healthy, or a milder fault with yaw held");
    v.number("severe_effectiveness", &P::severe_effectiveness, "", Range::closed(0, 1),
             "an isolated rotor's estimated effectiveness below this: rate_gain_1ps before the "
             "mode gives yaw up");
    v.number("suspect_loss", &P::suspect_loss, "", Range::open(0, 1),
             "the monitor's best single-rotor fit losing more than this (residual above the "
             "floor, explained): rate_gain_1ps for severe_hold_s");
    v.number("severe_hold_s", &P::severe_hold_s, "s", Range::closed_open(0, 10),
             "rate_gain_1ps this long after a suspected or isolated fault");
    v.boolean("indi_model_terms", &P::indi_model_terms,
              "INDI inverts the modelled Euler and gyroscopic terms at the current state (else "
              "the incremental form M_f + I (nu - wdot_f))");
    v.boolean(
        "coupling_assist", &P::coupling_assist,
        "while spinning, ask a saturated roll (pitch) moment's deficit of the pitch (roll) rate");
    v.number("coupling_min_1ps", &P::coupling_min_1ps, "1/s", Range::open(0, kInf),
             "coupling assist only where the spin coupling exceeds this");
    v.number("coupling_rate_limit_radps", &P::coupling_rate_limit_radps, "rad/s",
             Range::closed_open(0, kInf), "limit of the coupling-assist rate");
    v.number("coupling_time_constant_s", &P::coupling_time_constant_s, "s", Range::open(0, kInf),
             "low-pass time constant of the coupling assist");
    v.section("fdi", &P::fdi);
    v.section("uncertainty", &P::uncertainty);
    v.section("latency", &P::latency);
    v.section("allocation", &P::allocation);
    v.number("reduced_yaw_weight", &P::reduced_yaw_weight, "s^2/rad", Range::closed_open(0, 1e3),
             "allocation yaw weight while spinning");
    v.section("spin", &P::spin);
    v.boolean("spin_schedule", &P::spin_schedule,
              "tilt the thrust axis towards the spinning equilibrium as the spin builds up");
    v.number("spin_schedule_exponent", &P::spin_schedule_exponent, "", Range::open(0, 20),
             "blend (spin / equilibrium spin)^exponent of the thrust axis");
    v.number("yaw_acai_margin", &P::yaw_acai_margin, "N m", Range::closed_open(0, kInf),
             "ACAI with yaw (Du et al.; rotorftc controllability) of the estimated effectiveness "
             "below this: give yaw up (below yaw_acai_return)");
    v.number("yaw_acai_return", &P::yaw_acai_return, "N m", Range::open(0, kInf),
             "ACAI with yaw of the estimate above this: hold yaw again");
    v.number("mode_persistence_s", &P::mode_persistence_s, "s", Range::closed_open(0, 10),
             "a mode-switch condition must hold this long");
    v.number("thrust_margin", &P::thrust_margin, "", Range::closed_open(0, 0.5),
             "fraction of the available thrust kept for attitude");
    v.number("reduced_speed_headroom", &P::reduced_speed_headroom, "", Range::open_closed(0.5, 1),
             "while spinning, the busiest rotor's speed limit as a fraction of its maximum");
    v.boolean("remove_coning", &P::remove_coning,
              "remove the once-per-turn coning from what the spinning position loop sees");
    v.number("coning_min_spin_radps", &P::coning_min_spin_radps, "rad/s",
             Range::closed_open(0, kInf), "coning removal above this spin rate");
  }

  /// Field ranges plus the cross-field checks; throws std::invalid_argument "key = value:
  /// expected ..." with the key below `controller.ftc.`.
  void validate() const;
  double dt_s() const { return 1.0 / rate_hz; }
};

}  // namespace rotorftc::control::ftc
