#pragma once
// Fixed-step explicit integrators over the plant's flat state. The input is held constant over
// the step (zero-order hold on rotor commands, faults and wind). Templated on the rotor block
// N (model::StateVectorN): the simulator integrates a quadrotor's 18 numbers, not 22.
#include "rotorftc/model/multirotor.hpp"

namespace rotorftc::sim {

enum class Integrator { kEuler, kRk4 };

// Axial: the plant's airframe().axial(), fixed for the whole step (MultirotorPlant::
// derivative_axes_n).
template <int N, bool Axial>
model::StateVectorN<N> step_euler_n(const model::MultirotorPlant& plant,
                                    const model::StateVectorN<N>& x,
                                    const model::MultirotorPlant::StepInput& in, double dt) {
  return x + dt * plant.derivative_axes_n<N, Axial>(x, in);
}

template <int N, bool Axial>
model::StateVectorN<N> step_rk4_n(const model::MultirotorPlant& plant,
                                  const model::StateVectorN<N>& x,
                                  const model::MultirotorPlant::StepInput& in, double dt) {
  using X = model::StateVectorN<N>;
  const X k1 = plant.derivative_axes_n<N, Axial>(x, in);
  const X k2 = plant.derivative_axes_n<N, Axial>(x + (0.5 * dt) * k1, in);
  const X k3 = plant.derivative_axes_n<N, Axial>(x + (0.5 * dt) * k2, in);
  const X k4 = plant.derivative_axes_n<N, Axial>(x + dt * k3, in);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

template <int N, bool Axial>
model::StateVectorN<N> step_n(const model::MultirotorPlant& plant, Integrator method,
                              const model::StateVectorN<N>& x,
                              const model::MultirotorPlant::StepInput& in, double dt) {
  return method == Integrator::kRk4 ? step_rk4_n<N, Axial>(plant, x, in, dt)
                                    : step_euler_n<N, Axial>(plant, x, in, dt);
}

/// One step of the chosen integrator (input prepared once with MultirotorPlant::prepare), then
/// the quaternion is renormalised. N is 4, 6 or 8 and at least the plant's rotor count.
template <int N>
model::StateVectorN<N> integrate_n(const model::MultirotorPlant& plant, Integrator method,
                                   const model::StateVectorN<N>& x,
                                   const model::MultirotorPlant::StepInput& in, double dt) {
  model::StateVectorN<N> y = plant.airframe().axial() ? step_n<N, true>(plant, method, x, in, dt)
                                                      : step_n<N, false>(plant, method, x, in, dt);
  y.template segment<4>(model::kQuaternion).normalize();
  return y;
}

/// The same on the padded state, for any rotor count (rotors past n stay at 0); the derivative
/// is evaluated at the plant's own rotor count, so the numbers are those of integrate_n.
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

inline model::StateVector integrate(const model::MultirotorPlant& plant, Integrator method,
                                    const model::StateVector& x,
                                    const model::MultirotorPlant::StepInput& in, double dt) {
  model::StateVector y =
      method == Integrator::kRk4 ? step_rk4(plant, x, in, dt) : step_euler(plant, x, in, dt);
  y.segment<4>(model::kQuaternion).normalize();
  return y;
}

}  // namespace rotorftc::sim
