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
}

FtcIndiController::FtcIndiController(const model::VehicleParams& vehicle,
                                     const FtcIndiParams& params)
    : a_(vehicle),
      params_((params.validate(), params)),
      dt_s_(params.dt_s()),
      position_(params.position, vehicle, params.dt_s()),
      position_reduced_(params.position_reduced, vehicle, params.dt_s()),
      position_dual_(params.position_dual, vehicle, params.dt_s()),
      monitor_(a_, params.fdi, params.dt_s()),
      alloc_(a_, params.allocation),
      probe_(a_, params.allocation) {
  w2max_ = a_.speed_max_rpm().cwiseProduct(a_.speed_max_rpm());
  u_acai_ = RotorVector::Zero(a_.n_rotors());
  // One actuator model for every rotor when speeds are not measured: the slowest rotor's.
  actuator_decay_ = std::exp(-a_.motor_bandwidth_radps().minCoeff() * dt_s_);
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
  e_used_ = RotorVector::Ones(n);
  alloc_.set_effectiveness(e_used_);
  last_cmd_ = rpm;
  actuator_rpm_ = rpm;
  e_solved_ = -1.0;
  reduce_steps_ = 0.0;
  return_count_ = 0;
  severe_until_s_ = -1.0;
  status_ = FtcIndiStatus{};
  status_.equilibrium.rotor_rpm = RotorVector::Zero(n);
  ev_head_ = ev_count_ = 0;
  refresh_availability();
}

void FtcIndiController::refresh_availability() {
  const int n = a_.n_rotors();
  probe_.set_effectiveness(e_used_);
  const double tmax = (a_.B().row(0).transpose().cwiseProduct(w2max_)).sum();
  const RotorVector ones = RotorVector::Ones(n);
  const Wrench big(2.0 * tmax, 0.0, 0.0, 0.0);
  status_.thrust_held_N = probe_.allocate(big, Wrench(1.0, 300.0, 300.0, 300.0), ones).wrench[0];
  status_.thrust_free_N = probe_.allocate(big, Wrench(1.0, 300.0, 300.0, 0.0), ones).wrench[0];
  // ACAI at hover, as `rotorftc controllability` computes it (u = Omega^2 in [0, e_i
  // Omega_max_i^2], G = [m g, 0, 0, 0]), for the estimate; a rotor the controller treats as lost
  // (and stops) counts as lost. Allocation-free (fixed-capacity Eigen types); the inputs are
  // finite and non-negative, so it does not throw.
  for (int i = 0; i < n; ++i) {
    const double e = e_used_[i];
    u_acai_[i] =
        (std::isfinite(e) && e >= params_.fdi.lost_threshold ? std::min(e, 1.0) : 0.0) * w2max_[i];
  }
  const Wrench G(a_.body().mass_kg * a_.body().gravity_mps2, 0.0, 0.0, 0.0);
  status_.acai_with_yaw = analysis::acai(a_.B(), u_acai_, G);
  status_.acai_without_yaw = analysis::acai_without_yaw(a_.B(), u_acai_, G);
}

void FtcIndiController::push_event(double t_s, const char* kind, const char* detail) {
  ControllerEvent& e = events_[static_cast<std::size_t>((ev_head_ + ev_count_) % 16)];
  e.t_s = t_s;
  std::snprintf(e.kind, sizeof(e.kind), "%s", kind);
  std::snprintf(e.detail, sizeof(e.detail), "%s", detail);
  if (ev_count_ < 16)
    ++ev_count_;
  else
    ev_head_ = (ev_head_ + 1) % 16;  // full: drop the oldest
}

bool FtcIndiController::pop_event(ControllerEvent* event) {
  if (ev_count_ == 0 || event == nullptr) return false;
  *event = events_[static_cast<std::size_t>(ev_head_)];
  ev_head_ = (ev_head_ + 1) % 16;
  --ev_count_;
  return true;
}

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
  push_event(t_s, "mode_switch", buf);
}

RotorVector FtcIndiController::update(const ControllerObservation& obs) {
  const int n = a_.n_rotors();
  const TrajectoryPoint& ref = obs.ref;
  const bool ok = math::all_finite(obs.p_W_m, obs.v_W_mps, obs.q_WB, obs.gyro_B_radps,
                                   obs.accel_B_mps2, obs.euler_rad, ref.p_W_m, ref.v_W_mps,
                                   ref.a_W_mps2, ref.yaw_rad, ref.yaw_rate_radps) &&
                  (!obs.has_rotor_speed ||
                   (obs.rotor_speed_rpm.size() == n && math::all_finite(obs.rotor_speed_rpm)));
  status_.input_valid = ok;
  if (!ok) return last_cmd_;

  // 1. Rotor speeds (measured, or the first-order actuator model of Eq. 5), then FDI.
  const RotorVector& rpm = obs.has_rotor_speed ? obs.rotor_speed_rpm : actuator_rpm_;
  monitor_.update(obs.t_s, obs.gyro_B_radps, obs.accel_B_mps2, rpm);
  const FaultMonitorStatus& fs = monitor_.status();
  if (fs.new_fault >= 0) {
    char buf[104];
    std::snprintf(buf, sizeof(buf), "rotor %d: apparent loss %.2f, explains %.0f%% of |r| = %.1f",
                  fs.new_fault + 1, -fs.candidate_de, 100.0 * fs.candidate_explained,
                  fs.residual_norm);
    push_event(obs.t_s, "fault_detected", buf);
    if (fs.new_fault2 >= 0) {
      std::snprintf(buf, sizeof(buf), "rotor %d with rotor %d (pair hypothesis)", fs.new_fault2 + 1,
                    fs.new_fault + 1);
      push_event(obs.t_s, "fault_detected", buf);
    }
  }
  const RotorVector& e_hat = monitor_.effectiveness();
  if ((e_hat - e_used_).cwiseAbs().maxCoeff() > 2e-3) {
    e_used_ = e_hat;
    alloc_.set_effectiveness(e_used_);
    refresh_availability();
  } else if ((e_hat - alloc_.effectiveness()).cwiseAbs().maxCoeff() > 0.0) {
    alloc_.set_effectiveness(e_hat);
  }

  // 2. Mode: yaw is given up when the estimated effectiveness leaves less control authority
  // about hover (ACAI with yaw) than the flight needs (yaw_acai_margin), for mode_persistence_s.
  // The persistence guards a marginal decision against the estimate's transient and noise; the
  // further the ACAI is below the margin, the less doubt: each step below the margin counts
  // max(1, (margin - ACAI) / margin) steps, so an ACAI at or above zero waits the full
  // persistence and a complete loss (ACAI -0.32 N m on the S500 against a 0.03 margin) far less
  // (the switch 34 ms after the detection instead of 58 ms). Taking back yaw (above
  // yaw_acai_return) waits the plain persistence.
  if (fs.n_isolated > 0) {
    const int need = std::max(1, static_cast<int>(std::lround(params_.mode_persistence_s / dt_s_)));
    const double margin = params_.yaw_acai_margin;
    const bool want_reduced = status_.acai_with_yaw < margin;
    const bool want_return = status_.acai_with_yaw > params_.yaw_acai_return;
    const double severity =
        margin > 0.0 ? std::max(1.0, (margin - status_.acai_with_yaw) / margin) : 1.0;
    reduce_steps_ = want_reduced ? reduce_steps_ + severity : 0.0;
    return_count_ = want_return ? return_count_ + 1 : 0;
    if (status_.mode == FtcMode::kNominal)
      set_mode(obs.t_s, FtcMode::kFaultHoldYaw, "fault isolated");
    if (status_.mode != FtcMode::kReducedAttitude && reduce_steps_ >= need) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "ACAI with yaw %.4g < %.4g (yaw-balanced thrust %.2f N)",
                    status_.acai_with_yaw, params_.yaw_acai_margin, status_.thrust_held_N);
      set_mode(obs.t_s, FtcMode::kReducedAttitude, buf);
    } else if (status_.mode == FtcMode::kReducedAttitude && return_count_ >= need) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "ACAI with yaw %.4g > %.4g", status_.acai_with_yaw,
                    params_.yaw_acai_return);
      set_mode(obs.t_s, FtcMode::kFaultHoldYaw, buf);
    }
  }
  const bool reduced = status_.mode == FtcMode::kReducedAttitude;

  // 3. Primary axis n_B (reduced attitude: the spinning equilibrium of the failed rotor).
  Vec3 n_B = Vec3::UnitZ();
  double thrust_avail =
      status_.mode == FtcMode::kNominal ? status_.thrust_held_N : status_.thrust_free_N;
  const Vec3& w = obs.gyro_B_radps;
  if (reduced) {
    int failed = fs.isolated[0];
    for (int k = 1; k < fs.n_isolated; ++k)
      if (e_hat[fs.isolated[k]] < e_hat[failed]) failed = fs.isolated[k];
    if (e_solved_ < 0 || std::abs(e_hat[failed] - e_solved_) > 0.02) {
      status_.equilibrium = solve_spin_equilibrium(a_, e_hat, failed, params_.spin);
      e_solved_ = e_hat[failed];
      thrust_eq_max_N_ = 0.0;
      if (status_.equilibrium.ok) {
        double scale = std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i) {
          const double r = status_.equilibrium.rotor_rpm[i];
          const double hr = params_.reduced_speed_headroom;
          if (r > 1.0) scale = std::min(scale, hr * hr * w2max_[i] / (r * r));
        }
        thrust_eq_max_N_ = status_.equilibrium.thrust_N * scale;
      }
    }
    const SpinEquilibrium& eq = status_.equilibrium;
    if (eq.ok) {
      const double spin_eq = eq.omega_B_radps.dot(eq.n_B);  // signed
      double lambda = 1.0;
      if (params_.spin_schedule && std::abs(spin_eq) > 1e-6) {
        const double x = std::clamp(w.dot(eq.n_B) / spin_eq, 0.0, 1.0);
        lambda = std::pow(x, params_.spin_schedule_exponent);
      }
      n_B = (Vec3::UnitZ() * (1.0 - lambda) + eq.n_B * lambda).normalized();
      thrust_avail = (1.0 - lambda) * status_.thrust_free_N + lambda * thrust_eq_max_N_;
    }
  }
  status_.n_B = n_B;
  status_.spin_radps = w.dot(n_B);

  // 4. Position loop -> specific force f (NED), thrust along n_B.
  const double nz = std::max(n_B.z(), 0.2);
  // (In reduced attitude the headroom is in the equilibrium scaling instead of thrust_margin.)
  status_.thrust_limit_N = thrust_avail * nz * (reduced ? 1.0 : 1.0 - params_.thrust_margin);
  Vec3 p_pos = obs.p_W_m, v_pos = obs.v_W_mps;
  const Mat3 R = obs.q_WB.toRotationMatrix();
  const double spin = w.dot(n_B);
  if (reduced && params_.remove_coning && std::abs(spin) > params_.coning_min_spin_radps) {
    // Horizontal specific force of the thrust off the spin axis (last thrust command).
    const Vec3 off = R * (Vec3::UnitZ() - n_B * n_B.z());
    Vec3 a_c = -(status_.thrust_cmd_N / a_.body().mass_kg) * off;
    a_c.z() = 0.0;
    // The body spins about n_B; in the world that is about the vertical at rate spin * sign.
    const double Om = spin * (R * n_B).z();
    p_pos -= -a_c / (Om * Om);
    v_pos -= -Vec3::UnitZ().cross(a_c) / Om;
  }
  int lost = 0;
  for (int i = 0; i < n; ++i) lost += e_hat[i] < params_.fdi.lost_threshold ? 1 : 0;
  const bool dual = reduced && lost >= 2;
  if (dual && !dual_) position_dual_.reset(position_reduced_.status().integral_mps2);
  dual_ = dual;
  PositionPid& pos = dual ? position_dual_ : (reduced ? position_reduced_ : position_);
  pos.update(p_pos, v_pos, ref, status_.thrust_limit_N);
  const Vec3 a_ach = pos.status().accel_achievable_mps2;
  const Vec3 f(-a_ach.x(), -a_ach.y(), a_.body().gravity_mps2 - a_ach.z());
  const double fn = std::max(f.norm(), 1e-6);
  const double thrust_cmd = a_.body().mass_kg * fn / nz;
  status_.thrust_cmd_N = thrust_cmd;
  status_.p_ref_W_m = ref.p_W_m;

  // 5. Reduced attitude: h = R^T f/|f| onto n_B; omega_cmd = (omega . n) n + k theta axis.
  const Vec3 h = R.transpose() * (f / fn);
  Vec3 e = n_B.cross(h);
  const double en = e.norm(), c = n_B.dot(h);
  const double theta = std::atan2(en, c);
  Vec3 axis = Vec3::Zero();
  if (en > 1e-9)
    axis = e / en;
  else if (c < 0)
    axis = (Vec3::UnitX() - n_B * n_B.x()).normalized();  // upside down: any axis
  const double k_tilt = dual ? params_.dual_loss_tilt_gain_1ps
                             : (reduced ? params_.reduced_tilt_gain_1ps : params_.tilt_gain_1ps);
  Vec3 w_perp = k_tilt * theta * axis;
  const double wp = w_perp.norm();
  if (wp > params_.tilt_rate_limit_radps) w_perp *= params_.tilt_rate_limit_radps / wp;
  Vec3 w_cmd = w.dot(n_B) * n_B + w_perp;
  if (!reduced) {
    const double yaw_err = math::wrap_pi(ref.yaw_rad - obs.euler_rad.z());
    w_cmd.z() = std::clamp(params_.yaw_gain_1ps * yaw_err + ref.yaw_rate_radps,
                           -params_.yaw_rate_limit_radps, params_.yaw_rate_limit_radps);
  }
  if (reduced && params_.coupling_assist) w_cmd += assist_radps_;
  status_.rate_cmd_radps = w_cmd;

  // 6. Rate loop and INDI with the estimated effectiveness.
  const FaultMonitorParams& fdi = params_.fdi;
  if (fs.new_fault >= 0 || (fs.candidate >= 0 && fs.candidate_de <= -params_.suspect_loss &&
                            fs.candidate_explained >= fdi.explained_min &&
                            fs.residual_norm >= fdi.residual_floor_radps2))
    severe_until_s_ = obs.t_s + params_.severe_hold_s;
  bool severe = reduced || obs.t_s < severe_until_s_;
  for (int k = 0; k < fs.n_isolated && !severe; ++k)
    severe = e_hat[fs.isolated[k]] < params_.severe_effectiveness;
  const Vec3& k_rate = severe ? params_.rate_gain_1ps : params_.held_rate_gain_1ps;
  const Vec3 nu = k_rate.cwiseProduct(w_cmd - w);
  Wrench act = Wrench::Zero();
  const RotorVector& w2f = monitor_.w2_f();
  for (int i = 0; i < n; ++i) act += a_.B().col(i) * (e_hat[i] * w2f[i]);
  const Vec3 M =
      params_.indi_model_terms
          ? Vec3(a_.body().inertia_kgm2.cwiseProduct(nu - fs.residual_moment_radps2) -
                 monitor_.nonrotor_moment(w, rpm))
          : Vec3(act.tail<3>() + a_.body().inertia_kgm2.cwiseProduct(nu - monitor_.wdot_f()));
  status_.moment_cmd_Nm = M;

  // 7. Allocation: roll/pitch > thrust > yaw; lost rotors preferred off.
  Wrench weights = params_.allocation.weights();
  if (reduced) weights[3] = params_.reduced_yaw_weight;
  double tsum = 0.0;
  for (int i = 0; i < n; ++i) tsum += e_hat[i] * a_.B()(0, i) * w2max_[i];
  const double u_share = tsum > 0 ? std::clamp(thrust_cmd / tsum, 0.0, 1.0) : 0.0;
  RotorVector u_pref(n);
  for (int i = 0; i < n; ++i)
    u_pref[i] = e_hat[i] < params_.fdi.lost_threshold ? alloc_.u_min()[i] : u_share;
  const WlsResult& res = alloc_.allocate(Wrench(thrust_cmd, M.x(), M.y(), M.z()), weights, u_pref);
  RotorVector cmd = res.omega_cmd_rpm;
  for (int i = 0; i < n; ++i)
    if (e_hat[i] < params_.fdi.lost_threshold) cmd[i] = a_.speed_min_rpm()[i];
  last_cmd_ = cmd;
  if (reduced && params_.coupling_assist) {
    // Deficit of the allocated roll/pitch acceleration, asked of the other axis next step:
    // nu minus what the allocated moment gives, (M_alloc + D)/I + r_M = nu - (M - M_alloc)/I.
    const Vec3 Mach = res.wrench.tail<3>();
    const Vec3 deficit = nu - (Mach - (M - a_.body().inertia_kgm2.cwiseProduct(nu)))
                                  .cwiseQuotient(a_.body().inertia_kgm2);
    // How q drives p' and p drives q': entries (0, 1) and (1, 0) of
    // model::moment_balance_jacobian, written for axial rotors in the order the envelope's
    // numbers were computed in (the jacobian itself for canted ones).
    const Vec3& I = a_.body().inertia_kgm2;
    double cp = 0.0, cq = 0.0;
    if (a_.axial()) {
      double omega_r = 0.0;
      for (int i = 0; i < n; ++i) omega_r += a_.spin()[i] * rpm[i];
      omega_r *= kRpmToRadps;
      const double JT = a_.rotor_inertia_kgm2();
      cp = ((I[1] - I[2]) * w.z() + JT * omega_r) / I[0];  // p' per q
      cq = ((I[2] - I[0]) * w.z() - JT * omega_r) / I[1];  // q' per p
    } else {
      const Mat3 D = model::moment_balance_jacobian(I, a_.body().drag_rotational_Nms2, w,
                                                    a_.rotor_momentum(rpm));
      cp = D(0, 1) / I[0];
      cq = D(1, 0) / I[1];
    }
    Vec3 target = Vec3::Zero();
    const double lim = params_.coupling_rate_limit_radps, cmin = params_.coupling_min_1ps;
    if (std::abs(cp) > cmin) target.y() = std::clamp(deficit.x() / cp, -lim, lim);
    if (std::abs(cq) > cmin) target.x() = std::clamp(deficit.y() / cq, -lim, lim);
    const double a = std::min(1.0, dt_s_ / params_.coupling_time_constant_s);
    assist_radps_ += a * (target - assist_radps_);
  } else {
    assist_radps_.setZero();
  }
  for (int i = 0; i < n; ++i)  // Eq. 5 exact for the held command
    actuator_rpm_[i] = cmd[i] + (actuator_rpm_[i] - cmd[i]) * actuator_decay_;

  // 8. Commanded Euler angles for the metrics (NaN yaw once yaw is given up).
  const double yaw = reduced ? obs.euler_rad.z() : ref.yaw_rad;
  const ThrustAttitude ta = invert_thrust_attitude(a_ach, std::sin(yaw), std::cos(yaw),
                                                   a_.body().mass_kg, a_.body().gravity_mps2);
  status_.euler_cmd_rad =
      Vec3(ta.roll_rad, ta.pitch_rad, reduced ? std::numeric_limits<double>::quiet_NaN() : yaw);
  return cmd;
}

std::vector<std::string> FtcIndiController::telemetry_names() const {
  std::vector<std::string> names = {"ftc_mode"};
  for (int i = 0; i < a_.n_rotors(); ++i) names.push_back("eff_hat" + std::to_string(i + 1));
  const char* rest[] = {"x_ref_m",      "y_ref_m",       "z_ref_m",         "fdi_candidate",
                        "fdi_de",       "fdi_explained", "fdi_residual",    "res_p_radps2",
                        "res_q_radps2", "res_r_radps2",  "res_thrust_mps2", "n_tilt_rad",
                        "spin_radps",   "thrust_cmd_N",  "thrust_limit_N",  "p_cmd_radps",
                        "q_cmd_radps",  "r_cmd_radps",   "mx_cmd_Nm",       "my_cmd_Nm",
                        "mz_cmd_Nm",    "acai_yaw",      "acai_no_yaw"};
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
}

FaultDiagnosis FtcIndiController::diagnosis() const {
  FaultDiagnosis d;
  const FaultMonitorStatus& fs = monitor_.status();
  if (fs.n_isolated > 0) {
    d.detected_rotor = fs.isolated[0];
    d.detection_time_s = fs.first_detection_s;
  }
  d.effectiveness_estimate = monitor_.effectiveness();
  return d;
}

}  // namespace rotorftc::control::ftc
