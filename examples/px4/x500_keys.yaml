# The vehicle keys of PX4's Gazebo x500 that a PX4 parameter file does not hold
# (rotorftc vehicle from-px4 x500.params --keys x500_keys.yaml --out x500.yaml; docs/vehicles.md).
# Each in the vehicle file's value/unit/provenance form; the provenance is carried into the file.
name: x500
mass_kg:
  value: 2.0
  unit: kg
  provenance: "Gazebo x500_base model.sdf, base_link mass"
inertia_kgm2:
  value: [0.02166666666666667, 0.02166666666666667, 0.04]
  unit: kg m^2
  provenance: "Gazebo x500_base model.sdf, base_link ixx, iyy, izz"
motor_bandwidth_radps:
  value: 80.0
  unit: rad/s
  provenance: "Gazebo x500 model.sdf motor plugin, 1 / timeConstantUp = 1 / 0.0125 s (timeConstantDown is 0.025 s)"
rotor_inertia_kgm2:
  value: 6.5e-5
  unit: kg m^2
  provenance: "estimate: 10-inch propeller plus motor bell, as vehicles/s500.yaml"
rotor_reaction_torque:
  value: true
  unit: "1"
  provenance: "the yaw reaction of accelerating rotors is modelled"
