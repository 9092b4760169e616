#pragma once
// The simulation engine's parts: the configuration, the rules that end a flight, the world
// (faults, wind) at each physics step, observers, and an open-loop Simulation. The one step
// loop is sim::Stepper (stepper.hpp): fixed-step integration of plant + rotors, multi-rate (a
// command every `control_decimation` physics steps, held in between).
#include <cstdint>
#include <limits>
#include <string>

#include "rotorftc/environment/wind.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/sim/integrator.hpp"

namespace rotorftc::sim {

/// kLostControl: upside down (the body z axis above the horizon) for longer than
/// SimConfig::max_inverted_s in total, or at the end of the flight: a tumbling or inverted
/// vehicle never counts as completed, even with no ground to crash into (unless
/// max_inverted_s is infinite, which turns the rule off).
enum class Status { kRunning, kCompleted, kDiverged, kCrashed, kLostControl };
const char* to_string(Status s);

struct SimConfig {
  double dt_s = 1e-3;  // physics step
  double duration_s = 10.0;
  Integrator integrator = Integrator::kRk4;
  int control_decimation = 1;  // command source every N physics steps
  double crash_altitude_m = -std::numeric_limits<double>::infinity();  // crash if -z below
  double max_speed_mps = 1.0e3;                                        // diverged if |v| exceeds
  double max_rate_radps = 1.0e3;  // diverged if |omega_B| exceeds
  double max_distance_m = 1.0e5;  // diverged if |p| exceeds
  double max_inverted_s = 2.0;    // lost control once upside down this long in total, or at the
                                  // end (inf: never judged, e.g. for open-loop studies)

  void validate() const;  // throws std::invalid_argument naming the key
  std::int64_t num_steps() const;
};

/// The time of step k, k dt, as printed: k / (1/dt) when 1/dt is a whole number of steps per
/// second (1/dt = 1000 for dt = 1 ms), so that step 28900 is 28.9 and not 28.900000000000002
/// (28900 * 0.001); k * dt otherwise. Used for log times and end times, not inside the step loop.
inline double step_time_s(std::int64_t k, double dt) {
  const double per_s = 1.0 / dt;
  const double whole = static_cast<double>(static_cast<std::int64_t>(per_s + 0.5));
  if (whole >= 1.0 && whole * dt == 1.0) return static_cast<double>(k) / whole;
  return static_cast<double>(k) * dt;
}

/// The rules that end a flight, applied after every physics step by Stepper: a non-finite state or
/// a speed, rate or distance past its limit is diverged, an altitude below the ground crashed, and
/// time upside down beyond max_inverted_s (or at the end) lost_control.
class FlightRules {
 public:
  explicit FlightRules(const SimConfig& config) : config_(config) {}
  void reset() { inverted_s_ = 0.0; }
  /// After a step of dt_s to the flat state x (model::StateVectorN, `size` numbers).
  Status after_step(const double* x, int size, std::string* why);
  /// At the final time: kCompleted, or kLostControl when the flight ends upside down.
  Status at_end(const double* x, std::string* why) const;
  double inverted_s() const { return inverted_s_; }

 private:
  Status limits(const double* x, int size, std::string* why) const;
  const SimConfig& config_;
  double inverted_s_ = 0.0;  // time upside down so far
};

/// What a command source sees when it runs (an open-loop source such as a recorded table; a
/// closed-loop flight sees only its sensors and estimator: scenario::Flight).
struct Observation {
  double t_s;
  const model::PlantState& truth;
};

/// Produces rotor speed commands (rpm), one per rotor, e.g. a recorded table. The simulator
/// saturates them to the rotor limits.
class CommandSource {
 public:
  virtual ~CommandSource() = default;
  virtual RotorVector command(const Observation& obs) = 0;
};

/// What the world does at the start of physics step k, before the command (one
/// implementation, used by Stepper): the fault schedule's effectiveness, evaluated only where
/// it can change (onsets, ends, ramps, intermittent faults; in between it is the same number),
/// and the wind at the vehicle. Sensors are not part of the world: they are a stage of the
/// flight (sensors/sensor.hpp), sampled at control steps.
class World {
 public:
  /// wind may be null (calm air); the references must outlive it.
  World(const SimConfig& config, const model::FaultSchedule& faults, environment::WindModel* wind)
      : config_(config), faults_(faults), wind_(wind) {}
  /// For a flight that starts at step 0.
  void reset() { next_fault_change_s_ = -std::numeric_limits<double>::infinity(); }
  /// Sets input->effectiveness and input->wind_W_mps for step k at `state`. Returns whether the
  /// effectiveness changed.
  bool begin(std::int64_t k, const model::PlantState& state, model::PlantInput* input) {
    const double dt = config_.dt_s;
    const double t = static_cast<double>(k) * dt;
    bool changed = false;
    if (t >= next_fault_change_s_) {
      changed = faults_.update_effectiveness(t, &input->effectiveness);
      next_fault_change_s_ = faults_.next_change_s(t);
    }
    input->wind_W_mps =
        wind_ != nullptr ? wind_->step(dt, state.p_W_m, state.v_W_mps) : Vec3::Zero();
    return changed;
  }

 private:
  const SimConfig& config_;
  const model::FaultSchedule& faults_;
  environment::WindModel* wind_;
  double next_fault_change_s_ = -std::numeric_limits<double>::infinity();
};

/// Everything known at the start of physics step k (time t_k), before integration.
struct StepContext {
  std::int64_t step;
  double t_s;
  const model::PlantState& state;
  const model::PlantInput& input;  // saturated rotor command, effectiveness, wind of this step
  bool control_step;               // a command was given at this step
};

/// Called at every physics step (and once more at the final time); logs and metrics hook here.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_step(const StepContext& ctx) = 0;
  virtual void on_end(double /*t_s*/, Status /*status*/) {}
};

struct RunResult {
  Status status = Status::kRunning;
  double end_time_s = 0.0;
  std::int64_t steps = 0;
  std::string message;  // why the run stopped, for diverged/crashed
  model::PlantState final_state;
};

/// An open-loop run: a command source drives a sim::Stepper (the one step loop) from `initial`
/// to the configured duration or until the status leaves kRunning. Closed-loop flights of a
/// scenario are scenario::Flight (scenario/flight.hpp), on the same Stepper.
class Simulation {
 public:
  /// wind may be null (calm air). Validates the configuration.
  Simulation(const model::MultirotorPlant& plant, const SimConfig& config,
             const model::FaultSchedule& faults, environment::WindModel* wind);

  RunResult run(const model::PlantState& initial, CommandSource& source, Observer* observer);

  const SimConfig& config() const { return config_; }
  const model::MultirotorPlant& plant() const { return plant_; }

 private:
  const model::MultirotorPlant& plant_;
  SimConfig config_;
  const model::FaultSchedule& faults_;
  environment::WindModel* wind_;
};

/// Forwards to up to four observers (e.g. a CSV log and a metrics accumulator).
class ObserverList final : public Observer {
 public:
  void add(Observer* o) {
    if (o != nullptr && n_ < kMax) list_[n_++] = o;
  }
  void on_step(const StepContext& ctx) override {
    for (int i = 0; i < n_; ++i) list_[i]->on_step(ctx);
  }
  void on_end(double t_s, Status s) override {
    for (int i = 0; i < n_; ++i) list_[i]->on_end(t_s, s);
  }

 private:
  static constexpr int kMax = 4;
  Observer* list_[kMax] = {};
  int n_ = 0;
};

}  // namespace rotorftc::sim
