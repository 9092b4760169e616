#include "rotorftc/scenario/flight.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rotorftc/scenario/csv_log.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/stages.hpp"

namespace rotorftc::scenario {
namespace {

/// The controller's telemetry as log columns and, when the controller flies on an estimate,
/// the estimate it was given: est_x..est_z (m), est_vx..est_vz (m/s), est_roll, est_pitch,
/// est_yaw (rad), est_att_err (rad: the angle between the estimated and true attitude).
class TelemetryColumns final : public ExtraColumns {
 public:
  static constexpr int kEstimate = 10;
  TelemetryColumns(const control::Controller& c, const estimation::StateEstimate* estimate)
      : c_(c), estimate_(estimate), n_telemetry_(c.telemetry_names().size()) {}
  std::vector<std::string> names() const override {
    std::vector<std::string> n = c_.telemetry_names();
    if (estimate_ != nullptr)
      for (const char* e : {"est_x", "est_y", "est_z", "est_vx", "est_vy", "est_vz", "est_roll",
                            "est_pitch", "est_yaw", "est_att_err"})
        n.emplace_back(e);
    return n;
  }
  void fill(const sim::StepContext& ctx, double* out) const override {
    c_.write_telemetry(out);
    if (estimate_ == nullptr) return;
    double* e = out + n_telemetry_;
    const estimation::StateEstimate& x = *estimate_;
    for (int i = 0; i < 3; ++i) {
      e[i] = x.p_W_m[i];
      e[3 + i] = x.v_W_mps[i];
      e[6 + i] = x.euler_rad[i];
    }
    e[9] = 2.0 * std::acos(std::min(1.0, std::fabs(x.q_WB.dot(ctx.state.q_WB))));
  }

 private:
  const control::Controller& c_;
  const estimation::StateEstimate* estimate_;
  std::size_t n_telemetry_;
};

model::PlantState start_state(const Scenario& s, const model::MultirotorPlant& plant,
                              const control::Trajectory& traj) {
  const control::TrajectoryPoint start = traj.evaluate(0.0);
  model::PlantState x = plant.hover_state(start.p_W_m + s.initial_offset_m, start.yaw_rad);
  if (s.initial_euler_rad != Vec3::Zero()) {
    const Vec3 e = s.initial_euler_rad + Vec3(0.0, 0.0, start.yaw_rad);
    x.q_WB = math::quat_from_euler(e);
  }
  x.omega_B_radps = s.initial_rate_radps;
  return x;
}

}  // namespace

sim::SimConfig sim_config(const Scenario& s) {
  sim::SimConfig cfg;
  cfg.dt_s = s.dt_s;
  cfg.duration_s = s.duration_s;
  cfg.integrator = s.integrator;
  cfg.control_decimation = s.control_decimation();
  cfg.crash_altitude_m = s.crash_altitude_m;
  cfg.max_inverted_s = s.max_inverted_s;
  return cfg;
}

FlightBuilder::FlightBuilder(const Scenario& s)
    : s_(s),
      plant_(true_vehicle(s)),  // the truth; the controller's model is model_ (model_error.*)
      cfg_(scenario::sim_config(s)),
      trajectory_(make_trajectory(s)),
      initial_(start_state(s_, plant_, *trajectory_)),
      model_(scenario::controller_model(s.model_error, s.vehicle)) {
  cfg_.validate();
}

std::unique_ptr<control::Controller> FlightBuilder::make_controller() const {
  return scenario::make_controller(s_, s_.vehicle);  // applies model_error.* (controllers.cpp)
}

MetricsConfig FlightBuilder::metrics_config() const {
  double onset = std::numeric_limits<double>::infinity();
  for (const auto& f : s_.faults) onset = std::min(onset, f.t_start_s);
  MetricsConfig mc;
  mc.fault_onset_s = std::isfinite(onset) ? onset : kNotApplicable;
  mc.recovery_band_m = s_.metrics.recovery_band_m;
  mc.settle_time_s = s_.metrics.settle_time_s;
  mc.settle_after_fault_s = s_.metrics.settle_after_fault_s;
  mc.recovery_window_s = s_.metrics.recovery_window_s;
  mc.estimated = s_.estimator_type != "truth";
  for (const auto& f : s_.faults) {
    const bool acts = f.loss > 0.0 || (f.kind == model::FaultKind::kRamp && f.loss_start > 0.0);
    if (!f.on_rotor() || !acts || !(f.t_start_s < s_.duration_s)) continue;
    mc.faulted_rotors |= 1u << f.rotor;
    if (!(mc.rotor_fault_onset_s <= f.t_start_s)) mc.rotor_fault_onset_s = f.t_start_s;
  }
  return mc;
}

Flight::Flight(const FlightBuilder& builder, Pilot pilot, control::Controller* controller)
    : b_(builder),
      faults_(builder.plant().n_rotors()),
      wind_(builder.scenario().wind, 0),
      sensors_(make_sensors({builder.scenario(), builder.control_period_s(), &faults_})),
      estimator_(make_estimator({builder.scenario(), builder.control_period_s(), &faults_})),
      actuator_(make_actuator({builder.scenario(), builder.control_period_s(), &faults_})),
      stepper_(builder.plant(), builder.sim_config(), faults_, &wind_) {
  if (pilot == Pilot::kController) {
    if (controller == nullptr) own_ = builder.make_controller();
    controller_ = controller != nullptr ? controller : own_.get();
    events_.reserve(kMaxEvents);
  }
}

void Flight::reset(std::uint64_t seed, const model::FaultEvent* fault, sim::Observer* observer) {
  faults_.clear();
  if (fault != nullptr) {
    faults_.add(*fault);
  } else {
    for (const auto& f : b_.scenario().faults) faults_.add(f);
  }
  using math::Stream;
  wind_.reset(math::derive_seed(seed, static_cast<std::uint64_t>(Stream::kTurbulence)));
  stepper_.reset(b_.initial_state(), observer);
  const model::PlantState& x = stepper_.state();
  const Vec3 f = stepper_.specific_force_B();
  frame_ = sensors::SensorFrame{};
  for (auto& s : sensors_) s->reset(seed, sensors::Truth{0.0, x, f}, &frame_);
  estimator_->reset({0.0, frame_, x}, &estimate_);
  actuator_->reset();
  actuator_->prime(x.rotor_speed_rpm);
  events_.clear();
  reset_controller();
  if (!stepper_.done()) sense();
}

void Flight::reset_controller() {
  // The controller starts from the estimator's initial estimate (its rates as the gyro; no
  // accelerometer sample yet) and the initial rotor speeds, which it commanded.
  obs_ = control::ControllerObservation{};
  obs_.p_W_m = estimate_.p_W_m;
  obs_.v_W_mps = estimate_.v_W_mps;
  obs_.q_WB = estimate_.q_WB;
  obs_.euler_rad = estimate_.euler_rad;
  obs_.gyro_B_radps = estimate_.omega_B_radps;
  obs_.rotor_speed_rpm = b_.initial_state().rotor_speed_rpm;
  obs_.has_rotor_speed = true;
  obs_.ref = b_.trajectory().evaluate(0.0);
  obs0_ = obs_;
  if (controller_ != nullptr) controller_->reset(obs_);
}

void Flight::sense() {
  const double t = stepper_.t_s();
  const model::PlantState& x = stepper_.state();
  const Vec3 f = stepper_.specific_force_B();
  const sensors::Truth truth{t, x, f};
  for (auto& s : sensors_) s->sample(truth, &frame_);
  estimator_->update({t, frame_, x}, &estimate_);
  // What the controller sees: the estimate and the sensors' readings, nothing else.
  obs_.t_s = t;
  obs_.p_W_m = estimate_.p_W_m;
  obs_.v_W_mps = estimate_.v_W_mps;
  obs_.q_WB = estimate_.q_WB;
  obs_.euler_rad = estimate_.euler_rad;
  obs_.gyro_B_radps = estimate_.gyro_B_radps;
  obs_.accel_B_mps2 = estimate_.accel_B_mps2;
  obs_.has_rotor_speed = frame_.has_rotor_speed;
  if (frame_.has_rotor_speed) obs_.rotor_speed_rpm = frame_.rotor_speed_rpm;
  obs_.ref = b_.trajectory().evaluate(t);
}

sim::Status Flight::fly() {
  if (stepper_.done()) return stepper_.status();
  const RotorVector cmd = controller_->update(obs_);
  control::ControllerEvent e;
  while (events_.size() < kMaxEvents && controller_->pop_event(&e)) events_.push_back(e);
  return step(cmd);
}

sim::Status Flight::step(const RotorVector& cmd_rpm) {
  if (stepper_.done()) return stepper_.status();
  actuator_->apply(stepper_.t_s(), cmd_rpm, &cmd_);
  const sim::Status status = stepper_.step(cmd_);
  if (status == sim::Status::kRunning) sense();
  return status;
}

int Flight::hot_memory(MemoryRange* out) const {
  // The stage objects' hot fields come first (imu_sensor.hpp, actuator.hpp: their delay lines
  // are last); these byte counts cover them without reaching far into the lines.
  constexpr std::size_t kSensorBytes = 1024, kEstimatorBytes = 256, kActuatorBytes = 320;
  const auto between = [](const void* a, const void* b) {
    return static_cast<std::size_t>(static_cast<const char*>(b) - static_cast<const char*>(a));
  };
  int k = 0;
  // wind_ to obs_ (the stage pointers, the stepper, the sensor frame, the estimate, what the
  // controller sees), then cmd_ and events_.
  out[k++] = {&wind_, between(&wind_, &obs0_)};
  out[k++] = {&cmd_, between(&cmd_, this + 1)};
  if (!sensors_.empty()) out[k++] = {sensors_.data(), sensors_.size() * sizeof(sensors_[0])};
  for (const auto& s : sensors_)
    if (k < kHotRanges - 2) out[k++] = {s.get(), kSensorBytes};
  out[k++] = {estimator_.get(), kEstimatorBytes};
  out[k++] = {actuator_.get(), kActuatorBytes};
  return k;
}

RunOutput Flight::run(const RunOptions& options) {
  const Scenario& s = b_.scenario();
  MetricsAccumulator metrics(*controller_, obs_, b_.plant().airframe(), b_.metrics_config());
  metrics.track_sensors(&frame_);
  sim::ObserverList observers;
  observers.add(&metrics);
  observers.add(options.observer);
  TelemetryColumns columns(*controller_, s.estimator_type != "truth" ? &estimate_ : nullptr);
  std::unique_ptr<CsvLog> log;
  if (!options.log_path.empty() && s.log_rate_hz > 0) {
    log = std::make_unique<CsvLog>(options.log_path, s.log_rate_hz, b_.plant(), &columns, s.dt_s);
    observers.add(log.get());
  }
  reset(s.seed, nullptr, &observers);
  while (!stepper_.done()) fly();
  RunOutput out;
  out.result = stepper_.result();
  if (log) log->close();  // throws text::IoError if the log could not be written whole
  metrics.set_reason(out.result.message);
  out.metrics = metrics.metrics();
  out.events = events_;
  return out;
}

}  // namespace rotorftc::scenario
