#include "rotorftc/control/ftc/ftc_indi_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rotorftc/analysis/controllability.hpp"
#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/math/finite.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control::ftc {

const char* to_string(FtcMode m) {
  switch (m) {
    case FtcMode::kNominal:
      return "nominal";
    case FtcMode::kFaultHoldYaw:
      return "fault_hold_yaw";
    case FtcMode::kReducedAttitude:
      return "reduced_attitude";
  }
  return "unknown";
}

void FtcIndiParams::validate() const {
  param::check_fields(*this);
  detail::require(rate_hz > 0 && std::isfinite(rate_hz), "rate_hz", rate_hz,
                  "a positive rate (controller.rate_hz)");
  detail::require(yaw_acai_margin < yaw_acai_return, "yaw_acai_margin", yaw_acai_margin,
                  "below yaw_acai_return");
  param::with_prefix("fdi.", [&] { fdi.validate(dt_s()); });
  param::with_prefix("latency.", [&] { latency.validate(dt_s()); });
}

namespace {

// One actuator model for every rotor when speeds are not measured: the slowest rotor's first-order
// decay over a control step (Eq. 5).
double slowest_motor_decay(const model::Airframe& a, double dt_s) {
  return std::exp(-a.motor_bandwidth_radps().minCoeff() * dt_s);
}

FaultMonitorParams monitor_params(const FtcIndiParams& p) {
  FaultMonitorParams f = p.fdi;
  f.uncertainty = p.uncertainty;
  return f;
}

}  // namespace

FtcIndiController::FtcIndiController(const model::VehicleParams& vehicle,
                                     const FtcIndiParams& params)
    : a_(vehicle),
      params_((params.validate(), params)),
      dt_s_(params.dt_s()),
      position_(params.position, vehicle, params.dt_s()),
      position_reduced_(params.position_reduced, vehicle, params.dt_s()),
      position_dual_(params.position_dual, vehicle, params.dt_s()),
      monitor_(a_, monitor_params(params), params.dt_s()),
      latency_(a_, params.latency, params.dt_s(), slowest_motor_decay(a_, params.dt_s())),
      alloc_(a_, params.allocation),
      probe_(a_, params.allocation) {
  w2max_ = a_.speed_max_rpm().cwiseProduct(a_.speed_max_rpm());
  u_acai_ = RotorVector::Zero(a_.n_rotors());
  actuator_decay_ = slowest_motor_decay(a_, dt_s_);
  ControllerObservation obs;
  reset(obs);
}

void FtcIndiController::reset(const ControllerObservation& obs) {
  const int n = a_.n_rotors();
  // Hover squares for the healthy airframe when no speeds are given.
  RotorVector rpm(n);
  if (obs.has_rotor_speed && obs.rotor_speed_rpm.size() == n) {
    rpm = obs.rotor_speed_rpm;
  } else {
    const double tmax = (a_.B().row(0).transpose().cwiseProduct(w2max_)).sum();
    const double u = std::clamp(a_.body().mass_kg * a_.body().gravity_mps2 / tmax, 0.0, 1.0);
    rpm = (w2max_ * u).cwiseSqrt();
  }
  position_.reset();
  position_reduced_.reset();
  position_dual_.reset();
  dual_ = false;
  monitor_.reset(obs.gyro_B_radps, rpm,
                 obs.accel_B_mps2.allFinite() && obs.accel_B_mps2.norm() > 0
                     ? obs.accel_B_mps2.z()
                     : -a_.body().gravity_mps2);
  latency_.reset(obs.gyro_B_radps, obs.accel_B_mps2, rpm);
  e_used_ = RotorVector::Ones(n);
  std::fill(std::begin(stopped_), std::end(stopped_), false);
  alloc_.set_effectiveness(e_used_);
  last_cmd_ = rpm;
  actuator_rpm_ = rpm;
  e_solved_ = -1.0;
  k_T_used_ = 1.0;
  k_T_solved_ = 1.0;
  reduce_steps_ = 0.0;
  return_count_ = 0;
  severe_until_s_ = -1.0;
  status_ = FtcIndiStatus{};
  status_.equilibrium.rotor_rpm = RotorVector::Zero(n);
  events_.clear();
  refresh_availability();
}

void FtcIndiController::refresh_availability() {
  const int n = a_.n_rotors();
  probe_.set_effectiveness(e_used_);
  const double tmax = (a_.B().row(0).transpose().cwiseProduct(w2max_)).sum();
  const RotorVector ones = RotorVector::Ones(n);
  // Roll and pitch balanced to within what the declared centre-of-mass uncertainty c allows:
  // the true roll and pitch moments of a thrust T may differ from the model's by up to c T, so
  // a model moment inside that band is as good as zero. Without it, a model whose own centre of
  // mass is off the rotors' (a perturbed or measured vehicle) can balance roll and pitch
  // exactly only at no thrust once a rotor is lost and its opposite sits at its lower bound:
  // the weighted least squares then trades the thrust away (measured: the limit fell from 16 N
  // to 1 N 40 ms after a complete loss and the vehicle fell). The target moments are those of
  // every rotor at its maximum, clipped to the band, with the band's T the probe's thrust
  // (two refinements; c = 0, the default, is the exact balance).
  Wrench big(2.0 * tmax, 0.0, 0.0, 0.0);
  const double c = params_.uncertainty.com_offset_m;
  const Wrench full = probe_.wrench_of(ones);
  const auto band = [&](const Wrench& weights) {
    double thrust = full[0];
    for (int k = 0; k < (c > 0.0 ? 3 : 1); ++k) {
      const double tol = c * thrust;
      big[1] = c > 0.0 ? std::clamp(full[1], -tol, tol) : 0.0;
      big[2] = c > 0.0 ? std::clamp(full[2], -tol, tol) : 0.0;
      thrust = probe_.allocate(big, weights, ones).wrench[0];
    }
    return thrust;
  };
  status_.thrust_held_N = band(Wrench(1.0, 300.0, 300.0, 300.0));
  status_.thrust_free_N = band(Wrench(1.0, 300.0, 300.0, 0.0));
  // ACAI at hover, as `rotorftc controllability` computes it (u = Omega^2 in [0, e_i
  // Omega_max_i^2], G = [m g, 0, 0, 0]), for the estimate; a rotor the controller treats as lost
  // (and stops) counts as lost. Allocation-free (fixed-capacity Eigen types); the inputs are
  // finite and non-negative, so it does not throw.
  for (int i = 0; i < n; ++i) {
    const double e = e_used_[i];
    u_acai_[i] =
        (std::isfinite(e) && e >= stop_threshold(i) ? std::min(e, 1.0) : 0.0) * w2max_[i];
  }
  // The weight in the model's thrust: m g / k_T (k_T = 1 without adapt_thrust).
  const Wrench G(a_.body().mass_kg * a_.body().gravity_mps2 / k_T_used_, 0.0, 0.0, 0.0);
  status_.acai_with_yaw = analysis::acai(a_.B(), u_acai_, G);
  status_.acai_without_yaw = analysis::acai_without_yaw(a_.B(), u_acai_, G);
}

bool FtcIndiController::pop_event(ControllerEvent* event) { return events_.pop(event); }

void FtcIndiController::set_mode(double t_s, FtcMode m, const char* reason) {
  if (m == status_.mode) return;
  char buf[104];
  std::snprintf(buf, sizeof(buf), "%s -> %s: %s", to_string(status_.mode), to_string(m), reason);
  // Bumpless: the loop taking over starts from the other's integral.
  if (m == FtcMode::kReducedAttitude)
    position_reduced_.reset(position_.status().integral_mps2);
  else if (status_.mode == FtcMode::kReducedAttitude)
    position_.reset(position_reduced_.status().integral_mps2);
  status_.mode = m;
  events_.push(t_s, "mode_switch", buf);
}

bool FtcIndiController::input_finite(const ControllerObservation& obs) const {
  return observation_finite(obs) && math::all_finite(obs.accel_B_mps2) &&
         (!obs.has_rotor_speed || obs.rotor_speed_rpm.size() == a_.n_rotors());
}

// 1. Rotor speeds (measured, or the first-order actuator model of Eq. 5), then FDI.
void FtcIndiController::update_monitor(double t_s, const Vec3& gyro, const Vec3& accel,
                                       const RotorVector& rpm) {
  monitor_.update(t_s, gyro, accel, rpm);
  const FaultMonitorStatus& fs = monitor_.status();
  if (fs.new_fault >= 0) {
    char buf[104];
    std::snprintf(buf, sizeof(buf), "rotor %d: apparent loss %.2f, explains %.0f%% of |r| = %.1f",
                  fs.new_fault + 1, -fs.candidate_de, 100.0 * fs.candidate_explained,
                  fs.residual_norm);
    events_.push(t_s, "fault_detected", buf);
    if (fs.new_fault2 >= 0) {
      std::snprintf(buf, sizeof(buf), "rotor %d with rotor %d (pair hypothesis)", fs.new_fault2 + 1,
                    fs.new_fault + 1);
      events_.push(t_s, "fault_detected", buf);
    }
  }
  if (fs.cleared >= 0) {
    char buf[104];
    std::snprintf(buf, sizeof(buf), "rotor %d: estimate at or above %.2f for %.2f s",
                  fs.cleared + 1, params_.fdi.clear_effectiveness, params_.fdi.clear_time_s);
    events_.push(t_s, "fault_cleared", buf);
  }
  const RotorVector& e_hat = monitor_.effectiveness();
  for (int i = 0; i < a_.n_rotors(); ++i) stopped_[i] = e_hat[i] < stop_threshold(i);
  const bool k_moved = std::abs(monitor_.thrust_scale() - k_T_used_) > 0.01;
  if (k_moved) k_T_used_ = monitor_.thrust_scale();
  // With the stop's hysteresis (fdi.restart_threshold), a stopped rotor is out of the
  // allocation as well: its estimate is frozen where the rotor slowed below observability and
  // says nothing of what it gives at the speed it is held at (its minimum). Without it, the
  // allocation keeps the small estimate a complete loss leaves (the defaults are tuned to it).
  RotorVector e_alloc = e_hat;
  if (stop_hysteresis())
    for (int i = 0; i < a_.n_rotors(); ++i)
      if (stopped_[i]) e_alloc[i] = 0.0;
  if ((e_hat - e_used_).cwiseAbs().maxCoeff() > 2e-3) {
    e_used_ = e_hat;
    alloc_.set_effectiveness(e_alloc);
    refresh_availability();
  } else {
    if (k_moved) refresh_availability();
    if ((e_alloc - alloc_.effectiveness()).cwiseAbs().maxCoeff() > 0.0)
      alloc_.set_effectiveness(e_alloc);
  }
}

// 2. Mode: yaw is given up when the estimated effectiveness leaves less control authority about
// hover (ACAI with yaw) than the flight needs (yaw_acai_margin), for mode_persistence_s. The
// persistence guards a marginal decision against the estimate's transient and noise; the further
// the ACAI is below the margin, the less doubt: each step below the margin counts
// max(1, (margin - ACAI) / margin) steps, so an ACAI at or above zero waits the full persistence
// and a complete loss (ACAI -0.32 N m on the S500 against a 0.03 margin) far less (the switch
// 34 ms after the detection instead of 58 ms). Taking back yaw (above yaw_acai_return) waits
// the plain persistence.
void FtcIndiController::update_mode(double t_s) {
  const int n_isolated = monitor_.status().n_isolated;
  if (n_isolated == 0 && status_.mode == FtcMode::kNominal) return;
  const int need = std::max(1, static_cast<int>(std::lround(params_.mode_persistence_s / dt_s_)));
  const double margin = params_.yaw_acai_margin;
  const bool want_reduced = status_.acai_with_yaw < margin;
  const bool want_return = status_.acai_with_yaw > params_.yaw_acai_return;
  const double severity =
      margin > 0.0 ? std::max(1.0, (margin - status_.acai_with_yaw) / margin) : 1.0;
  reduce_steps_ = want_reduced ? reduce_steps_ + severity : 0.0;
  return_count_ = want_return ? return_count_ + 1 : 0;
  if (n_isolated == 0) {  // every isolation cleared (fdi.clear_effectiveness): back to nominal,
    // from the spin once yaw can be held again
    if (status_.mode == FtcMode::kFaultHoldYaw || return_count_ >= need)
      set_mode(t_s, FtcMode::kNominal, "no rotor isolated");
    return;
  }
  if (status_.mode == FtcMode::kNominal) set_mode(t_s, FtcMode::kFaultHoldYaw, "fault isolated");
  char buf[96];
  if (status_.mode != FtcMode::kReducedAttitude && reduce_steps_ >= need) {
    std::snprintf(buf, sizeof(buf), "ACAI with yaw %.4g < %.4g (yaw-balanced thrust %.2f N)",
                  status_.acai_with_yaw, params_.yaw_acai_margin, status_.thrust_held_N);
    set_mode(t_s, FtcMode::kReducedAttitude, buf);
  } else if (status_.mode == FtcMode::kReducedAttitude && return_count_ >= need) {
    std::snprintf(buf, sizeof(buf), "ACAI with yaw %.4g > %.4g", status_.acai_with_yaw,
                  params_.yaw_acai_return);
    set_mode(t_s, FtcMode::kFaultHoldYaw, buf);
  }
}

// The spinning equilibrium of the failed rotor, solved again when its estimate moves by 0.02,
// and the largest thrust along it with reduced_speed_headroom on the busiest rotor.
void FtcIndiController::refresh_equilibrium(int failed) {
  // With the stop's hysteresis the equilibrium is solved for what the rotors are commanded to
  // give: a stopped rotor gives nothing (the allocation's effectiveness), not its frozen
  // estimate at failed_usable_fraction of its speed.
  const RotorVector& e_hat = stop_hysteresis() ? alloc_.effectiveness() : monitor_.effectiveness();
  if (e_solved_ >= 0 && std::abs(e_hat[failed] - e_solved_) <= 0.02 && k_T_solved_ == k_T_used_)
    return;
  status_.equilibrium = solve_spin_equilibrium(a_, e_hat, failed, params_.spin, 1.0 / k_T_used_);
  e_solved_ = e_hat[failed];
  k_T_solved_ = k_T_used_;
  thrust_eq_max_N_ = 0.0;
  if (!status_.equilibrium.ok) return;
  double scale = std::numeric_limits<double>::infinity();
  for (int i = 0; i < a_.n_rotors(); ++i) {
    const double r = status_.equilibrium.rotor_rpm[i];
    const double hr = params_.reduced_speed_headroom;
    if (r > 1.0) scale = std::min(scale, hr * hr * w2max_[i] / (r * r));
  }
  thrust_eq_max_N_ = status_.equilibrium.thrust_N * scale;
}

// 3. Primary axis n_B (reduced attitude: blended towards the spinning equilibrium of the failed
// rotor as the spin builds up) and the thrust available along it.
void FtcIndiController::primary_axis(const Vec3& w, Step* st) {
  const FaultMonitorStatus& fs = monitor_.status();
  st->n_B = Vec3::UnitZ();
  st->thrust_avail_N =
      status_.mode == FtcMode::kNominal ? status_.thrust_held_N : status_.thrust_free_N;
  if (st->reduced && fs.n_isolated > 0) {
    const RotorVector& e_hat = monitor_.effectiveness();
    int failed = fs.isolated[0];
    for (int k = 1; k < fs.n_isolated; ++k)
      if (e_hat[fs.isolated[k]] < e_hat[failed]) failed = fs.isolated[k];
    refresh_equilibrium(failed);
    const SpinEquilibrium& eq = status_.equilibrium;
    if (eq.ok) {
      const double spin_eq = eq.omega_B_radps.dot(eq.n_B);  // signed
      double lambda = 1.0;
      if (params_.spin_schedule && std::abs(spin_eq) > 1e-6) {
        const double x = std::clamp(w.dot(eq.n_B) / spin_eq, 0.0, 1.0);
        lambda = std::pow(x, params_.spin_schedule_exponent);
      }
      st->n_B = (Vec3::UnitZ() * (1.0 - lambda) + eq.n_B * lambda).normalized();
      st->thrust_avail_N = (1.0 - lambda) * status_.thrust_free_N + lambda * thrust_eq_max_N_;
    }
  }
  status_.n_B = st->n_B;
  status_.spin_radps = w.dot(st->n_B);
}

// 4. Position loop -> specific force f (NED), thrust along n_B.
void FtcIndiController::position_step(const ControllerObservation& obs, Step* st) {
  const Vec3& n_B = st->n_B;
  const Vec3& w = st->w;
  st->nz = std::max(n_B.z(), 0.2);
  // (In reduced attitude the headroom is in the equilibrium scaling instead of thrust_margin.)
  // The limit and the command are in the model's thrust: the model's rotors give k_T times the
  // specific force the model says (k_T = 1 without adapt_thrust), so the limit the position
  // loop sees is k_T times the model's and the command is the needed one over k_T.
  const double k_T = monitor_.thrust_scale();
  status_.thrust_limit_N =
      st->thrust_avail_N * st->nz * (st->reduced ? 1.0 : 1.0 - params_.thrust_margin) * k_T;
  Vec3 p_pos = obs.p_W_m, v_pos = obs.v_W_mps;
  st->R = st->q.toRotationMatrix();
  const double spin = w.dot(n_B);
  if (st->reduced && params_.remove_coning && std::abs(spin) > params_.coning_min_spin_radps) {
    // Horizontal specific force of the thrust off the spin axis (last thrust command).
    const Vec3 off = st->R * (Vec3::UnitZ() - n_B * n_B.z());
    Vec3 a_c = -(k_T * status_.thrust_cmd_N / a_.body().mass_kg) * off;
    a_c.z() = 0.0;
    // The body spins about n_B; in the world that is about the vertical at rate spin * sign.
    const double Om = spin * (st->R * n_B).z();
    p_pos -= -a_c / (Om * Om);
    v_pos -= -Vec3::UnitZ().cross(a_c) / Om;
  }
  int lost = 0;
  for (int i = 0; i < a_.n_rotors(); ++i) lost += stopped_[i] ? 1 : 0;
  st->dual = st->reduced && lost >= 2;
  if (st->dual && !dual_) position_dual_.reset(position_reduced_.status().integral_mps2);
  dual_ = st->dual;
  PositionPid& pos = st->dual ? position_dual_ : (st->reduced ? position_reduced_ : position_);
  pos.update(p_pos, v_pos, obs.ref, status_.thrust_limit_N);
  st->a_ach = pos.status().accel_achievable_mps2;
  st->f = Vec3(-st->a_ach.x(), -st->a_ach.y(), a_.body().gravity_mps2 - st->a_ach.z());
  st->fn = std::max(st->f.norm(), 1e-6);
  st->thrust_cmd_N = a_.body().mass_kg * st->fn / st->nz / k_T;
  status_.thrust_cmd_N = st->thrust_cmd_N;
  status_.p_ref_W_m = obs.ref.p_W_m;
}

// 5. Reduced attitude: h = R^T f/|f| onto n_B; omega_cmd = (omega . n) n + k theta axis (yaw from
// the heading while yaw is held).
void FtcIndiController::rate_command(const ControllerObservation& obs, Step* st) {
  const Vec3& n_B = st->n_B;
  const Vec3& w = st->w;
  const Vec3 h = st->R.transpose() * (st->f / st->fn);
  Vec3 e = n_B.cross(h);
  const double en = e.norm(), c = n_B.dot(h);
  const double theta = std::atan2(en, c);
  Vec3 axis = Vec3::Zero();
  if (en > 1e-9)
    axis = e / en;
  else if (c < 0)
    axis = (Vec3::UnitX() - n_B * n_B.x()).normalized();  // upside down: any axis
  const double k_tilt = st->dual
                            ? params_.dual_loss_tilt_gain_1ps
                            : (st->reduced ? params_.reduced_tilt_gain_1ps : params_.tilt_gain_1ps);
  Vec3 w_perp = k_tilt * theta * axis;
  const double wp = w_perp.norm();
  if (wp > params_.tilt_rate_limit_radps) w_perp *= params_.tilt_rate_limit_radps / wp;
  Vec3 w_cmd = w.dot(n_B) * n_B + w_perp;
  if (!st->reduced) {
    const double yaw_err = math::wrap_pi(obs.ref.yaw_rad - obs.euler_rad.z());
    w_cmd.z() = std::clamp(params_.yaw_gain_1ps * yaw_err + obs.ref.yaw_rate_radps,
                           -params_.yaw_rate_limit_radps, params_.yaw_rate_limit_radps);
  }
  if (st->reduced && params_.coupling_assist) w_cmd += assist_radps_;
  status_.rate_cmd_radps = w_cmd;
  st->w_cmd = w_cmd;
}

// 6. Rate loop and INDI with the estimated effectiveness; the rate gain scheduled on the fault.
void FtcIndiController::indi_moment(const ControllerObservation& obs, const RotorVector& rpm,
                                    Step* st) {
  const FaultMonitorStatus& fs = monitor_.status();
  const FaultMonitorParams& fdi = params_.fdi;
  const RotorVector& e_hat = monitor_.effectiveness();
  const Vec3& w = st->w;
  if (fs.new_fault >= 0 ||
      (fs.candidate >= 0 && fs.candidate_de <= -params_.suspect_loss &&
       fs.candidate_explained >= fdi.explained_min && monitor_.residual_significant()))
    severe_until_s_ = obs.t_s + params_.severe_hold_s;
  bool severe = st->reduced || obs.t_s < severe_until_s_;
  for (int k = 0; k < fs.n_isolated && !severe; ++k)
    severe = e_hat[fs.isolated[k]] < params_.severe_effectiveness;
  const Vec3& k_rate = severe ? params_.rate_gain_1ps : params_.held_rate_gain_1ps;
  st->nu = k_rate.cwiseProduct(st->w_cmd - w);
  const Vec3& I = a_.body().inertia_kgm2;
  if (params_.indi_model_terms) {
    st->M = I.cwiseProduct(st->nu - fs.residual_moment_radps2) - monitor_.nonrotor_moment(w, rpm);
  } else {
    Wrench act = Wrench::Zero();
    const RotorVector& w2f = monitor_.w2_f();
    for (int i = 0; i < a_.n_rotors(); ++i) act += a_.B().col(i) * (e_hat[i] * w2f[i]);
    st->M = act.tail<3>().cwiseProduct(monitor_.moment_scale()) +
            I.cwiseProduct(st->nu - monitor_.wdot_f());
  }
  status_.moment_cmd_Nm = st->M;
}

// 7. Allocation: roll/pitch > thrust > yaw; lost rotors preferred off, then held at minimum.
const WlsResult& FtcIndiController::allocate(const Step& st, RotorVector* cmd) {
  const int n = a_.n_rotors();
  const RotorVector& e_hat = monitor_.effectiveness();
  Wrench weights = params_.allocation.weights();
  if (st.reduced) weights[3] = params_.reduced_yaw_weight;
  double tsum = 0.0;
  for (int i = 0; i < n; ++i) tsum += e_hat[i] * a_.B()(0, i) * w2max_[i];
  const double u_share = tsum > 0 ? std::clamp(st.thrust_cmd_N / tsum, 0.0, 1.0) : 0.0;
  RotorVector u_pref(n);
  for (int i = 0; i < n; ++i)
    u_pref[i] = stopped_[i] ? alloc_.u_min()[i] : u_share;
  // The moment the model's rotors must give: M over the learned scale (1 without adaptation),
  // each axis clipped to the range the rotors can give about it (every rotor at the end of its
  // range that pushes that way; the allocation's effectiveness, so a rotor out of it counts for
  // nothing). A demand beyond that range cannot be met by any command, and left as it is, its
  // residual outweighs the thrust: a rotor whose model has the slightest effect of the wrong
  // sign on that axis is then turned off with the thrust it carries. On roll and pitch, a rotor
  // whose moment arm about the axis is within the declared centre-of-mass uncertainty
  // (uncertainty.com_offset_m; the arm B_axis,i / B_T,i) cannot be told from one with no arm:
  // it counts at its share of the thrust, not at an end of its range, so it is not turned off
  // to remove a moment the model cannot vouch for. Measured on campaigns/rotor_loss_robust.yaml
  // (docs/ftc.md 6b): after a complete loss the spin-up's roll demand, 7 N m against none
  // available, took both cross rotors down through the 0.02-0.06 N m of roll that the model's
  // centre-of-mass offset gives them, and the vehicle fell (33 of 80 complete losses flown;
  // 53 with the clip, 69 with the arm tolerance). Only with that uncertainty declared: the clip
  // alone changes how an infeasible demand is traded between the axes, and on the X quad with
  // rotor reaction torque it took the complete loss of rotor 3 from under 3 m of altitude lost
  // to 5.9 m (test Rotors/FtcQuadX.SingleRotorTargetsWithReactionTorque), so the default
  // allocation is left as it was tuned.
  Vec3 M = st.M.cwiseQuotient(monitor_.moment_scale());
  const RotorVector& e_alloc = alloc_.effectiveness();
  const double arm_tol = params_.uncertainty.com_offset_m;
  for (int ax = 0; ax < 3 && arm_tol > 0.0; ++ax) {
    double lo = 0.0, hi = 0.0;
    for (int i = 0; i < n; ++i) {
      const double b = a_.B()(ax + 1, i) * e_alloc[i] * w2max_[i];
      if (ax < 2 && std::abs(a_.B()(ax + 1, i)) <= arm_tol * a_.B()(0, i)) {
        lo += b * u_pref[i];
        hi += b * u_pref[i];
      } else {
        const double umin = alloc_.u_min()[i];
        lo += b * (b < 0.0 ? 1.0 : umin);
        hi += b * (b > 0.0 ? 1.0 : umin);
      }
    }
    M[ax] = std::clamp(M[ax], lo, hi);
  }
  const WlsResult& res =
      alloc_.allocate(Wrench(st.thrust_cmd_N, M.x(), M.y(), M.z()), weights, u_pref);
  *cmd = res.omega_cmd_rpm;
  for (int i = 0; i < n; ++i)
    if (stopped_[i]) (*cmd)[i] = a_.speed_min_rpm()[i];
  return res;
}

// How q drives p' and p drives q' (p' per q, q' per p): entries (0, 1) and (1, 0) of
// model::moment_balance_jacobian / I.
std::pair<double, double> FtcIndiController::spin_coupling(const Vec3& w,
                                                           const RotorVector& rpm) const {
  const Vec3& I = a_.body().inertia_kgm2;
  const Mat3 D = model::moment_balance_jacobian(I, a_.body().drag_rotational_Nms2, w,
                                                a_.rotor_momentum(rpm));
  return {D(0, 1) / I[0], D(1, 0) / I[1]};
}

// Roll through pitch (and pitch through roll) while spinning: the deficit of the allocated
// roll/pitch acceleration, asked of the other axis next step: nu minus what the allocated moment
// gives, (M_alloc + D)/I + r_M = nu - (M - M_alloc)/I.
void FtcIndiController::update_coupling_assist(const Step& st, const Wrench& allocated,
                                               const Vec3& w, const RotorVector& rpm) {
  if (!(st.reduced && params_.coupling_assist)) {
    assist_radps_.setZero();
    return;
  }
  const Vec3& I = a_.body().inertia_kgm2;
  const Vec3 Mach = allocated.tail<3>().cwiseProduct(monitor_.moment_scale());
  const Vec3 deficit = st.nu - (Mach - (st.M - I.cwiseProduct(st.nu))).cwiseQuotient(I);
  const auto [cp, cq] = spin_coupling(w, rpm);
  Vec3 target = Vec3::Zero();
  const double lim = params_.coupling_rate_limit_radps, cmin = params_.coupling_min_1ps;
  if (std::abs(cp) > cmin) target.y() = std::clamp(deficit.x() / cp, -lim, lim);
  if (std::abs(cq) > cmin) target.x() = std::clamp(deficit.y() / cq, -lim, lim);
  const double a = std::min(1.0, dt_s_ / params_.coupling_time_constant_s);
  assist_radps_ += a * (target - assist_radps_);
}

RotorVector FtcIndiController::update(const ControllerObservation& obs) {
  status_.input_valid = input_finite(obs);
  if (!status_.input_valid) return last_cmd_;
  Step st;
  st.w = obs.gyro_B_radps;
  st.q = obs.q_WB;
  RotorVector rpm = obs.has_rotor_speed ? obs.rotor_speed_rpm : actuator_rpm_;
  if (latency_.active()) {
    // Matched signals for the monitor; the loops act on the rates and speeds predicted for the
    // time this step's command reaches the motors.
    const LatencyPredictor::Aligned& al = latency_.align(
        obs.gyro_B_radps, obs.accel_B_mps2, obs.has_rotor_speed ? &obs.rotor_speed_rpm : nullptr);
    update_monitor(obs.t_s, al.gyro, al.accel, al.rpm);
    LatencyPredictor::Prediction pr;
    // The lead (latency.gyro_lead_s) only while spinning: the spinning hover's rate loop is
    // the one without phase margin to spare (docs/ftc.md 4a).
    latency_.predict(obs.gyro_B_radps, obs.q_WB, monitor_.effectiveness(),
                     monitor_.status().residual_moment_radps2, monitor_,
                     status_.mode == FtcMode::kReducedAttitude, &pr);
    st.w = pr.w;
    st.q = pr.q;
    rpm = pr.rpm;
  } else {
    update_monitor(obs.t_s, obs.gyro_B_radps, obs.accel_B_mps2, rpm);
  }
  update_mode(obs.t_s);
  st.reduced = status_.mode == FtcMode::kReducedAttitude;
  primary_axis(st.w, &st);
  position_step(obs, &st);
  rate_command(obs, &st);
  indi_moment(obs, rpm, &st);
  RotorVector& cmd = last_cmd_;
  const WlsResult& res = allocate(st, &cmd);
  update_coupling_assist(st, res.wrench, st.w, rpm);
  if (latency_.active()) latency_.push_command(cmd);
  for (int i = 0; i < a_.n_rotors(); ++i)  // Eq. 5 exact for the held command
    actuator_rpm_[i] = cmd[i] + (actuator_rpm_[i] - cmd[i]) * actuator_decay_;

  // 8. Commanded Euler angles for the metrics (NaN yaw once yaw is given up).
  const double yaw = st.reduced ? obs.euler_rad.z() : obs.ref.yaw_rad;
  const ThrustAttitude ta = invert_thrust_attitude(st.a_ach, std::sin(yaw), std::cos(yaw),
                                                   a_.body().mass_kg, a_.body().gravity_mps2);
  status_.euler_cmd_rad =
      Vec3(ta.roll_rad, ta.pitch_rad, st.reduced ? std::numeric_limits<double>::quiet_NaN() : yaw);
  return cmd;
}

std::vector<std::string> FtcIndiController::telemetry_names() const {
  std::vector<std::string> names = {"ftc_mode"};
  for (int i = 0; i < a_.n_rotors(); ++i) names.push_back("eff_hat" + std::to_string(i + 1));
  const char* rest[] = {"x_ref_m",        "y_ref_m",        "z_ref_m",         "fdi_candidate",
                        "fdi_de",         "fdi_explained",  "fdi_residual",    "res_p_radps2",
                        "res_q_radps2",   "res_r_radps2",   "res_thrust_mps2", "n_tilt_rad",
                        "spin_radps",     "thrust_cmd_N",   "thrust_limit_N",  "p_cmd_radps",
                        "q_cmd_radps",    "r_cmd_radps",    "mx_cmd_Nm",       "my_cmd_Nm",
                        "mz_cmd_Nm",      "acai_yaw",       "acai_no_yaw",     "moment_scale_x",
                        "moment_scale_y", "moment_scale_z", "fdi_bound",       "thrust_scale"};
  for (const char* r : rest) names.emplace_back(r);
  return names;
}

void FtcIndiController::write_telemetry(double* o) const {
  const FaultMonitorStatus& fs = monitor_.status();
  int k = 0;
  o[k++] = static_cast<double>(static_cast<int>(status_.mode));
  for (int i = 0; i < a_.n_rotors(); ++i) o[k++] = monitor_.effectiveness()[i];
  for (int i = 0; i < 3; ++i) o[k++] = status_.p_ref_W_m[i];
  o[k++] = fs.candidate + 1;
  o[k++] = fs.candidate_de;
  o[k++] = fs.candidate_explained;
  o[k++] = fs.residual_norm;
  for (int i = 0; i < 3; ++i) o[k++] = fs.residual_moment_radps2[i];
  o[k++] = fs.residual_thrust_mps2;
  o[k++] = std::acos(std::clamp(status_.n_B.z(), -1.0, 1.0));
  o[k++] = status_.spin_radps;
  o[k++] = status_.thrust_cmd_N;
  o[k++] = status_.thrust_limit_N;
  for (int i = 0; i < 3; ++i) o[k++] = status_.rate_cmd_radps[i];
  for (int i = 0; i < 3; ++i) o[k++] = status_.moment_cmd_Nm[i];
  o[k++] = status_.acai_with_yaw;
  o[k++] = status_.acai_without_yaw;
  for (int i = 0; i < 3; ++i) o[k++] = monitor_.moment_scale()[i];
  o[k++] = fs.residual_bound;
  o[k++] = monitor_.thrust_scale();
}

FaultDiagnosis FtcIndiController::diagnosis() const {
  FaultDiagnosis d;
  const FaultMonitorStatus& fs = monitor_.status();
  if (fs.n_isolated > 0) d.detected_rotor = fs.isolated[0];
  d.detection_time_s = fs.first_detection_s;  // < 0 until the first isolation
  d.effectiveness_estimate = monitor_.effectiveness();
  d.isolates = true;
  d.n_isolated = fs.n_isolated;
  d.ever_isolated = fs.ever_isolated;
  for (int k = 0; k < fs.n_isolated; ++k) d.isolated[static_cast<std::size_t>(k)] = fs.isolated[k];
  return d;
}

}  // namespace rotorftc::control::ftc
