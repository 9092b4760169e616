#include "rotorftc/control/ftc/latency_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/control/ftc/fault_monitor.hpp"
#include "rotorftc/math/steps.hpp"

namespace rotorftc::control::ftc {

void LatencyParams::validate(double dt_s) const {
  param::check_fields(*this);
  if (from_scenario) {
    const char* both = "0 with latency.from_scenario (the scenario's delays are used)";
    detail::require(gyro_s == 0.0, "gyro_s", gyro_s, both);
    detail::require(rotor_speed_s == 0.0, "rotor_speed_s", rotor_speed_s, both);
    detail::require(actuator_s == 0.0, "actuator_s", actuator_s, both);
  }
  const int max = LatencyPredictor::kMaxSteps;
  const std::string expected = "at most " + std::to_string(max) + " control steps (" +
                               std::to_string(max * dt_s) + " s at controller.rate_hz)";
  detail::require(math::steps_at_or_after(gyro_s, dt_s) <= max, "gyro_s", gyro_s, expected.c_str());
  detail::require(math::steps_at_or_after(gyro_compensated_s(), dt_s) <= max, "gyro_uncertainty_s",
                  gyro_uncertainty_s, (expected + " with gyro_s").c_str());
  detail::require(math::steps_at_or_after(gyro_predicted_s(), dt_s) <= max, "gyro_lead_s",
                  gyro_lead_s, (expected + " with gyro_s and gyro_uncertainty_s").c_str());
  detail::require(math::steps_at_or_after(rotor_speed_s, dt_s) <= max, "rotor_speed_s",
                  rotor_speed_s, expected.c_str());
  detail::require(math::steps_at_or_after(actuator_s, dt_s) <= max, "actuator_s", actuator_s,
                  expected.c_str());
}

LatencyPredictor::LatencyPredictor(const model::Airframe& airframe, const LatencyParams& params,
                                   double dt_s, double actuator_decay)
    : a_(airframe),
      dt_s_(dt_s),
      decay_(actuator_decay),
      // Rounded up: a sample or command that late is served at the first control step at or
      // after it, by the sensor stages as by the actuator stage.
      n_g_(math::steps_at_or_after(params.gyro_compensated_s(), dt_s)),
      n_p_(math::steps_at_or_after(params.gyro_predicted_s(), dt_s)),
      n_t_(math::steps_at_or_after(params.rotor_speed_s, dt_s)),
      n_a_(math::steps_at_or_after(params.actuator_s, dt_s)),
      inv_I_(airframe.body().inertia_kgm2.cwiseInverse()) {
  const RotorVector zero = RotorVector::Zero(a_.n_rotors());
  reset(Vec3::Zero(), Vec3::Zero(), zero);
}

void LatencyPredictor::reset(const Vec3& gyro, const Vec3& accel, const RotorVector& rpm) {
  cmd_.fill(rpm);
  model_.fill(rpm);
  tele_.fill(rpm);
  gyro_.fill(gyro);
  accel_.fill(accel);
  base_ = rpm;
  base_lag_ = 0;
  aligned_.gyro = gyro;
  aligned_.accel = accel;
  aligned_.rpm = rpm;
}

const LatencyPredictor::Aligned& LatencyPredictor::align(const Vec3& gyro, const Vec3& accel,
                                                         const RotorVector* telemetry) {
  gyro_.push(gyro);
  accel_.push(accel);
  if (telemetry == nullptr) {
    // The actuator model (Eq. 5, exact for a held command): the motors took the command issued
    // n_a + 1 steps ago over the last step.
    const RotorVector& c = cmd_.at(n_a_);
    model_.push(c + (model_.at(0) - c) * decay_);
    aligned_.gyro = gyro;
    aligned_.accel = accel;
    aligned_.rpm = model_.at(n_g_);
    base_ = model_.at(0);
    base_lag_ = 0;
    return aligned_;
  }
  tele_.push(*telemetry);
  if (n_t_ >= n_g_) {  // telemetry the older: the gyro goes back to its time
    aligned_.gyro = gyro_.at(n_t_ - n_g_);
    aligned_.accel = accel_.at(n_t_ - n_g_);
    aligned_.rpm = tele_.at(0);
  } else {
    aligned_.gyro = gyro;
    aligned_.accel = accel;
    aligned_.rpm = tele_.at(n_g_ - n_t_);
  }
  base_ = tele_.at(0);
  base_lag_ = n_t_;
  return aligned_;
}

void LatencyPredictor::predict(const Vec3& gyro, const Quat& q_WB, const RotorVector& e_hat,
                               const Vec3& r_M, const FaultMonitor& monitor, bool lead,
                               Prediction* out) const {
  const int n = a_.n_rotors();
  const int n_p = lead ? n_p_ : n_g_;
  RotorVector R = base_, u(n);
  Vec3 w = gyro;
  Quat q = q_WB;
  // Step m (relative to this one, k = 0) runs from the older of the two samples to k + n_a - 1:
  // the rates advance from m = -n_p on (n_p = n_g, or with `lead` n_g plus the lead: the gyro
  // sample taken that old), the rotor speeds from m = -base_lag_ on, driven by the command
  // issued at m - n_a (n_a - 1 - m steps before the last one). Before the telemetry's time (a
  // gyro older than it), the speeds are held at the telemetry's.
  for (int m = -std::max(base_lag_, n_p); m < n_a_; ++m) {
    if (m >= -n_p) {
      for (int i = 0; i < n; ++i) u[i] = e_hat[i] * R[i] * R[i];
      const Vec3 M = a_.B().bottomRows<3>() * u + monitor.nonrotor_moment(w, R);
      const Vec3 w_next = w + dt_s_ * (inv_I_.cwiseProduct(M) + r_M);
      const Vec3 turn = 0.5 * dt_s_ * (w + w_next);  // body-frame rotation over the step
      const double a = turn.norm();
      if (a > 0.0) q = (q * Quat(Eigen::AngleAxisd(a, turn / a))).normalized();
      w = w_next;
    }
    if (m >= -base_lag_) {
      const RotorVector& c = cmd_.at(n_a_ - 1 - m);
      R = c + (R - c) * decay_;
    }
  }
  out->w = w;
  out->q = q;
  out->rpm = R;
}

void LatencyPredictor::push_command(const RotorVector& cmd) { cmd_.push(cmd); }

}  // namespace rotorftc::control::ftc
