#pragma once
// Fault detection, isolation and effectiveness estimation from a bank of moment residuals.
//
// Everything measured goes through the same C(s) (second-order low-pass, Eq. 17): the gyro rates
// (giving the filtered angular acceleration wdot_f from the filter state), the accelerometer's
// specific force, each rotor's squared speed w_i = Omega_i^2 (rpm^2) and the modelled non-rotor
// moment d = Euler terms + rotor gyroscopics - rotational drag. The residual (accelerations)
//
//   r_M = wdot_f - I^-1 (d_f + B_M diag(e_hat) w_f)      (rad/s^2)
//   r_T = -a_z,f - B_T diag(e_hat) w_f / m               (m/s^2, weighted by sqrt(thrust_weight))
//
// is zero for a correct model whatever the controller does. A loss on rotor j alone makes it
// r = h_j (e_j - e_hat_j), h_j = [sqrt(w_T) B_T,j; I^-1 B_M,j] w_f,j: the single-rotor hypothesis
// j is fitted by least squares, de_j = h_j.r / h_j.h_j, and explains the fraction
// chi_j = (h_j.r)^2 / (|h_j|^2 |r|^2) of the residual. Detection: the best-explaining rotor has
// de_j <= -detection_threshold and chi_j >= explained_min and |r| above the floor for
// `persistence` samples in a row. Estimation afterwards: e_hat_j += (dt/tau) de_j for every
// isolated rotor while it spins fast enough to be observable (joint least squares when two are).
// When no single rotor explains r, pairs (j, k) are fitted the same way with two parameters.
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/control/second_order_filter.hpp"
#include "rotorftc/param/schema.hpp"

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
  int max_faults = 2;            // rotors that can be isolated (1 or 2)
  bool pair_hypotheses = true;   // also fit pairs when no single rotor explains r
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
    v.integer("max_faults", &P::max_faults, "", Range::closed(1, 2),
              "rotors that can be isolated (1 or 2)");
    v.boolean("pair_hypotheses", &P::pair_hypotheses,
              "fit pairs of rotors when no single rotor explains the residual");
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

struct FaultMonitorStatus {
  Vec3 wdot_f_radps2 = Vec3::Zero();
  Vec3 residual_moment_radps2 = Vec3::Zero();
  double residual_thrust_mps2 = 0.0;
  double residual_norm = 0.0;
  int candidate = -1;         // best-explaining rotor this step (0-based), -1 none
  double candidate_de = 0.0;  // its fitted effectiveness change
  double candidate_explained = 0.0;
  int n_isolated = 0;
  int isolated[kMaxRotors] = {};
  int new_fault = -1;   // rotor isolated at this step, -1 none
  int new_fault2 = -1;  // second rotor of a pair isolated at this step, -1 none
  int candidate2 = -1;  // second rotor of the best pair hypothesis, -1 none
  double first_detection_s = -1.0;
  double residual_bound = 0.0;  // |r| the declared model uncertainty could cause this step
};

class FaultMonitor {
 public:
  /// `airframe`: the controller's model of the vehicle (effectiveness, limits, rigid body).
  FaultMonitor(const model::Airframe& airframe, const FaultMonitorParams& params, double dt_s);

  /// Filters at rest at the given rates and rotor speeds; effectiveness 1; no fault.
  void reset(const Vec3& gyro_B_radps, const RotorVector& rotor_rpm, double gravity_accel_z);

  /// One step with the gyro, accelerometer and rotor speeds (measured or modelled). Never throws.
  void update(double t_s, const Vec3& gyro_B_radps, const Vec3& accel_B_mps2,
              const RotorVector& rotor_rpm);

  const RotorVector& effectiveness() const { return e_hat_; }
  /// Per-axis scale of the modelled rotor moments (1 without adapt_moment): the rotors give
  /// k (.) (I^-1 B_M diag(e_hat) w) of angular acceleration.
  const Vec3& moment_scale() const { return k_M_; }
  /// Collective thrust scale (1 without adapt_thrust): the rotors give k_T B_T diag(e_hat) w of
  /// thrust per model mass, i.e. k_T = (b / b_model)(m_model / m).
  double thrust_scale() const { return k_T_; }
  const FaultMonitorStatus& status() const { return status_; }
  /// This step's |r| is at or above residual_floor_radps2 plus the declared uncertainty's bound:
  /// a residual the detector may act on (detection, the adaptation's freeze, ftc_indi's
  /// suspicion of a fault).
  bool residual_significant() const {
    return status_.residual_norm >= params_.residual_floor_radps2 + status_.residual_bound;
  }
  /// Filtered gyro rates and angular acceleration, filtered squared rotor speeds (rpm^2).
  const Vec3& rates_f() const { return gyro_.y(); }
  const Vec3& wdot_f() const { return gyro_.ydot(); }
  const RotorVector& w2_f() const { return w2_y_; }
  bool is_isolated(int i) const;
  /// Declares rotor i isolated with effectiveness e (prior knowledge, for tests and for a
  /// supervisor that knows the fault). Never throws; ignored when i is out of range or full.
  void declare(double t_s, int i, double e);
  const FaultMonitorParams& params() const { return params_; }
  /// Modelled non-rotor moment (N m): Euler terms, rotor gyroscopics, rotational drag
  /// (model::moment_balance with no applied moment).
  Vec3 nonrotor_moment(const Vec3& w, const RotorVector& rpm) const;

 private:
  // Each observable rotor's residual signature h_j (one column of the single-rotor model).
  struct Signatures {
    Eigen::Vector4d h[kMaxRotors];
    bool ok[kMaxRotors] = {};  // initialised: with -fPIC GCC 12 warns maybe-uninitialized
  };
  // A fault hypothesis: rotor a (and b, a pair), their fitted changes and the fraction of the
  // squared residual explained; a < 0: none.
  struct Hypothesis {
    int a = -1, b = -1;
    double de_a = 0.0, de_b = 0.0, explained = 0.0;
  };
  void filter_signals(const Vec3& gyro, const Vec3& accel, const RotorVector& rpm);
  // The rotors' modelled wrench B diag(e_hat) w_f (N, N m), computed once per step.
  Wrench rotor_prediction() const;
  // r = [r_T; r_M] (accelerations) for that prediction; fills the residual status.
  Eigen::Vector4d residual(const Wrench& pred);
  // Each rotor's modelled angular acceleration for the squares w2, summed as magnitudes per axis
  // (they do not cancel) and scaled by the learned moment scale: k (.) I^-1 sum_i |B_M,i w2_i|.
  Vec3 moment_share(const RotorVector& w2) const;
  void signatures(Signatures* sig) const;
  void estimate_isolated(const Signatures& sig, const Eigen::Vector4d& r);
  Hypothesis best_single(const Signatures& sig, const Eigen::Vector4d& r) const;
  Hypothesis best_pair(const Signatures& sig, const Eigen::Vector4d& r) const;
  void confirm(double t_s, const Hypothesis& raise);  // persistence, then isolation
  // Extends the fits' freeze while a fault is suspected (a detection streak, or a residual the
  // detector could act on).
  void update_adapt_freeze(double t_s);
  void adapt_moment_scale(double t_s, const Wrench& pred);
  void adapt_thrust_scale(double t_s, const Wrench& pred);

  model::Airframe a_;
  FaultMonitorParams params_;
  double dt_s_;
  SecondOrderFilter gyro_, accel_, dist_;
  Eigen::Matrix2d ad_;
  Eigen::Vector2d bd_;
  RotorVector w2_y_, w2_yd_;  // per-rotor C(s) state on Omega_i^2
  RotorVector e_hat_;
  Vec3 inv_I_;
  double sqrt_wT_;
  double gain_;
  int streak_rotor_ = -1, streak_ = 0;
  // Moment-scale fit: low-pass states of x (modelled rotor acceleration) and y (measured minus
  // non-rotor), the weighted sums, the scale, and the end of the freeze.
  Vec3 k_M_ = Vec3::Ones(), x_lp_ = Vec3::Zero(), y_lp_ = Vec3::Zero();
  Vec3 sxx_ = Vec3::Zero(), sxy_ = Vec3::Zero();
  double adapt_frozen_until_s_ = -1.0;
  // Collective thrust fit: the scale and its weighted sums.
  double k_T_ = 1.0, sxx_T_ = 0.0, sxy_T_ = 0.0;
  bool adapt_started_ = false;
  FaultMonitorStatus status_;
};

}  // namespace rotorftc::control::ftc
