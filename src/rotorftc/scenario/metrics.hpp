#pragma once
// Flight metrics of a closed-loop run (metrics.json), accumulated at every controller step from
// the plant state and what the controller saw and commanded (through the Controller interface,
// whatever the controller). Metrics that do not apply (no fault, fault after the end) are NaN
// and written as null.
#include <limits>
#include <string>
#include <vector>

#include "rotorftc/control/controller.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::scenario {

inline constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

struct Metrics {
  std::string status = "running";  // completed | diverged | crashed
  double status_time_s = 0.0;
  std::string status_reason;
  double fault_onset_s = kNotApplicable;
  double position_rmse_m = 0.0;  // after metrics.settle_time_s
  double position_rmse_after_fault_m = kNotApplicable;
  double max_position_error_m = 0.0;
  double max_position_error_after_fault_m = kNotApplicable;
  // Largest distance below the reference altitude from the onset on (>= 0; NaN: no fault).
  double max_altitude_loss_m = kNotApplicable;
  // Position RMSE from settle_after_fault_s after the onset to the end (NaN: no fault, or the
  // run ended before that).
  double position_rmse_settled_m = kNotApplicable;
  double attitude_rmse_rad = 0.0;  // |euler_cmd - euler| (yaw wrapped) over commanded axes
  double yaw_rmse_rad = 0.0;
  double max_tilt_rad = 0.0;
  std::vector<double> rotor_speed_max_rpm;  // one entry per rotor
  std::vector<double> rotor_speed_mean_rpm;
  std::vector<double> rotor_saturation_fraction;  // command at a speed limit
  double recovery_time_s = kNotApplicable;        // NaN: no fault, or not recovered by the end
  bool recovered = true;
  long control_steps = 0;
  // The controller's fault diagnosis at the end (controllers without one report none).
  int detected_rotor = -1;  // 0-based; -1: none
  double detection_delay_s = kNotApplicable;
  std::vector<double> effectiveness_estimate;  // empty: not estimated

  bool has_fault() const { return fault_onset_s == fault_onset_s; }  // not NaN
};

struct MetricsConfig {
  double fault_onset_s = kNotApplicable;  // NaN: no fault
  double recovery_band_m = 0.1;
  double settle_time_s = 0.0;
  double settle_after_fault_s = 5.0;  // position_rmse_settled_m from onset + this to the end
  /// The recovery test uses the RMS position error over this sliding window (0: the
  /// instantaneous error), so that turbulence's brief excursions are not "unrecovered".
  double recovery_window_s = 0.0;
};

/// Accumulates Metrics at control steps. `obs` is the observation the controller saw at the
/// current control step (the runner fills it before calling the controller).
class MetricsAccumulator final : public sim::Observer {
 public:
  MetricsAccumulator(const control::Controller& controller,
                     const control::ControllerObservation& obs, const model::Airframe& airframe,
                     const MetricsConfig& config);
  void on_step(const sim::StepContext& ctx) override;
  void on_end(double t_s, sim::Status status) override;
  const Metrics& metrics() const { return m_; }
  void set_reason(const std::string& why) { m_.status_reason = why; }

 private:
  const control::Controller& controller_;
  const control::ControllerObservation& obs_;
  MetricsConfig cfg_;
  Metrics m_;
  int n_;
  RotorVector speed_min_, speed_max_;
  double sum_e2_ = 0, sum_e2_fault_ = 0, sum_e2_settled_fault_ = 0, sum_att2_ = 0, sum_yaw2_ = 0;
  long n_settled_ = 0, n_fault_ = 0, n_settled_fault_ = 0;
  RotorVector sum_speed_, n_sat_;
  double last_outside_band_s_ = -1.0;
  std::vector<double> window_e2_;  // ring buffer of squared errors, sized once at set-up
  std::size_t window_head_ = 0, window_fill_ = 0;
  double window_sum_ = 0.0;
};

/// metrics.json text, with the limits and scenario name the figures use.
std::string metrics_json(const Metrics& m, const std::string& scenario_name,
                         const model::Airframe& airframe);

}  // namespace rotorftc::scenario
