#include "rotorftc/scenario/model_error.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotorftc::scenario {
namespace {

void scale_if_set(double& value, double factor) {
  if (!std::isnan(value)) value *= factor;  // NaN: the rotor inherits the (scaled) vehicle value
}

/// A controller that sees the gyro `steps` control steps late; everything else passes through.
class GyroDelay final : public control::Controller {
 public:
  GyroDelay(std::unique_ptr<control::Controller> inner, int steps)
      : inner_(std::move(inner)), steps_(steps) {}

  void reset(const control::ControllerObservation& obs) override {
    line_.fill(obs.gyro_B_radps);
    head_ = 0;
    inner_->reset(obs);
  }
  RotorVector update(const control::ControllerObservation& obs) override {
    // line_[head_] holds the sample of `steps_` updates ago; swap the fresh one in.
    delayed_ = obs;
    delayed_.gyro_B_radps = line_[head_];
    line_[head_] = obs.gyro_B_radps;
    head_ = (head_ + 1) % steps_;
    return inner_->update(delayed_);
  }
  double dt_s() const override { return inner_->dt_s(); }
  int n_rotors() const override { return inner_->n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return inner_->attitude_cmd_rad(); }
  std::vector<std::string> telemetry_names() const override { return inner_->telemetry_names(); }
  void write_telemetry(double* out) const override { inner_->write_telemetry(out); }
  control::FaultDiagnosis diagnosis() const override { return inner_->diagnosis(); }
  bool pop_event(control::ControllerEvent* event) override { return inner_->pop_event(event); }

 private:
  std::unique_ptr<control::Controller> inner_;
  int steps_;
  std::array<Vec3, ModelErrorParams::kMaxGyroDelaySteps> line_{};
  int head_ = 0;
  control::ControllerObservation delayed_;
};

}  // namespace

model::VehicleParams controller_model(const ModelErrorParams& e,
                                      const model::VehicleParams& vehicle) {
  model::VehicleParams m = vehicle;
  m.inertia_kgm2 *= e.inertia_scale;
  m.mass_kg *= e.mass_scale;
  m.motor_bandwidth_radps *= e.motor_bandwidth_scale;
  m.thrust_coeff_N_per_rpm2 *= e.thrust_coeff_scale;
  m.torque_coeff_Nm_per_rpm2 *= e.torque_coeff_scale;
  for (auto& r : m.rotors) {
    scale_if_set(r.motor_bandwidth_radps, e.motor_bandwidth_scale);
    scale_if_set(r.thrust_coeff_N_per_rpm2, e.thrust_coeff_scale);
    scale_if_set(r.torque_coeff_Nm_per_rpm2, e.torque_coeff_scale);
  }
  return m;
}

std::unique_ptr<control::Controller> delay_gyro(std::unique_ptr<control::Controller> inner,
                                                int steps) {
  if (steps < 0 || steps > ModelErrorParams::kMaxGyroDelaySteps)
    throw std::invalid_argument("model_error.gyro_delay_steps = " + std::to_string(steps) +
                                ": expected 0 to " +
                                std::to_string(ModelErrorParams::kMaxGyroDelaySteps));
  if (steps == 0) return inner;
  return std::make_unique<GyroDelay>(std::move(inner), steps);
}

}  // namespace rotorftc::scenario
