# complete_loss.yaml flown by ftc_indi configured for a vehicle that is not its model
# (docs/ftc.md section 6a, "The robust configuration"): the model uncertainty it is built for
# declared, its moment and collective thrust effectiveness learned, the gyro declared up to 4 ms
# later than told, and more horizontal priority in the spinning hover. On the single-error grid
# (inertia +-30 %, b and mass +-10 %, motor 1.5x slower or faster without telemetry, 2 or 4 ms
# of unknown gyro delay; each of rotors 1-4, seeds 1-10) every flight completes, settles within
# 0.28 m, loses at most 4.1 m of altitude and blames no healthy rotor. The controller reads the
# true state with no delay (the ideal loop); on the realistic preset this configuration does not
# meet those figures (docs/ftc.md).
#   rotorftc run scenarios/ftc/robust_complete_loss.yaml --out out/robust --set model_error.inertia_scale=0.769
base: complete_loss.yaml
name: ftc_robust_complete_loss
description: "complete_loss.yaml, ftc_indi with declared uncertainty, moment and thrust adaptation"
controller:
  ftc:
    uncertainty:
      mass: 0.1
      inertia: 0.3
      thrust_coefficient: 0.1
      motor_bandwidth: 0.5  # the motor model may be 1.5x off (no rotor telemetry here)
    fdi:
      adapt_moment: true
      adapt_thrust: true
    latency:
      gyro_uncertainty_s: 0.004
    position_reduced:
      horizontal_priority_accel_mps2: 2.0
