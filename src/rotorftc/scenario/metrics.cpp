#include "rotorftc/scenario/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::scenario {

MetricsAccumulator::MetricsAccumulator(const control::Controller& controller,
                                       const control::ControllerObservation& obs,
                                       const model::Airframe& airframe, const MetricsConfig& config)
    : controller_(controller),
      obs_(obs),
      cfg_(config),
      n_(airframe.n_rotors()),
      speed_min_(airframe.speed_min_rpm()),
      speed_max_(airframe.speed_max_rpm()),
      sum_speed_(RotorVector::Zero(airframe.n_rotors())),
      n_sat_(RotorVector::Zero(airframe.n_rotors())) {
  m_.fault_onset_s = cfg_.fault_onset_s;
  m_.rotor_speed_max_rpm.assign(static_cast<std::size_t>(n_), 0.0);
  m_.rotor_speed_mean_rpm.assign(static_cast<std::size_t>(n_), 0.0);
  m_.rotor_saturation_fraction.assign(static_cast<std::size_t>(n_), 0.0);
  const long w = std::lround(cfg_.recovery_window_s / controller.dt_s());
  window_e2_.assign(static_cast<std::size_t>(std::max(1L, w)), 0.0);
}

void MetricsAccumulator::on_step(const sim::StepContext& ctx) {
  if (!ctx.control_step) return;
  const model::PlantState& s = ctx.state;
  const double e2 = (s.p_W_m - obs_.ref.p_W_m).squaredNorm();
  const double e = std::sqrt(e2);
  const Vec3& euler = obs_.euler_rad;  // of this state: the runner computed it for the controller
  Vec3 de = controller_.attitude_cmd_rad() - euler;
  de[2] = math::wrap_pi(de[2]);
  for (int k = 0; k < 3; ++k)
    if (std::isnan(de[k])) de[k] = 0.0;  // an axis the controller does not command
  const double t = ctx.t_s;
  ++m_.control_steps;
  if (t >= cfg_.settle_time_s) {
    sum_e2_ += e2;
    ++n_settled_;
  }
  m_.max_position_error_m = std::max(m_.max_position_error_m, e);
  sum_att2_ += de.squaredNorm();
  sum_yaw2_ += de[2] * de[2];
  // Tilt of the body z axis from the vertical, from R_WB(2, 2) = cos(phi) cos(theta).
  const double c22 = 1.0 - 2.0 * (s.q_WB.x() * s.q_WB.x() + s.q_WB.y() * s.q_WB.y());
  m_.max_tilt_rad = std::max(m_.max_tilt_rad, std::acos(std::clamp(c22, -1.0, 1.0)));
  for (int i = 0; i < n_; ++i) {
    const double w = s.rotor_speed_rpm[i];
    auto& mx = m_.rotor_speed_max_rpm[static_cast<std::size_t>(i)];
    mx = std::max(mx, w);
    sum_speed_[i] += w;
    const double c = ctx.input.rotor_cmd_rpm[i];
    if (c >= speed_max_[i] - 0.5 || c <= speed_min_[i] + 0.5) n_sat_[i] += 1;
  }
  if (m_.has_fault() && t >= m_.fault_onset_s) {
    sum_e2_fault_ += e2;
    ++n_fault_;
    m_.max_position_error_after_fault_m =
        n_fault_ == 1 ? e : std::max(m_.max_position_error_after_fault_m, e);
    // NED: below the reference altitude is z greater than the reference's.
    const double below = std::max(0.0, s.p_W_m.z() - obs_.ref.p_W_m.z());
    m_.max_altitude_loss_m = n_fault_ == 1 ? below : std::max(m_.max_altitude_loss_m, below);
    if (t >= m_.fault_onset_s + cfg_.settle_after_fault_s) {
      sum_e2_settled_fault_ += e2;
      ++n_settled_fault_;
    }
    // Sliding RMS over the recovery window, from the onset on: a running sum (outgoing value
    // out, incoming in), recomputed exactly each time the ring wraps so rounding cannot drift.
    window_sum_ += e2 - window_e2_[window_head_];
    window_e2_[window_head_] = e2;
    window_head_ = (window_head_ + 1) % window_e2_.size();
    window_fill_ = std::min(window_fill_ + 1, window_e2_.size());
    if (window_head_ == 0) {
      window_sum_ = 0.0;
      for (double v : window_e2_) window_sum_ += v;
    }
    const double rms = std::sqrt(std::max(window_sum_, 0.0) / static_cast<double>(window_fill_));
    if (rms > cfg_.recovery_band_m) last_outside_band_s_ = t;
  }
}

void MetricsAccumulator::on_end(double t_s, sim::Status status) {
  m_.status = sim::to_string(status);
  m_.status_time_s = t_s;
  const double n = static_cast<double>(std::max<long>(m_.control_steps, 1));
  m_.position_rmse_m = std::sqrt(sum_e2_ / static_cast<double>(std::max<long>(n_settled_, 1)));
  m_.attitude_rmse_rad = std::sqrt(sum_att2_ / n);
  m_.yaw_rmse_rad = std::sqrt(sum_yaw2_ / n);
  for (int i = 0; i < n_; ++i) {
    m_.rotor_speed_mean_rpm[static_cast<std::size_t>(i)] = sum_speed_[i] / n;
    m_.rotor_saturation_fraction[static_cast<std::size_t>(i)] = n_sat_[i] / n;
  }
  if (m_.has_fault() && n_fault_ > 0) {
    m_.position_rmse_after_fault_m = std::sqrt(sum_e2_fault_ / static_cast<double>(n_fault_));
    if (n_settled_fault_ > 0)
      m_.position_rmse_settled_m =
          std::sqrt(sum_e2_settled_fault_ / static_cast<double>(n_settled_fault_));
    // Recovered: inside the band from some time on, and the flight completed.
    const bool inside_at_end = last_outside_band_s_ < t_s - 1e-9 - 2.0 * controller_.dt_s();
    m_.recovered = status == sim::Status::kCompleted && inside_at_end;
    m_.recovery_time_s = m_.recovered ? std::max(0.0, last_outside_band_s_ < 0
                                                          ? 0.0
                                                          : last_outside_band_s_ - m_.fault_onset_s)
                                      : kNotApplicable;
  } else if (m_.has_fault()) {
    m_.recovered = false;  // ended before the fault
  }
  const control::FaultDiagnosis d = controller_.diagnosis();
  m_.detected_rotor = d.detected_rotor;
  if (d.detected_rotor >= 0 && m_.has_fault())
    m_.detection_delay_s = d.detection_time_s - m_.fault_onset_s;
  m_.effectiveness_estimate.assign(
      d.effectiveness_estimate.data(),
      d.effectiveness_estimate.data() + d.effectiveness_estimate.size());
}

std::string metrics_json(const Metrics& m, const std::string& scenario_name,
                         const model::Airframe& airframe) {
  using nlohmann::json;
  auto opt = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["scenario"] = scenario_name;
  j["status"] = m.status;
  j["status_time_s"] = m.status_time_s;
  if (!m.status_reason.empty()) j["status_reason"] = m.status_reason;
  j["fault_onset_s"] = opt(m.fault_onset_s);
  j["position_rmse_m"] = m.position_rmse_m;
  j["position_rmse_after_fault_m"] = opt(m.position_rmse_after_fault_m);
  j["max_position_error_m"] = m.max_position_error_m;
  j["max_position_error_after_fault_m"] = opt(m.max_position_error_after_fault_m);
  j["max_altitude_loss_m"] = opt(m.max_altitude_loss_m);
  j["position_rmse_settled_m"] = opt(m.position_rmse_settled_m);
  j["attitude_rmse_rad"] = m.attitude_rmse_rad;
  j["yaw_rmse_rad"] = m.yaw_rmse_rad;
  j["max_tilt_rad"] = m.max_tilt_rad;
  j["rotor_speed_max_rpm"] = m.rotor_speed_max_rpm;
  j["rotor_speed_mean_rpm"] = m.rotor_speed_mean_rpm;
  j["rotor_saturation_fraction"] = m.rotor_saturation_fraction;
  j["recovered"] = m.recovered;
  j["recovery_time_s"] = opt(m.recovery_time_s);
  j["control_steps"] = m.control_steps;
  j["detected_rotor"] = m.detected_rotor >= 0 ? json(m.detected_rotor + 1) : json(nullptr);
  j["detection_delay_s"] = opt(m.detection_delay_s);
  j["effectiveness_estimate"] =
      m.effectiveness_estimate.empty() ? json(nullptr) : json(m.effectiveness_estimate);
  j["n_rotors"] = airframe.n_rotors();
  const RotorVector& smax = airframe.speed_max_rpm();
  j["limits"] = {
      {"rotor_speed_max_rpm", smax.maxCoeff()},
      {"thrust_max_N", airframe.thrust_max_N()},
      {"moment_xy_max_Nm", std::min(airframe.moment_max_Nm()[0], airframe.moment_max_Nm()[1])},
      {"moment_x_max_Nm", airframe.moment_max_Nm()[0]},
      {"moment_y_max_Nm", airframe.moment_max_Nm()[1]},
      {"moment_z_max_Nm", airframe.moment_max_Nm()[2]}};
  return j.dump(2) + "\n";
}

}  // namespace rotorftc::scenario
