#include "rotorftc/sim/stepper.hpp"

#include <stdexcept>

namespace rotorftc::sim {

Stepper::Stepper(const model::MultirotorPlant& plant, const SimConfig& config,
                 const model::FaultSchedule& faults, environment::WindModel* wind,
                 sensors::Imu* imu)
    : plant_(plant), config_(config), world_(plant_, config_, faults, wind, imu), rules_(config_) {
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
  rules_.reset();
  world_.reset();
  begin_step();
}

void Stepper::begin_step() {
  effectiveness_changed_ =
      world_.begin(k_, (k_ % config_.control_decimation) == 0, state_, &input_, &imu_sample_);
}

Status Stepper::step(const RotorVector& cmd_rpm) {
  if (status_ != Status::kRunning) return status_;
  if (k_ >= n_) {
    status_ = rules_.at_end(x_.data(), &message_);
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
    status_ = rules_.after_step(x_.data(), static_cast<int>(x_.size()), &message_);
    if (status_ != Status::kRunning) return status_;
    if (k_ >= n_) {
      status_ = rules_.at_end(x_.data(), &message_);
      return status_;
    }
    begin_step();
    if ((k_ % decim) == 0) return status_;
    control_step = false;
  }
}

}  // namespace rotorftc::sim
