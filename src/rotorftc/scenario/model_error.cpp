#include "rotorftc/scenario/model_error.hpp"

#include <cmath>

namespace rotorftc::scenario {
namespace {

void scale_if_set(double& value, double factor) {
  if (!std::isnan(value)) value *= factor;  // NaN: the rotor inherits the (scaled) vehicle value
}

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
    r.position_m += e.com_offset_m();
  }
  // Per-rotor factors: an inherited (unset) coefficient becomes the rotor's own, so that only
  // this rotor changes.
  for (std::size_t i = 0; i < e.rotors.size() && i < m.rotors.size(); ++i) {
    const RotorModelError& r = e.rotors[i];
    if (r.none()) continue;
    model::RotorSpec& spec = m.rotors[i];
    const int k = static_cast<int>(i);
    spec.thrust_coeff_N_per_rpm2 = m.thrust_coeff(k) * r.thrust_coeff_scale;
    spec.torque_coeff_Nm_per_rpm2 = m.torque_coeff(k) * r.torque_coeff_scale;
    spec.motor_bandwidth_radps = m.motor_bandwidth(k) * r.motor_bandwidth_scale;
  }
  return m;
}

}  // namespace rotorftc::scenario
