#include "rotorftc/sim/stepper.hpp"

#include <limits>
#include <stdexcept>

namespace rotorftc::sim {

Stepper::Stepper(const model::MultirotorPlant& plant, const SimConfig& config,
                 const model::FaultSchedule& faults, environment::WindModel* wind,
                 sensors::Imu* imu)
    : plant_(plant), config_(config), faults_(faults), wind_(wind), imu_(imu), rules_(config_) {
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
  next_fault_change_s_ = -std::numeric_limits<double>::infinity();
  begin_step();
}

void Stepper::begin_step() {
  const double dt = config_.dt_s;
  const double t = static_cast<double>(k_) * dt;
  // As run(): the schedule is evaluated only where it can change.
  effectiveness_changed_ = false;
  if (t >= next_fault_change_s_) {
    effectiveness_changed_ = faults_.update_effectiveness(t, &input_.effectiveness);
    next_fault_change_s_ = faults_.next_change_s(t);
  }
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
