#include "rotorftc/scenario/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::scenario {

MetricsAccumulator::MetricsAccumulator(const control::CascadeController& controller,
                                       double fault_onset_s, double speed_min_rpm,
                                       double speed_max_rpm, double recovery_band_m,
                                       double settle_time_s, double recovery_window_s)
    : controller_(controller),
      speed_min_(speed_min_rpm),
      speed_max_(speed_max_rpm),
      band_(recovery_band_m),
      settle_(settle_time_s) {
  m_.fault_onset_s = fault_onset_s;
  const long n = std::lround(recovery_window_s / controller.dt_s());
  window_e2_.assign(static_cast<std::size_t>(std::max(1L, n)), 0.0);
}

void MetricsAccumulator::on_step(const sim::StepContext& ctx) {
  if (!ctx.control_step) return;
  const control::ControllerStatus& st = controller_.status();
  const model::PlantState& s = ctx.state;
  const double e = (s.p_W_m - st.p_ref_W_m).norm();
  const double e2 = e * e;
  const Vec3 euler =
      shared_ != nullptr && shared_->t_s == ctx.t_s ? shared_->euler_rad : math::euler_from_quat(s.q_WB);
  Vec3 de = st.euler_cmd_rad - euler;
  de[2] = math::wrap_pi(de[2]);
  const double t = ctx.t_s;
  ++m_.control_steps;
  if (t >= settle_) {
    sum_e2_ += e2;
    ++n_settled_;
  }
  m_.max_position_error_m = std::max(m_.max_position_error_m, e);
  sum_att2_ += de.squaredNorm();
  sum_yaw2_ += de[2] * de[2];
  const double tilt = std::acos(std::clamp(std::cos(euler[0]) * std::cos(euler[1]), -1.0, 1.0));
  m_.max_tilt_rad = std::max(m_.max_tilt_rad, tilt);
  for (int i = 0; i < 4; ++i) {
    const double w = s.rotor_speed_rpm[i];
    m_.rotor_speed_max_rpm[i] = std::max(m_.rotor_speed_max_rpm[i], w);
    sum_speed_[i] += w;
    const double c = ctx.input.rotor_cmd_rpm[i];
    if (c >= speed_max_ - 0.5 || c <= speed_min_ + 0.5) n_sat_[i] += 1;
  }
  if (m_.fault_onset_s >= 0 && t >= m_.fault_onset_s) {
    sum_e2_fault_ += e2;
    ++n_fault_;
    m_.max_position_error_after_fault_m = std::max(m_.max_position_error_after_fault_m, e);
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
    if (rms > band_) last_outside_band_s_ = t;
  }
}

void MetricsAccumulator::on_end(double t_s, sim::Status status) {
  m_.status = sim::to_string(status);
  m_.status_time_s = t_s;
  const double n = static_cast<double>(std::max<long>(m_.control_steps, 1));
  m_.position_rmse_m = std::sqrt(sum_e2_ / static_cast<double>(std::max<long>(n_settled_, 1)));
  m_.attitude_rmse_rad = std::sqrt(sum_att2_ / n);
  m_.yaw_rmse_rad = std::sqrt(sum_yaw2_ / n);
  for (int i = 0; i < 4; ++i) {
    m_.rotor_speed_mean_rpm[i] = sum_speed_[i] / n;
    m_.rotor_saturation_fraction[i] = n_sat_[i] / n;
  }
  if (m_.fault_onset_s >= 0 && n_fault_ > 0) {
    m_.position_rmse_after_fault_m = std::sqrt(sum_e2_fault_ / static_cast<double>(n_fault_));
    // Recovered: inside the band from some time on, and the flight completed.
    const bool inside_at_end = last_outside_band_s_ < t_s - 1e-9 - 2.0 * controller_.dt_s();
    m_.recovered = status == sim::Status::kCompleted && inside_at_end;
    m_.recovery_time_s = m_.recovered
                             ? std::max(0.0, last_outside_band_s_ < 0 ? 0.0 : last_outside_band_s_ - m_.fault_onset_s)
                             : std::nan("");
  } else if (m_.fault_onset_s >= 0) {
    m_.recovered = false;  // ended before the fault
    m_.recovery_time_s = std::nan("");
  }
}

std::string metrics_json(const Metrics& m, const std::string& scenario_name, const model::Mixer& mixer) {
  using nlohmann::json;
  auto opt = [](double v, bool present) { return present && std::isfinite(v) ? json(v) : json(nullptr); };
  const bool fault = m.fault_onset_s >= 0;
  json j;
  j["scenario"] = scenario_name;
  j["status"] = m.status;
  j["status_time_s"] = m.status_time_s;
  if (!m.status_reason.empty()) j["status_reason"] = m.status_reason;
  j["fault_onset_s"] = opt(m.fault_onset_s, fault);
  j["position_rmse_m"] = m.position_rmse_m;
  j["position_rmse_after_fault_m"] = opt(m.position_rmse_after_fault_m, fault);
  j["max_position_error_m"] = m.max_position_error_m;
  j["max_position_error_after_fault_m"] = opt(m.max_position_error_after_fault_m, fault);
  j["attitude_rmse_rad"] = m.attitude_rmse_rad;
  j["yaw_rmse_rad"] = m.yaw_rmse_rad;
  j["max_tilt_rad"] = m.max_tilt_rad;
  j["rotor_speed_max_rpm"] = m.rotor_speed_max_rpm;
  j["rotor_speed_mean_rpm"] = m.rotor_speed_mean_rpm;
  j["rotor_saturation_fraction"] = m.rotor_saturation_fraction;
  j["recovered"] = m.recovered;
  j["recovery_time_s"] = opt(m.recovery_time_s, fault);
  j["control_steps"] = m.control_steps;
  j["limits"] = {{"rotor_speed_max_rpm", mixer.speed_max_rpm()},
                 {"thrust_max_N", mixer.thrust_max_N()},
                 {"moment_xy_max_Nm", mixer.moment_xy_max_Nm()},
                 {"moment_z_max_Nm", mixer.moment_z_max_Nm()}};
  return j.dump(2) + "\n";
}

}  // namespace rotorftc::scenario
