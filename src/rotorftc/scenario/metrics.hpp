#pragma once
// Flight metrics of a closed-loop run (metrics.json), accumulated at every controller step.
#include <array>
#include <string>
#include <vector>

#include "rotorftc/control/cascade_controller.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::scenario {

struct Metrics {
  std::string status = "running";       // completed | diverged | crashed
  double status_time_s = 0.0;
  std::string status_reason;
  double fault_onset_s = -1.0;          // < 0: no fault
  double position_rmse_m = 0.0;         // after metrics.settle_time_s
  double position_rmse_after_fault_m = -1.0;      // < 0: no fault
  double max_position_error_m = 0.0;
  double max_position_error_after_fault_m = -1.0;
  double attitude_rmse_rad = 0.0;       // |euler_cmd - euler| (yaw wrapped), whole run
  double yaw_rmse_rad = 0.0;
  double max_tilt_rad = 0.0;
  std::array<double, 4> rotor_speed_max_rpm{};
  std::array<double, 4> rotor_speed_mean_rpm{};
  std::array<double, 4> rotor_saturation_fraction{};  // command at a speed limit
  double recovery_time_s = -1.0;        // < 0: no fault; NaN: not recovered by the end
  bool recovered = true;
  long control_steps = 0;
};

/// Euler angles of the true attitude at time t_s, as the controller computed them.
struct AttitudeSample {
  double t_s = -1.0;
  Vec3 euler_rad = Vec3::Zero();
};

/// Accumulates Metrics from the plant state and the controller's status at control steps.
class MetricsAccumulator final : public sim::Observer {
 public:
  /// recovery_window_s: the recovery test uses the RMS position error over this sliding window
  /// (0: the instantaneous error), so that turbulence's brief excursions are not "unrecovered".
  MetricsAccumulator(const control::CascadeController& controller, double fault_onset_s,
                     double speed_min_rpm, double speed_max_rpm, double recovery_band_m,
                     double settle_time_s, double recovery_window_s = 0.0);
  void on_step(const sim::StepContext& ctx) override;
  void on_end(double t_s, sim::Status status) override;
  const Metrics& metrics() const { return m_; }
  void set_reason(const std::string& why) { m_.status_reason = why; }
  /// Reuse these angles at a control step of the same time instead of recomputing them from
  /// the same state (saves two atan2 and an asin per control step; same numbers).
  void share_attitude(const AttitudeSample* shared) { shared_ = shared; }

 private:
  const control::CascadeController& controller_;
  Metrics m_;
  double speed_min_, speed_max_, band_, settle_;
  double sum_e2_ = 0, sum_e2_fault_ = 0, sum_att2_ = 0, sum_yaw2_ = 0;
  long n_settled_ = 0, n_fault_ = 0;
  std::array<double, 4> sum_speed_{}, n_sat_{};
  double last_outside_band_s_ = -1.0;
  std::vector<double> window_e2_;  // ring buffer of squared errors, sized once at set-up
  std::size_t window_head_ = 0, window_fill_ = 0;
  double window_sum_ = 0.0;
  const AttitudeSample* shared_ = nullptr;
};

/// metrics.json text, with the limits and scenario name the figures use.
std::string metrics_json(const Metrics& m, const std::string& scenario_name,
                         const model::Mixer& mixer);

}  // namespace rotorftc::scenario
