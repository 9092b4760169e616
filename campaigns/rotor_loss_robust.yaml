# ftc_indi on randomised vehicles (issue 21, item 4; docs/ftc.md, "Randomised vehicles"): every
# flight has its own true vehicle, drawn around the controller's nominal S500 model, on the
# realistic sensing preset (EKF + motion capture, IMU 2 ms late and 3 cm off the CoM, rotor
# telemetry 2 ms late, commands 6 ms late; the controller is told these latencies). What the
# controller does not know, drawn per flight:
#   - mass +-10% and inertia +-30% (model_error.*_scale = model / true in [1/1.1, 1/0.9] and
#     [1/1.3, 1/0.7]);
#   - each rotor's b and d +-10% and motor bandwidth +-50%, independently
#     (model_error.rotors[]);
#   - the centre of mass off by up to 11 mm (x and y each within +-7 mm, z within +-5 mm);
#   - 0 to 4 ms more gyro delay than it compensates (model_error.gyro_delay_steps 0 to 2).
# The controller declares the uncertainty it is built for (controller.ftc.uncertainty.*: mass
# 10%, inertia 30%, each rotor's b 10%, the centre of mass 1 cm; latency.gyro_uncertainty_s: the
# gyro up to 4 ms later than the preset's 2 ms, compensated at that upper end) and learns its
# moment effectiveness (fdi.adapt_moment) and its collective thrust effectiveness
# (fdi.adapt_thrust); a rotor it stops as lost is used again only once its estimate exceeds 0.3
# (fdi.restart_threshold), and is out of the allocation while stopped; a rotor's loss is raised
# when it exceeds what the declared uncertainty can cause along that rotor's own signature
# (fdi.hypothesis_bound). While spinning, the rate loop predicts 6 ms further than the delay's
# upper end (latency.gyro_lead_s: phase lead for the spinning hover's 60 1/s rate loop), and the
# moment scale moves at most 1/s (fdi.adapt_rate_limit_1ps: a fault's first milliseconds cannot
# carry it to a bound before the detection freezes it).
# Healthy flights (loss 0), 50% and complete losses of each rotor at t = 10 s, 20 vehicles each:
# 4 rotors x 3 losses x 20 = 240 flights of 40 s.
#   rotorftc campaign campaigns/rotor_loss_robust.yaml --out out/robust --jobs 2
# summary.md counts false alarms and false isolations, and ranks the sampled keys by their
# correlation with failure.
name: rotor_loss_robust
base: ../scenarios/realistic/fault50.yaml
seed: 2121
seeds: 1
set:
  controller.ftc.uncertainty.mass: 0.1
  controller.ftc.uncertainty.inertia: 0.3
  controller.ftc.uncertainty.rotor_thrust_coefficient: 0.1  # each rotor on its own
  controller.ftc.uncertainty.com_offset_m: 0.01
  controller.ftc.latency.gyro_uncertainty_s: 0.004  # the gyro may be up to 4 ms later than told
  controller.ftc.latency.gyro_lead_s: 0.006  # while spinning, predict 6 ms beyond that upper end
  controller.ftc.fdi.adapt_moment: true
  controller.ftc.fdi.adapt_thrust: true
  controller.ftc.fdi.adapt_rate_limit_1ps: 1.0  # the moment scale moves at most 1 per second
  controller.ftc.fdi.restart_threshold: 0.3  # a stopped rotor restarts only above 0.3, and is out of the allocation
  controller.ftc.fdi.hypothesis_bound: true  # each rotor's loss tested against the bound along its own signature
  model_error.rotors: [{}, {}, {}, {}]  # one item per rotor, for the sampled keys below
grid:
  faults.0.rotor: [1, 2, 3, 4]
  faults.0.loss: [0.0, 0.5, 1.0]
sample:
  samples: 20
  keys:
    model_error.mass_scale: {uniform: [0.909, 1.111]}
    model_error.inertia_scale: {uniform: [0.769, 1.429]}
    model_error.rotors.0.thrust_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.1.thrust_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.2.thrust_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.3.thrust_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.0.torque_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.1.torque_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.2.torque_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.3.torque_coeff_scale: {uniform: [0.909, 1.111]}
    model_error.rotors.0.motor_bandwidth_scale: {uniform: [0.667, 2.0]}
    model_error.rotors.1.motor_bandwidth_scale: {uniform: [0.667, 2.0]}
    model_error.rotors.2.motor_bandwidth_scale: {uniform: [0.667, 2.0]}
    model_error.rotors.3.motor_bandwidth_scale: {uniform: [0.667, 2.0]}
    model_error.com_offset_x_m: {uniform: [-0.007, 0.007]}
    model_error.com_offset_y_m: {uniform: [-0.007, 0.007]}
    model_error.com_offset_z_m: {uniform: [-0.005, 0.005]}
    model_error.gyro_delay_steps: {integer: [0, 2]}
