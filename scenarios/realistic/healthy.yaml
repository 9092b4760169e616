# The realistic preset (docs/sensing.md): the paper's helix raised to 10 m, flown on what a real
# vehicle senses. The controller reads the EKF's estimate (estimator.type ekf) from
#  - an IMU 3 cm off the centre of mass (forward), 2000 deg/s and 16 g ranges (the defaults),
#    delivered 2 ms late (one control period),
#  - motion capture: position at 100 Hz, 1 mm noise, 10 ms late,
#  - a magnetometer at 50 Hz,
#  - ESC rotor-speed telemetry at 500 Hz (every control step), 2 ms late,
# and its commands reach the motors 5 ms late (actuator.delay_s; whole control periods: 6 ms).
# ftc_indi is told these latencies (controller.ftc.latency.from_scenario), and that the gyro may
# be up to 2 ms later still (latency.gyro_uncertainty_s), and predicts across them (docs/ftc.md,
# "Latency"); the other controllers fly them uncompensated.
base: ../paper/healthy.yaml
name: realistic_healthy
description: "Helix at 10 m, no fault, EKF + mocap, IMU 2 ms late and 3 cm off the CoM, 5 ms actuator delay"
trajectory:
  helix:
    centre_m: [0, 0, -10]
sensors:
  imu:
    delay_s: 0.002
    position_m: [0.03, 0, 0]
  position:
    source: mocap
  mag:
    rate_hz: 50
  rotor_speed:
    rate_hz: 500
    delay_s: 0.002
estimator:
  type: ekf
actuator:
  delay_s: 0.005
controller:
  ftc:
    latency:
      from_scenario: true
      # The gyro may be up to 2 ms later than told: the rate loop predicts across 4 ms. Predicting
      # past a delay that is not there costs next to nothing; one step too few is what crashes a
      # complete loss (docs/ftc.md 4a, docs/sensing.md).
      gyro_uncertainty_s: 0.002
    # With 8 ms in the loop the vehicle drifts further while the spin builds up after a complete
    # loss; more horizontal priority under the thrust limit (1.3 by default) brings it back
    # sooner (docs/sensing.md). With the range above, the worst settled RMSE of 240 complete
    # losses of 40 s is 0.169 m at 1.7 and 0.205 m at 1.6 (1.6 is better in 25 s flights and
    # with GPS; the targets are on the 40 s flights).
    position_reduced:
      horizontal_priority_accel_mps2: 1.7
