#include "rotorftc/sim/stepper.hpp"

#include <stdexcept>

namespace rotorftc::sim {

Stepper::Stepper(const model::MultirotorPlant& plant, const SimConfig& config,
                 const model::FaultSchedule& faults, environment::WindModel* wind,
                 sensors::Imu* imu)
    : plant_(plant), config_(config), faults_(faults), wind_(wind), imu_(imu) {
  config_.validate();
}

void Stepper::reset(const model::PlantState& initial) {
  const int n_rotors = plant_.n_rotors();
  n_ = config_.num_steps();
  k_ = 0;
  state_ = initial;
  if (state_.rotor_speed_rpm.size() == 0) state_.rotor_speed_rpm = RotorVector::Zero(n_rotors);
  if (state_.rotor_speed_rpm.size() != n_rotors)
    throw std::invalid_argument(
        "initial rotor speeds: " + std::to_string(state_.rotor_speed_rpm.size()) +
        " values for a vehicle of " + std::to_string(n_rotors) + " rotors");
  x_ = model::pack(state_);
  input_ = model::PlantInput{};
  input_.rotor_cmd_rpm = plant_.airframe().saturate(RotorVector::Zero(n_rotors));
  input_.effectiveness = RotorVector::Ones(n_rotors);
  imu_sample_ = {initial.omega_B_radps, Vec3(0.0, 0.0, -plant_.params().gravity_mps2)};
  step_input_ = model::MultirotorPlant::StepInput{};
  status_ = Status::kRunning;
  message_.clear();
  begin_step();
}

void Stepper::begin_step() {
  const double dt = config_.dt_s;
  const double t = static_cast<double>(k_) * dt;
  effectiveness_changed_ = faults_.update_effectiveness(t, &input_.effectiveness);
  input_.wind_W_mps =
      wind_ != nullptr ? wind_->step(dt, state_.p_W_m, state_.v_W_mps) : Vec3::Zero();
  if ((k_ % config_.control_decimation) == 0) {
    const double dt_ctrl = dt * config_.control_decimation;
    if (imu_ != nullptr)
      imu_sample_ =
          imu_->sample(state_.omega_B_radps, plant_.specific_force_B(state_, input_), dt_ctrl);
    else
      imu_sample_ = {state_.omega_B_radps, plant_.specific_force_B(state_, input_)};
  }
}

Status Stepper::check(const model::StateVector& x) {
  // The same limits as Simulation::run (one implementation: a one-step Simulation is not
  // reachable from here, so the checks are repeated in the same order).
  if (!x.allFinite()) {
    message_ = "state is not finite";
    return Status::kDiverged;
  }
  const Vec3 p = x.segment<3>(model::kPosition), v = x.segment<3>(model::kVelocity),
             w = x.segment<3>(model::kRate);
  constexpr double kInside = 1.0 - 1e-9;  // run()'s fast path without square roots
  if (v.squaredNorm() < kInside * config_.max_speed_mps * config_.max_speed_mps &&
      w.squaredNorm() < kInside * config_.max_rate_radps * config_.max_rate_radps &&
      p.squaredNorm() < kInside * config_.max_distance_m * config_.max_distance_m &&
      !(-p.z() < config_.crash_altitude_m))
    return Status::kRunning;
  if (v.norm() > config_.max_speed_mps) {
    message_ = "speed exceeds max_speed_mps";
    return Status::kDiverged;
  }
  if (w.norm() > config_.max_rate_radps) {
    message_ = "body rate exceeds max_rate_radps";
    return Status::kDiverged;
  }
  if (p.norm() > config_.max_distance_m) {
    message_ = "distance from the origin exceeds max_distance_m";
    return Status::kDiverged;
  }
  if (-p.z() < config_.crash_altitude_m) {
    message_ = "altitude below crash_altitude_m";
    return Status::kCrashed;
  }
  return Status::kRunning;
}

Status Stepper::step(const RotorVector& cmd_rpm) {
  if (status_ != Status::kRunning) return status_;
  if (k_ >= n_) {
    status_ = Status::kCompleted;
    return status_;
  }
  const int decim = config_.control_decimation;
  const int n_rotors = plant_.n_rotors();
  input_.rotor_cmd_rpm = plant_.airframe().saturate(cmd_rpm);
  bool control_step = true;
  for (;;) {
    if (control_step || k_ == 0 || effectiveness_changed_) {
      step_input_ = plant_.prepare(input_);
    } else {
      step_input_.wind_W_mps = input_.wind_W_mps;
    }
    x_ = integrate(plant_, config_.integrator, x_, step_input_, config_.dt_s);
    state_ = model::unpack(x_, n_rotors);
    ++k_;
    status_ = check(x_);
    if (status_ != Status::kRunning) return status_;
    if (k_ >= n_) {
      status_ = Status::kCompleted;
      return status_;
    }
    begin_step();
    if ((k_ % decim) == 0) return status_;
    control_step = false;
  }
}

}  // namespace rotorftc::sim
