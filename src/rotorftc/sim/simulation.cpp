#include "rotorftc/sim/simulation.hpp"
#include "rotorftc/math/finite.hpp"
#include "rotorftc/math/require.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rotorftc::sim {

const char* to_string(Status s) {
  switch (s) {
    case Status::kRunning:
      return "running";
    case Status::kCompleted:
      return "completed";
    case Status::kDiverged:
      return "diverged";
    case Status::kCrashed:
      return "crashed";
    case Status::kLostControl:
      return "lost_control";
  }
  return "unknown";
}

void SimConfig::validate() const {
  require_not_nan(std::isfinite(dt_s) && dt_s >= 1e-6 && dt_s <= 0.1, "dt_s", dt_s,
                  "a physics step in [1e-6, 0.1] s");
  require_not_nan(std::isfinite(duration_s) && duration_s > 0 && duration_s <= 1e6, "duration_s",
                  duration_s, "a duration in (0, 1e6] s");
  require_not_nan(control_decimation >= 1 && control_decimation <= 1000, "control_decimation",
                  control_decimation, "an integer in [1, 1000]");
  require_not_nan(max_speed_mps > 0, "max_speed_mps", max_speed_mps, "a positive speed");
  require_not_nan(max_rate_radps > 0, "max_rate_radps", max_rate_radps, "a positive rate");
  require_not_nan(max_distance_m > 0, "max_distance_m", max_distance_m, "a positive distance");
  require_not_nan(max_inverted_s > 0, "max_inverted_s", max_inverted_s,
                  "a positive time (s), or inf for no limit");
  require_not_nan(!std::isnan(crash_altitude_m) && crash_altitude_m < 1e6, "crash_altitude_m",
                  crash_altitude_m, "an altitude below 1e6 m (or -inf for no ground)");
}

std::int64_t SimConfig::num_steps() const {
  // Round, so that 40 s at 1 ms is exactly 40000 steps despite floating point.
  return static_cast<std::int64_t>(std::llround(duration_s / dt_s));
}

namespace {
// Upside down: the body z axis (down in FRD) points above the horizon, R_WB(2, 2) < 0.
bool is_inverted(const double* x) {
  const double qx = x[model::kQuaternion + 1], qy = x[model::kQuaternion + 2];
  return 1.0 - 2.0 * (qx * qx + qy * qy) < 0.0;
}
}  // namespace

Simulation::Simulation(const model::MultirotorPlant& plant, const SimConfig& config,
                       const model::FaultSchedule& faults, environment::WindModel* wind,
                       sensors::Imu* imu)
    : plant_(plant), config_(config), faults_(faults), wind_(wind), imu_(imu) {
  config_.validate();
}

Status FlightRules::after_step(const double* x, int size, std::string* why) {
  const Status s = limits(x, size, why);
  if (s != Status::kRunning || !is_inverted(x)) return s;
  inverted_s_ += config_.dt_s;
  if (!(inverted_s_ > config_.max_inverted_s)) return Status::kRunning;
  *why = "upside down for more than sim.max_inverted_s in total";
  return Status::kLostControl;
}

Status FlightRules::at_end(const double* x, std::string* why) const {
  if (!std::isfinite(config_.max_inverted_s) || !is_inverted(x)) return Status::kCompleted;
  *why = "upside down at the end of the flight";
  return Status::kLostControl;
}

Status FlightRules::limits(const double* x, int size, std::string* why) const {
  const Eigen::Map<const Eigen::Matrix<double, model::kPad, 1>> body(x);
  if (!math::all_finite(Eigen::Map<const Eigen::VectorXd>(x, size))) {
    *why = "state is not finite";
    return Status::kDiverged;
  }
  const Vec3 p = body.segment<3>(model::kPosition), v = body.segment<3>(model::kVelocity),
             w = body.segment<3>(model::kRate);
  // Fast path without square roots: well inside every limit the norms cannot exceed them
  // (sqrt is monotonic; the 1e-9 margin covers the rounding of the squared limits).
  constexpr double kInside = 1.0 - 1e-9;
  if (v.squaredNorm() < kInside * config_.max_speed_mps * config_.max_speed_mps &&
      w.squaredNorm() < kInside * config_.max_rate_radps * config_.max_rate_radps &&
      p.squaredNorm() < kInside * config_.max_distance_m * config_.max_distance_m &&
      !(-p.z() < config_.crash_altitude_m))
    return Status::kRunning;
  if (v.norm() > config_.max_speed_mps) {
    *why = "speed exceeds max_speed_mps";
    return Status::kDiverged;
  }
  if (w.norm() > config_.max_rate_radps) {
    *why = "body rate exceeds max_rate_radps";
    return Status::kDiverged;
  }
  if (p.norm() > config_.max_distance_m) {
    *why = "distance from the origin exceeds max_distance_m";
    return Status::kDiverged;
  }
  if (-p.z() < config_.crash_altitude_m) {
    *why = "altitude below crash_altitude_m";
    return Status::kCrashed;
  }
  return Status::kRunning;
}

RunResult Simulation::run(const model::PlantState& initial, CommandSource& source,
                          Observer* observer) {
  switch (plant_.n_rotors()) {
    case 4:
      return run_n<4>(initial, source, observer);
    case 6:
      return run_n<6>(initial, source, observer);
    default:
      return run_n<kMaxRotors>(initial, source, observer);
  }
}

template <int N>
RunResult Simulation::run_n(const model::PlantState& initial, CommandSource& source,
                            Observer* observer) {
  const double dt = config_.dt_s;
  const std::int64_t n = config_.num_steps();
  const int decim = config_.control_decimation;
  const model::Airframe& airframe = plant_.airframe();
  const int n_rotors = plant_.n_rotors();

  RunResult res;
  model::PlantState state = initial;
  if (state.rotor_speed_rpm.size() == 0) state.rotor_speed_rpm = RotorVector::Zero(n_rotors);
  if (state.rotor_speed_rpm.size() != n_rotors)
    throw std::invalid_argument(
        "initial rotor speeds: " + std::to_string(state.rotor_speed_rpm.size()) +
        " values for a vehicle of " + std::to_string(n_rotors) + " rotors");
  model::StateVectorN<N> x = model::pack_n<N>(state);
  model::PlantInput input;
  sensors::ImuSample imu{initial.omega_B_radps, Vec3(0.0, 0.0, -plant_.params().gravity_mps2)};
  input.rotor_cmd_rpm = airframe.saturate(RotorVector::Zero(n_rotors));
  input.effectiveness = RotorVector::Ones(n_rotors);
  model::MultirotorPlant::StepInput step_input;
  std::string why;
  StepEnvironment world(plant_, config_, faults_, wind_, imu_);
  FlightRules rules(config_);

  std::int64_t k = 0;
  for (; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const bool control_step = (k % decim) == 0;
    const bool effectiveness_changed = world.begin(k, control_step, state, &input, &imu);
    if (control_step) {
      // The one place a rotor command is saturated: the motors cannot do more.
      input.rotor_cmd_rpm = airframe.saturate(source.command(Observation{t, state, imu}));
    }
    if (observer != nullptr) observer->on_step(StepContext{k, t, state, input, imu, control_step});

    // The derivative's form of the input changes with the command (control steps) and the
    // fault's effectiveness; in between only the wind moves.
    if (control_step || k == 0 || effectiveness_changed) {
      step_input = plant_.prepare(input);
    } else {
      step_input.wind_W_mps = input.wind_W_mps;
    }
    x = integrate_n<N>(plant_, config_.integrator, x, step_input, dt);
    model::unpack_n<N>(x, n_rotors, &state);
    res.status = rules.after_step(x.data(), static_cast<int>(x.size()), &why);
    if (res.status != Status::kRunning) {
      ++k;
      break;
    }
  }
  const bool ran_to_end = res.status == Status::kRunning;
  if (ran_to_end) res.status = rules.at_end(x.data(), &why);
  res.steps = k;
  res.end_time_s = step_time_s(k, dt);
  if (res.status != Status::kCompleted) res.message = why;
  if (observer != nullptr) {
    // The final state, with the last step's input (it is not integrated further).
    if (ran_to_end) observer->on_step(StepContext{k, res.end_time_s, state, input, imu, false});
    observer->on_end(res.end_time_s, res.status);
  }
  res.final_state = state;
  return res;
}

}  // namespace rotorftc::sim
