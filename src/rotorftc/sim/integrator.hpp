#pragma once
// Fixed-step explicit integrators over the plant's flat state. The input is held constant over
// the step (zero-order hold on rotor commands, faults and wind).
#include "rotorftc/model/multirotor.hpp"

namespace rotorftc::sim {

enum class Integrator { kEuler, kRk4 };

inline model::StateVector step_euler(const model::MultirotorPlant& plant,
                                     const model::StateVector& x,
                                     const model::MultirotorPlant::StepInput& in, double dt) {
  return x + dt * plant.derivative(x, in);
}

inline model::StateVector step_rk4(const model::MultirotorPlant& plant, const model::StateVector& x,
                                   const model::MultirotorPlant::StepInput& in, double dt) {
  const model::StateVector k1 = plant.derivative(x, in);
  const model::StateVector k2 = plant.derivative(x + (0.5 * dt) * k1, in);
  const model::StateVector k3 = plant.derivative(x + (0.5 * dt) * k2, in);
  const model::StateVector k4 = plant.derivative(x + dt * k3, in);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// One step of the chosen integrator (input prepared once with MultirotorPlant::prepare), then
/// the quaternion is renormalised.
inline model::StateVector integrate(const model::MultirotorPlant& plant, Integrator method,
                                    const model::StateVector& x,
                                    const model::MultirotorPlant::StepInput& in, double dt) {
  model::StateVector y =
      method == Integrator::kRk4 ? step_rk4(plant, x, in, dt) : step_euler(plant, x, in, dt);
  y.segment<4>(model::kQuaternion).normalize();
  return y;
}

}  // namespace rotorftc::sim
