#pragma once
// Flight metrics of a closed-loop run (metrics.json), accumulated at every controller step from
// the plant state and what the controller saw and commanded (through the Controller interface,
// whatever the controller). Metrics that do not apply (no fault, fault after the end) are NaN
// and written as null.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rotorftc/control/controller.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/sensors/sensor.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::scenario {

inline constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

/// The statuses a finished flight ends with (sim::to_string of sim::Status), in the order the
/// docs list them; runs.csv adds "error" (the run threw before or while flying).
const std::vector<std::string>& flight_statuses();

struct Metrics {
  std::string status = "running";  // one of flight_statuses()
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
  // Fault isolation against the truth (controllers that isolate; docs/file-formats.md).
  bool false_alarm = false;          // a rotor isolated before any rotor fault, or with none
  std::vector<int> isolated_rotors;  // 0-based, in the order isolated
  long false_isolations = 0;         // isolated rotors that have no fault
  double isolation_correct = kNotApplicable;  // 1: isolated = faulty; 0: not; NaN: no isolation
  // The estimate the controller flew on against the truth at the same control step (so with
  // the estimate's latency); NaN (left out of metrics.json) for estimator.type truth.
  double estimate_position_rmse_m = kNotApplicable;
  double estimate_velocity_rmse_mps = kNotApplicable;
  double estimate_attitude_rmse_rad = kNotApplicable;
  double imu_clipped_fraction = kNotApplicable;  // IMU samples at the range; NaN: none clipped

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
  /// The controller flies on an estimate (estimator.type other than truth): the estimation
  /// errors are accumulated and the attitude metrics use the true attitude.
  bool estimated = false;
  /// The rotors with a fault (rotor or actuator target, a non-zero loss, starting before the
  /// end), bit i for rotor i, and the first such fault's onset (NaN: none): the truth the
  /// controller's isolation is scored against.
  std::uint32_t faulted_rotors = 0;
  double rotor_fault_onset_s = kNotApplicable;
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
  /// The sensor frame whose IMU clipping counts go into imu_clipped_fraction (may be null).
  void track_sensors(const sensors::SensorFrame* frame) { frame_ = frame; }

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
  const sensors::SensorFrame* frame_ = nullptr;
  double sum_est_p2_ = 0, sum_est_v2_ = 0, sum_est_att2_ = 0;
};

// ---- The declaration of the outputs ---------------------------------------------------------
// Every metric is declared once, in metric_specs(): its name, unit, meaning, type and how it is
// aggregated. metrics.json (metrics_json), the metric columns of runs.csv and seeds.csv
// (metric_columns, metric_cells), the campaign summary's metric table and the metrics.json table
// of docs/file-formats.md (metrics_doc_markdown; a test keeps the file equal) all come from it.

enum class MetricType {
  kText,            // a string (status)
  kOptionalText,    // a string, left out of metrics.json when empty (status_reason)
  kNumber,          // a double, always written
  kOptionalNumber,  // a double; NaN (does not apply) is null in JSON, an empty cell in CSV
  kBool,
  kCount,             // a whole number (long)
  kRotorIndex,        // 0-based in memory, 1-based in files; -1 is null
  kPerRotor,          // one double per rotor: JSON array; CSV columns NAME_1 .. NAME_N
  kOptionalPerRotor,  // the same, null when empty (not estimated)
  kRotorList,         // rotor numbers, 0-based in memory: JSON array of 1-based numbers, CSV
                      // one cell of 1-based numbers separated by spaces ("" when none)
};

/// How a metric is combined over several flights (the seeds or runs of a point or campaign).
enum class OverRuns {
  kCountByValue,  // runs counted by value (status)
  kShareTrue,     // the share of runs where it is true (recovered)
  kSpread,        // mean, smallest and largest over the completed runs (NaN left out)
  kNone,          // not combined (bookkeeping, diagnosis)
};
/// How a per-rotor metric is reduced to one number per flight (campaign summary).
enum class OverRotors { kNone, kMax, kMean };

struct MetricSpec {
  std::string name, unit, doc;
  MetricType type;
  OverRuns over_runs = OverRuns::kNone;
  OverRotors over_rotors = OverRotors::kNone;
  bool tables = true;     // also a column of runs.csv and seeds.csv (false: metrics.json only)
  bool omit_nan = false;  // a kOptionalNumber left out of metrics.json when NaN (not null)
  std::string Metrics::*text = nullptr;
  double Metrics::*number = nullptr;
  bool Metrics::*flag = nullptr;
  long Metrics::*count = nullptr;
  int Metrics::*index = nullptr;
  std::vector<double> Metrics::*per_rotor = nullptr;
  std::vector<int> Metrics::*rotors = nullptr;
};

/// The metrics, in the order of metrics.json.
const std::vector<MetricSpec>& metric_specs();
/// The spec named `name` (a metric, not a column): null when there is none.
const MetricSpec* find_metric(const std::string& name);

/// The CSV column names of the metrics with `tables`, per-rotor ones as NAME_1 .. NAME_N for N
/// = rotor_columns.
std::vector<std::string> metric_columns(int rotor_columns);
/// The cells of those columns for one flight (numbers in shortest round-trip form, NaN and
/// absent rotors empty). Throws std::invalid_argument when the flight has more rotors than
/// rotor_columns.
std::vector<std::string> metric_cells(const Metrics& m, int rotor_columns);

/// metrics.json text, with the limits and scenario name the figures use.
std::string metrics_json(const Metrics& m, const std::string& scenario_name,
                         const model::Airframe& airframe);

/// The metrics.json table of docs/file-formats.md (Markdown, a trailing newline).
std::string metrics_doc_markdown();

}  // namespace rotorftc::scenario
