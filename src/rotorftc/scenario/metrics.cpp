#include "rotorftc/scenario/metrics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rotorftc/math/rotation.hpp"
#include "rotorftc/text/format.hpp"
#include <stdexcept>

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
  // The true attitude: the controller's (the runner computed it) unless it flies on an estimate.
  const Vec3 euler = cfg_.estimated ? math::euler_from_quat(s.q_WB) : obs_.euler_rad;
  if (cfg_.estimated) {
    sum_est_p2_ += (s.p_W_m - obs_.p_W_m).squaredNorm();
    sum_est_v2_ += (s.v_W_mps - obs_.v_W_mps).squaredNorm();
    const double c = std::min(1.0, std::fabs(obs_.q_WB.dot(s.q_WB)));
    const double angle = 2.0 * std::acos(c);
    sum_est_att2_ += angle * angle;
  }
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
  if (cfg_.estimated) {
    m_.estimate_position_rmse_m = std::sqrt(sum_est_p2_ / n);
    m_.estimate_velocity_rmse_mps = std::sqrt(sum_est_v2_ / n);
    m_.estimate_attitude_rmse_rad = std::sqrt(sum_est_att2_ / n);
  }
  if (frame_ != nullptr && frame_->imu_clipped_count > 0 && frame_->imu_count > 0)
    m_.imu_clipped_fraction =
        static_cast<double>(frame_->imu_clipped_count) / static_cast<double>(frame_->imu_count);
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
  m_.isolated_rotors.assign(d.isolated.begin(), d.isolated.begin() + d.n_isolated);
  if (d.isolates) {
    // Every rotor isolated at any time, also one the controller cleared later: false
    // isolations are those without a fault of their own, and isolation_correct asks whether
    // they are exactly the faulted rotors (a healed fault isolated and cleared is correct).
    std::uint32_t ever = d.ever_isolated;
    for (const int i : m_.isolated_rotors) ever |= 1u << i;
    m_.false_isolations = std::popcount(ever & ~cfg_.faulted_rotors);
    // First isolation before the first rotor fault (NaN onset: there is none, so any).
    m_.false_alarm = ever != 0 && !(d.detection_time_s >= cfg_.rotor_fault_onset_s);
    m_.isolation_correct = ever == cfg_.faulted_rotors ? 1.0 : 0.0;
  }
}

namespace {

MetricSpec text(const char* name, const char* doc, MetricType t, OverRuns over,
                std::string Metrics::*member) {
  MetricSpec m{name, "", doc, t, over};
  m.text = member;
  m.tables = t == MetricType::kText;
  return m;
}
MetricSpec number(const char* name, const char* unit, const char* doc, bool optional,
                  double Metrics::*member, OverRuns over = OverRuns::kSpread) {
  MetricSpec m{name, unit, doc, optional ? MetricType::kOptionalNumber : MetricType::kNumber, over};
  m.number = member;
  return m;
}
MetricSpec per_rotor(const char* name, const char* unit, const char* doc, OverRotors rotors,
                     std::vector<double> Metrics::*member) {
  MetricSpec m{name, unit, doc, MetricType::kPerRotor, OverRuns::kSpread, rotors};
  m.per_rotor = member;
  return m;
}

void add_recovery_and_diagnosis(std::vector<MetricSpec>& v);
void add_estimation(std::vector<MetricSpec>& v);

// The flight metrics, in metrics.json order.
std::vector<MetricSpec> make_specs() {
  using M = Metrics;
  std::vector<MetricSpec> v;
  v.push_back(text("status",
                   "completed, diverged (non-finite state or speed/rate/distance guards), crashed "
                   "(altitude below `sim.crash_altitude_m`) or lost_control (upside down for more "
                   "than `sim.max_inverted_s` in total, or at the end: a tumbling vehicle never "
                   "counts as completed)",
                   MetricType::kText, OverRuns::kCountByValue, &M::status));
  v.push_back(number("status_time_s", "s", "when the run ended", false, &M::status_time_s,
                     OverRuns::kNone));
  v.push_back(text("status_reason",
                   "why it stopped early (left out when it did not; runs.csv: `message`)",
                   MetricType::kOptionalText, OverRuns::kNone, &M::status_reason));
  v.push_back(number("fault_onset_s", "s", "first fault onset (null: no fault)", true,
                     &M::fault_onset_s, OverRuns::kNone));
  v.push_back(number("position_rmse_m", "m", "RMS of abs(p - p_ref) after `metrics.settle_time_s`",
                     false, &M::position_rmse_m));
  v.push_back(number("position_rmse_after_fault_m", "m",
                     "the same from the fault onset to the end (null: no fault, or it starts after "
                     "the flight ends)",
                     true, &M::position_rmse_after_fault_m));
  v.push_back(number("max_position_error_m", "m", "largest abs(p - p_ref)", false,
                     &M::max_position_error_m));
  v.push_back(number("max_position_error_after_fault_m", "m",
                     "largest abs(p - p_ref) from the fault onset on (null: no fault)", true,
                     &M::max_position_error_after_fault_m));
  v.push_back(number("max_altitude_loss_m", "m",
                     "largest distance below the reference altitude after the onset (null: no "
                     "fault)",
                     true, &M::max_altitude_loss_m));
  v.push_back(number("position_rmse_settled_m", "m",
                     "RMS position error from `metrics.settle_after_fault_s` (default 5 s) after "
                     "the onset to the end (null: no fault, or the flight ended before)",
                     true, &M::position_rmse_settled_m));
  v.push_back(number("attitude_rmse_rad", "rad",
                     "RMS of the norm of (Euler command - Euler), yaw wrapped", false,
                     &M::attitude_rmse_rad));
  v.push_back(number("yaw_rmse_rad", "rad", "RMS yaw error", false, &M::yaw_rmse_rad));
  v.push_back(number("max_tilt_rad", "rad", "largest angle between body z and vertical", false,
                     &M::max_tilt_rad));
  v.push_back(per_rotor("rotor_speed_max_rpm", "rpm", "per rotor: its largest speed",
                        OverRotors::kMax, &M::rotor_speed_max_rpm));
  v.push_back(per_rotor("rotor_speed_mean_rpm", "rpm", "per rotor: its mean speed",
                        OverRotors::kMean, &M::rotor_speed_mean_rpm));
  v.push_back(per_rotor("rotor_saturation_fraction", "1",
                        "per rotor: the fraction of controller steps its command sat at a speed "
                        "limit (within 0.5 rpm)",
                        OverRotors::kMax, &M::rotor_saturation_fraction));
  add_recovery_and_diagnosis(v);
  add_estimation(v);
  return v;
}

// What the controller was told against the truth, and the IMU's clipping (docs/sensing.md):
// left out of metrics.json where they do not apply, so that the metrics.json of flights on the
// true state whose IMU never clipped stays as it was. The estimation errors are columns of
// runs.csv and seeds.csv as well (empty for estimator.type truth), so that a campaign on an
// estimator reports them; the clipping is metrics.json only.
void add_estimation(std::vector<MetricSpec>& v) {
  using M = Metrics;
  const auto omitted_when_nan = [&v](MetricSpec m, bool tables) {
    m.tables = tables;
    m.omit_nan = true;
    v.push_back(m);
  };
  omitted_when_nan(number("estimate_position_rmse_m", "m",
                          "RMS of abs(p_estimate - p) at control steps: the estimate the "
                          "controller flew on against the truth of the same step, so with its "
                          "latency (left out for `estimator.type` truth; an empty cell in "
                          "runs.csv)",
                          true, &M::estimate_position_rmse_m),
                   true);
  omitted_when_nan(number("estimate_velocity_rmse_mps", "m/s", "the same for the velocity", true,
                          &M::estimate_velocity_rmse_mps),
                   true);
  omitted_when_nan(number("estimate_attitude_rmse_rad", "rad",
                          "the same for the attitude, the angle of q_estimate^-1 q", true,
                          &M::estimate_attitude_rmse_rad),
                   true);
  omitted_when_nan(number("imu_clipped_fraction", "1",
                          "the fraction of IMU samples with an axis at its range "
                          "(`sensors.gyro.range_radps`, `sensors.accel.range_mps2`; left out "
                          "when none clipped; metrics.json only)",
                          true, &M::imu_clipped_fraction),
                   false);
}

// The recovery, the step count and the controller's diagnosis (metrics.json only).
void add_recovery_and_diagnosis(std::vector<MetricSpec>& v) {
  using M = Metrics;
  MetricSpec rec{"recovered", "",
                 "after the fault, the RMS position error over a sliding "
                 "`metrics.recovery_window_s` (default 1 s) ended inside `metrics.recovery_band_m` "
                 "(default 0.1 m), and the flight completed. The window keeps turbulence's brief "
                 "excursions from counting as a lost vehicle",
                 MetricType::kBool, OverRuns::kShareTrue};
  rec.flag = &M::recovered;
  v.push_back(rec);
  v.push_back(number("recovery_time_s", "s",
                     "from the onset to the last time the windowed RMS error was outside the band "
                     "(0: never; null: no fault or not recovered)",
                     true, &M::recovery_time_s));
  MetricSpec steps{"control_steps", "", "controller steps in the run", MetricType::kCount,
                   OverRuns::kNone};
  steps.count = &M::control_steps;
  v.push_back(steps);
  MetricSpec det{"detected_rotor", "",
                 "the rotor the controller isolated, 1-based (null: none, or a controller without "
                 "detection; metrics.json only)",
                 MetricType::kRotorIndex, OverRuns::kNone};
  det.index = &M::detected_rotor;
  det.tables = false;
  v.push_back(det);
  MetricSpec delay = number("detection_delay_s", "s",
                            "the controller's first detection minus the true onset (null: none; "
                            "metrics.json only)",
                            true, &M::detection_delay_s, OverRuns::kNone);
  delay.tables = false;
  v.push_back(delay);
  MetricSpec eff{"effectiveness_estimate", "1",
                 "the controller's final estimate, one per rotor (null: not estimated; "
                 "metrics.json only)",
                 MetricType::kOptionalPerRotor, OverRuns::kNone};
  eff.per_rotor = &M::effectiveness_estimate;
  eff.tables = false;
  v.push_back(eff);
  // Isolation scored against the truth: columns of runs.csv, so that a campaign counts them.
  MetricSpec alarm{"false_alarm", "",
                   "the controller isolated a rotor before the first rotor fault's onset, or in "
                   "a flight with no rotor fault, also if it cleared it later (false for "
                   "controllers without isolation)",
                   MetricType::kBool, OverRuns::kShareTrue};
  alarm.flag = &M::false_alarm;
  v.push_back(alarm);
  MetricSpec iso{"isolated_rotors", "",
                 "every rotor the controller holds isolated at the end, 1-based, in the order it "
                 "isolated them (runs.csv: one cell, numbers separated by spaces; empty: none); "
                 "an isolation cleared later (controller.ftc.fdi.clear_effectiveness) is not "
                 "in it",
                 MetricType::kRotorList, OverRuns::kNone};
  iso.rotors = &M::isolated_rotors;
  v.push_back(iso);
  MetricSpec wrong{"false_isolations", "",
                   "rotors isolated at any time that have no fault (a healthy rotor blamed), also "
                   "one cleared later",
                   MetricType::kCount, OverRuns::kNone};
  wrong.count = &M::false_isolations;
  v.push_back(wrong);
  v.push_back(number("isolation_correct", "1",
                     "1 when the rotors isolated (at any time, also if cleared later) are exactly the "
                     "rotors with a fault (a fault on "
                     "the rotor or its actuator, a non-zero loss, starting before the end), 0 "
                     "otherwise, a small loss left unisolated included; null: a controller "
                     "without isolation. Its mean over runs is the share isolated correctly",
                     true, &M::isolation_correct));
}

std::string cell_number(double v) { return std::isfinite(v) ? text::shortest_text(v) : ""; }

}  // namespace

const std::vector<std::string>& flight_statuses() {
  static const std::vector<std::string> all = {
      sim::to_string(sim::Status::kCompleted), sim::to_string(sim::Status::kDiverged),
      sim::to_string(sim::Status::kCrashed), sim::to_string(sim::Status::kLostControl)};
  return all;
}

const std::vector<MetricSpec>& metric_specs() {
  static const std::vector<MetricSpec> specs = make_specs();
  return specs;
}

const MetricSpec* find_metric(const std::string& name) {
  for (const auto& m : metric_specs())
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> metric_columns(int rotor_columns) {
  std::vector<std::string> cols;
  for (const auto& m : metric_specs()) {
    if (!m.tables) continue;
    if (m.type == MetricType::kPerRotor) {
      for (int i = 1; i <= rotor_columns; ++i) cols.push_back(m.name + "_" + std::to_string(i));
    } else {
      cols.push_back(m.name);
    }
  }
  return cols;
}

std::vector<std::string> metric_cells(const Metrics& m, int rotor_columns) {
  std::vector<std::string> cells;
  for (const auto& s : metric_specs()) {
    if (!s.tables) continue;
    switch (s.type) {
      case MetricType::kText:
      case MetricType::kOptionalText:
        cells.push_back(m.*s.text);
        break;
      case MetricType::kNumber:
        cells.push_back(text::shortest_text(m.*s.number));
        break;
      case MetricType::kOptionalNumber:
        cells.push_back(cell_number(m.*s.number));
        break;
      case MetricType::kBool:
        cells.push_back(m.*s.flag ? "true" : "false");
        break;
      case MetricType::kCount:
        cells.push_back(std::to_string(m.*s.count));
        break;
      case MetricType::kRotorIndex:
        cells.push_back(m.*s.index >= 0 ? std::to_string(m.*s.index + 1) : "");
        break;
      case MetricType::kRotorList: {
        std::string cell;
        for (const int i : m.*s.rotors) cell += (cell.empty() ? "" : " ") + std::to_string(i + 1);
        cells.push_back(cell);
        break;
      }
      case MetricType::kPerRotor:
      case MetricType::kOptionalPerRotor: {
        const std::vector<double>& v = m.*s.per_rotor;
        if (v.size() > static_cast<std::size_t>(std::max(rotor_columns, 0)))
          throw std::invalid_argument(s.name + ": " + std::to_string(v.size()) +
                                      " rotors, more than the table's " +
                                      std::to_string(rotor_columns) + " rotor columns");
        for (int i = 0; i < rotor_columns; ++i)
          cells.push_back(static_cast<std::size_t>(i) < v.size()
                              ? text::shortest_text(v[static_cast<std::size_t>(i)])
                              : std::string());
        break;
      }
    }
  }
  return cells;
}

namespace {

nlohmann::json json_value(const Metrics& m, const MetricSpec& s) {
  using nlohmann::json;
  switch (s.type) {
    case MetricType::kText:
    case MetricType::kOptionalText:
      return m.*s.text;
    case MetricType::kNumber:
      return m.*s.number;
    case MetricType::kOptionalNumber:
      return std::isfinite(m.*s.number) ? json(m.*s.number) : json(nullptr);
    case MetricType::kBool:
      return m.*s.flag;
    case MetricType::kCount:
      return m.*s.count;
    case MetricType::kRotorIndex:
      return m.*s.index >= 0 ? json(m.*s.index + 1) : json(nullptr);
    case MetricType::kPerRotor:
      return m.*s.per_rotor;
    case MetricType::kOptionalPerRotor:
      return (m.*s.per_rotor).empty() ? json(nullptr) : json(m.*s.per_rotor);
    case MetricType::kRotorList: {
      json a = json::array();
      for (const int i : m.*s.rotors) a.push_back(i + 1);
      return a;
    }
  }
  return nullptr;
}

// Keys of metrics.json that are not metrics: who flew, and the vehicle's limits for the figures.
constexpr const char* kContextRows[][3] = {
    {"scenario", "", "scenario name (first key)"},
    {"n_rotors", "", "the vehicle's rotor count (after the metrics)"},
    {"limits", "",
     "rotor_speed_max_rpm, thrust_max_N, moment_x/y/z_max_Nm and moment_xy_max_Nm (Eq. 9-10 "
     "generalised), for the figures"}};

}  // namespace

std::string metrics_json(const Metrics& m, const std::string& scenario_name,
                         const model::Airframe& airframe) {
  using nlohmann::json;
  json j;
  j["scenario"] = scenario_name;
  for (const auto& s : metric_specs()) {
    if (s.type == MetricType::kOptionalText && (m.*s.text).empty()) continue;
    if (s.omit_nan && std::isnan(m.*s.number)) continue;
    j[s.name] = json_value(m, s);
  }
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

std::string metrics_doc_markdown() {
  auto over = [](const MetricSpec& s) -> std::string {
    std::string runs;
    switch (s.over_runs) {
      case OverRuns::kCountByValue:
        runs = "counted by value";
        break;
      case OverRuns::kShareTrue:
        runs = "share of true";
        break;
      case OverRuns::kSpread:
        runs = "mean, min, max over completed runs";
        break;
      case OverRuns::kNone:
        runs = "";
        break;
    }
    if (s.over_rotors == OverRotors::kMax) runs += "; largest rotor";
    if (s.over_rotors == OverRotors::kMean) runs += "; mean of the rotors";
    return runs;
  };
  auto columns = [](const MetricSpec& s) -> std::string {
    if (!s.tables) return "";
    if (s.type == MetricType::kPerRotor) return s.name + "_1 .. " + s.name + "_N";
    return s.name;
  };
  std::string t =
      "| key | unit | meaning | runs.csv, seeds.csv | over runs; over rotors "
      "|\n|---|---|---|---|---|\n";
  auto row = [&t](const std::string& a, const std::string& b, const std::string& c,
                  const std::string& d, const std::string& e) {
    t += "| " + a + " | " + b + " | " + c + " | " + d + " | " + e + " |\n";
  };
  row(kContextRows[0][0], kContextRows[0][1], kContextRows[0][2], "", "");
  for (const auto& s : metric_specs()) row(s.name, s.unit, s.doc, columns(s), over(s));
  for (int i = 1; i < 3; ++i)
    row(kContextRows[i][0], kContextRows[i][1], kContextRows[i][2], "", "");
  return t;
}

}  // namespace rotorftc::scenario
