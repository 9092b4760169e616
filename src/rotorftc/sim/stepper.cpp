#include "rotorftc/sim/stepper.hpp"

#include <stdexcept>

namespace rotorftc::sim {

Stepper::Stepper(const model::MultirotorPlant& plant, const SimConfig& config,
                 const model::FaultSchedule& faults, environment::WindModel* wind)
    : plant_(plant), config_(config), world_(config_, faults, wind), rules_(config_) {
  config_.validate();
}

void Stepper::reset(const model::PlantState& initial, Observer* observer) {
  const int n_rotors = plant_.n_rotors();
  observer_ = observer;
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
  step_input_ = model::MultirotorPlant::StepInput{};
  status_ = Status::kRunning;
  message_.clear();
  rules_.reset();
  world_.reset();
  if (n_ == 0) {
    finish();
    return;
  }
  effectiveness_changed_ = world_.begin(0, state_, &input_);
}

Status Stepper::step(const RotorVector& cmd_rpm) {
  if (status_ != Status::kRunning) return status_;
  input_.rotor_cmd_rpm = plant_.airframe().saturate(cmd_rpm);
  // One switch per control period; the physics steps run at the vehicle's own rotor block.
  switch (plant_.n_rotors()) {
    case 4:
      advance<4>();
      break;
    case 6:
      advance<6>();
      break;
    default:
      advance<kMaxRotors>();
      break;
  }
  return status_;
}

template <int N>
void Stepper::advance() {
  using X = model::StateVectorN<N>;
  constexpr int kSize = model::kRotor + N;
  const double dt = config_.dt_s;
  const int decim = config_.control_decimation;
  const int n_rotors = plant_.n_rotors();
  const std::int64_t n = n_;
  std::int64_t k = k_;  // locals in the loop: the observer's virtual call cannot alias them
  X x = x_.template head<kSize>();
  Status status = Status::kRunning;
  bool control_step = true;
  for (;;) {
    const double t = static_cast<double>(k) * dt;
    if (observer_ != nullptr) observer_->on_step(StepContext{k, t, state_, input_, control_step});
    // The derivative's form of the input changes with the command (control steps) and the
    // fault's effectiveness; in between only the wind moves.
    if (control_step || k == 0 || effectiveness_changed_) {
      plant_.prepare(input_, &step_input_);
    } else {
      step_input_.wind_W_mps = input_.wind_W_mps;
    }
    x = integrate_n<N>(plant_, config_.integrator, x, step_input_, dt);
    model::unpack_n<N>(x, n_rotors, &state_);
    ++k;
    status = rules_.after_step(x.data(), kSize, &message_);
    if (status != Status::kRunning || k >= n) break;
    effectiveness_changed_ = world_.begin(k, state_, &input_);
    if ((k % decim) == 0) break;
    control_step = false;
  }
  k_ = k;
  status_ = status;
  x_.template head<kSize>() = x;
  if (status_ != Status::kRunning || k_ >= n_) finish();
}

void Stepper::finish() {
  const bool ran_to_end = status_ == Status::kRunning;
  if (ran_to_end) status_ = rules_.at_end(x_.data(), &message_);
  if (observer_ == nullptr) return;
  const double end_s = step_time_s(k_, config_.dt_s);
  // The final state, with the last step's input (it is not integrated further).
  if (ran_to_end) observer_->on_step(StepContext{k_, end_s, state_, input_, false});
  observer_->on_end(end_s, status_);
}

RunResult Stepper::result() const {
  RunResult r;
  r.status = status_;
  r.end_time_s = step_time_s(k_, config_.dt_s);
  r.steps = k_;
  if (status_ != Status::kCompleted) r.message = message_;
  r.final_state = state_;
  return r;
}

}  // namespace rotorftc::sim
