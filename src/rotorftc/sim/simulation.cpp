#include "rotorftc/sim/simulation.hpp"
#include "rotorftc/sim/stepper.hpp"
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
                       const model::FaultSchedule& faults, environment::WindModel* wind)
    : plant_(plant), config_(config), faults_(faults), wind_(wind) {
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
  Stepper stepper(plant_, config_, faults_, wind_);
  stepper.reset(initial, observer);
  while (!stepper.done()) stepper.step(source.command(Observation{stepper.t_s(), stepper.state()}));
  return stepper.result();
}

}  // namespace rotorftc::sim
