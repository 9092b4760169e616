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
#include "rotorftc/control/ftc/params.hpp"
#include <cstdint>

#include "rotorftc/model/airframe.hpp"
#include "rotorftc/control/second_order_filter.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control::ftc {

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
  int cleared = -1;     // rotor cleared at this step (clear_effectiveness), -1 none
  std::uint32_t ever_isolated = 0;  // bit i: rotor i was isolated at some time (cleared or not)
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
  void revise(const Signatures& sig);
  void isolate(int i);  // appends to the isolated list and to ever_isolated
  Hypothesis best_single(const Signatures& sig, const Eigen::Vector4d& r) const;
  // The apparent loss of rotor j that the declared uncertainty and the floor can cause along its
  // signature: (sum_rows |h_j| b + floor |h_j|) / |h_j|^2 (fdi.hypothesis_bound).
  double hypothesis_threshold(const Signatures& sig, int j) const;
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
  RotorVector clear_s_;  // per rotor: how long its estimate has been at or above the clear level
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
  // This step's bound of the declared uncertainty per row of r (thrust, weighted; p', q', r').
  Eigen::Vector4d bound_rows_ = Eigen::Vector4d::Zero();
  FaultMonitorStatus status_;
};

}  // namespace rotorftc::control::ftc
