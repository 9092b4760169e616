#pragma once
// ftc_indi: a fault-tolerant INDI controller for multirotors (docs/ftc.md).
//
//   trajectory -> PositionPid -> specific force f (NED) -> reduced attitude: primary axis n_B onto
//   f/|f| -> body-rate command (p, q; r from the heading only in the yaw-holding modes) -> rate P
//   loop -> INDI with the estimated effectiveness -> WLS allocation (roll/pitch > thrust > yaw)
//   -> rotor speeds.  A FaultMonitor (bank of single-rotor residuals) detects, isolates and
//   estimates a rotor's loss; the estimate goes into the allocation, the INDI actuator moment and
//   the thrust limit of the position loop. When the available control authority index with yaw
//   (ACAI, Du et al. 2015: analysis::acai, the computation of `rotorftc controllability`) of the
//   estimated effectiveness falls below a margin, the controller gives yaw up: the vehicle spins
//   about n_B, the spinning equilibrium of the failed rotor (SpinEquilibrium) sets n_B.
#include <utility>

#include "rotorftc/control/controller.hpp"
#include "rotorftc/control/ftc/fault_monitor.hpp"
#include "rotorftc/control/ftc/latency_predictor.hpp"
#include "rotorftc/control/ftc/spin_equilibrium.hpp"
#include "rotorftc/control/ftc/wls_allocator.hpp"
#include "rotorftc/control/position_pid.hpp"

namespace rotorftc::control::ftc {

enum class FtcMode : int {
  kNominal = 0,          // no fault known: full attitude, yaw last in the allocation
  kFaultHoldYaw = 1,     // a fault isolated, effectiveness estimated, yaw still held (yaw last)
  kReducedAttitude = 2,  // yaw given up: thrust direction controlled, the vehicle spins
};
const char* to_string(FtcMode m);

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

struct FtcIndiStatus {
  FtcMode mode = FtcMode::kNominal;
  Vec3 n_B = Vec3::UnitZ();  // primary axis in use
  double spin_radps = 0.0;   // omega . n_B
  double thrust_cmd_N = 0.0;
  double thrust_limit_N = 0.0;  // vertical limit given to the position loop
  double thrust_held_N = 0.0;   // largest thrust with all moments zero (estimate)
  double thrust_free_N = 0.0;   // largest thrust with roll/pitch zero, yaw free
  // ACAI (Du et al.) of the estimated effectiveness at hover, rotors below fdi.lost_threshold
  // counted as lost: with yaw ([T, Mx, My, Mz]) decides the mode; without yaw ([T, Mx, My]).
  double acai_with_yaw = 0.0;
  double acai_without_yaw = 0.0;
  Vec3 rate_cmd_radps = Vec3::Zero();
  Vec3 moment_cmd_Nm = Vec3::Zero();
  Vec3 euler_cmd_rad = Vec3::Zero();
  Vec3 p_ref_W_m = Vec3::Zero();
  SpinEquilibrium equilibrium;  // of the failed rotor (reduced attitude)
  bool input_valid = true;
};

class FtcIndiController final : public Controller {
 public:
  /// `vehicle` is the controller's model of the vehicle (model::Airframe: effectiveness, limits,
  /// rigid body). Throws std::invalid_argument.
  FtcIndiController(const model::VehicleParams& vehicle, const FtcIndiParams& params);

  void reset(const ControllerObservation& obs) override;
  RotorVector update(const ControllerObservation& obs) override;
  double dt_s() const override { return dt_s_; }
  int n_rotors() const override { return a_.n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return status_.euler_cmd_rad; }
  std::vector<std::string> telemetry_names() const override;
  void write_telemetry(double* out) const override;
  FaultDiagnosis diagnosis() const override;
  bool pop_event(ControllerEvent* event) override;

  /// Prior knowledge of a fault (tests, or a supervisor): rotor i isolated with effectiveness e.
  void declare_fault(double t_s, int i, double e) { monitor_.declare(t_s, i, e); }

  const FtcIndiStatus& status() const { return status_; }
  /// The estimate the thrust limits and ACAI were last computed from (refreshed when the
  /// monitor's estimate moves by more than 2e-3 on any rotor).
  const RotorVector& effectiveness_in_use() const { return e_used_; }
  const FaultMonitor& monitor() const { return monitor_; }
  const WlsAllocator& allocator() const { return alloc_; }
  const FtcIndiParams& params() const { return params_; }

 private:
  // What one update() hands from phase to phase.
  struct Step {
    bool reduced = false, dual = false;  // yaw given up; two rotors lost
    Vec3 w = Vec3::Zero();               // body rates the loops act on (gyro, or predicted)
    Quat q = Quat::Identity();           // attitude they act on (estimate, or predicted)
    Vec3 n_B = Vec3::UnitZ();            // primary axis
    double thrust_avail_N = 0.0;         // available along n_B
    double nz = 1.0;                     // n_B.z() (at least 0.2)
    Mat3 R = Mat3::Identity();           // attitude
    Vec3 a_ach = Vec3::Zero();           // acceleration the position loop can achieve (NED)
    Vec3 f = Vec3::Zero();               // specific force wanted (NED)
    double fn = 1.0;                     // |f|
    double thrust_cmd_N = 0.0;
    Vec3 w_cmd = Vec3::Zero();  // body-rate command
    Vec3 nu = Vec3::Zero();     // angular acceleration command
    Vec3 M = Vec3::Zero();      // moment command
  };
  bool input_finite(const ControllerObservation& obs) const;
  void update_monitor(double t_s, const Vec3& gyro, const Vec3& accel, const RotorVector& rpm);
  void update_mode(double t_s);
  void refresh_equilibrium(int failed);
  void primary_axis(const Vec3& w, Step* st);
  void position_step(const ControllerObservation& obs, Step* st);
  void rate_command(const ControllerObservation& obs, Step* st);
  void indi_moment(const ControllerObservation& obs, const RotorVector& rpm, Step* st);
  const WlsResult& allocate(const Step& st, RotorVector* cmd);
  std::pair<double, double> spin_coupling(const Vec3& w, const RotorVector& rpm) const;
  void update_coupling_assist(const Step& st, const Wrench& allocated, const Vec3& w,
                              const RotorVector& rpm);
  void refresh_availability();
  void set_mode(double t_s, FtcMode m, const char* reason);

  model::Airframe a_;
  FtcIndiParams params_;
  double dt_s_;
  PositionPid position_, position_reduced_, position_dual_;
  bool dual_ = false;
  FaultMonitor monitor_;
  LatencyPredictor latency_;
  WlsAllocator alloc_, probe_;
  RotorVector last_cmd_, actuator_rpm_, e_used_, w2max_, u_acai_;
  double actuator_decay_;
  double e_solved_ = -1.0;
  // The collective thrust scale (monitor_.thrust_scale()) the ACAI and the equilibrium were last
  // computed for; they are refreshed when it moves by more than 0.01.
  double k_T_used_ = 1.0, k_T_solved_ = 1.0;
  double reduce_steps_ = 0.0;  // steps below the yaw margin, each weighted by the ACAI deficit
  int return_count_ = 0;
  double severe_until_s_ = -1.0;  // rate_gain_1ps until then (suspected or new fault)
  Vec3 assist_radps_ = Vec3::Zero();
  double thrust_eq_max_N_ = 0.0;
  FtcIndiStatus status_;
  EventQueue<16> events_;
};

}  // namespace rotorftc::control::ftc
