# Resolved campaign written by rotorftc campaign. `--resume` and `rotorftc merge` compare its id
# (a hash of everything below `shard`); the shard K/N runs the runs K, K + N, K + 2N, ...
id: 0ef823f82946a792
source: c_ok.yaml
shard: 0/1
name: c
base: ../scenarios/paper/fault50.yaml
set:
  - "duration_s=1"
  - "log.rate_hz=0"
seed: 1
seeds: 1
grid:
  - key: faults.0.loss
    values: ["0.1", "0.2"]
samples: 0
sample:
  []
runs: 2
base_scenario: |
  # Fully resolved scenario written by rotorftc: rerun with `rotorftc run scenario.yaml`.
  # The vehicle ('s500') is held by value under vehicle_overrides.
  name: fault50
  description: Helix, 50% loss on rotor 1 at t = 10 s (Figs. 21-25)
  vehicle: ""
  vehicle_overrides:
    name: s500
    mass_kg: 1.6
    gravity_mps2: 9.81
    inertia_kgm2: [0.0176, 0.0176, 0.0362]
    thrust_coeff_N_per_rpm2: 2.01984e-07
    torque_coeff_Nm_per_rpm2: 4.181069e-09
    rotor_inertia_kgm2: 6.5e-05
    motor_bandwidth_radps: 30
    motor_gain: 1
    rotor_speed_min_rpm: 0
    rotor_speed_max_rpm: 6250
    drag_translational_Nspm: [0.25, 0.25, 0.25]
    drag_rotational_Nms2: [0.001, 0.001, 0.001]
    rotor_reaction_torque: false
    rotors:
      - {position_m: [0, 0.243, 0], spin: ccw}
      - {position_m: [0, -0.243, 0], spin: ccw}
      - {position_m: [0.243, 0, 0], spin: cw}
      - {position_m: [-0.243, 0, 0], spin: cw}
  seed: 1
  duration_s: 1
  sim:
    dt_s: 0.001
    integrator: rk4
    crash_altitude_m: 0
    max_inverted_s: 2
  initial:
    offset_m: [0, 0, 0]
    euler_rad: [0, 0, 0]
    rate_radps: [0, 0, 0]
  sensors:
    measured_rotor_speed: false
    gyro:
      noise_density_radps_rthz: 0.001
      bias_radps: [0, 0, 0]
    accel:
      noise_density_mps2_rthz: 0.02
      bias_mps2: [0, 0, 0]
  log:
    rate_hz: 0
  metrics:
    recovery_band_m: 0.1
    recovery_window_s: 1
    settle_time_s: 0
    settle_after_fault_s: 5
  wind:
    mean_mps: [0, 0, 0]
    dryden:
      enabled: false
      w20_mps: 15
      prob_exceedance: 0.01
      scale_length_high_m: 533.4
      min_airspeed_mps: 1
      sample_rate_hz: 100
      ground_altitude_m: 0
  trajectory:
    type: helix
    helix:
      centre_m: [0, 0, -2]
      radius_m: 2
      angular_rate_radps: 0.5
      climb_rate_mps: 0.1
      start_angle_rad: 0
      t_start_s: 0
      ramp_s: 3
      yaw_mode: constant
      yaw_rad: 0
    hover:
      position_m: [0, 0, -2]
      yaw_rad: 0
    waypoints:
      cruise_speed_mps: 1
      yaw_rate_max_radps: 0.5
      min_segment_s: 0.5
      t_start_s: 0
      points:
        []
  controller:
    type: indi_mrac
    rate_hz: 500
    position:
      kp_1ps2: [5, 5, 12]
      ki_1ps3: [2, 2, 8]
      kd_1ps: [4, 4, 7]
      integral_limit_mps2: [3, 3, 4]
      anti_windup: back_calculation
      back_calculation_gain_1ps: 2
      velocity_feedforward: true
      drag_feedforward: false
      tilt_max_rad: 0.6
      thrust_min_N: 0.5
      thrust_max_fraction: 1
      min_vertical_accel_mps2: 1
      horizontal_priority_accel_mps2: 1
    attitude:
      gain_1ps: [7, 7, 3]
      rate_limit_radps: [3, 3, 1.5]
      euler_rate_feedforward: true
    indi:
      feedback: filtered_actuator
      filter:
        natural_freq_radps: 50
        damping: 0.55
      use_measured_rotor_speed: true
    mrac:
      enabled: true
      omega_mode: scalar
      reference_poles_radps: [30, 30, 8]
      lyapunov_q: [1, 1, 1]
      gamma_theta: 50
      gamma_sigma: 200
      gamma_omega: 0
      theta_max_1ps: 5
      sigma_max_radps2: 50
      omega_min: 0.5
      omega_max: 2
      omega_init: 1
      projection_tolerance: 0.1
    allocation:
      mode: thrust_last
      yaw_error_budget_rad: 0.15
    thrust_limit_from_allocation: true
    thrust_available_filter_s: 0.05
    ftc:
      position:
        kp_1ps2: [5, 5, 12]
        ki_1ps3: [2, 2, 8]
        kd_1ps: [4, 4, 7]
        integral_limit_mps2: [3, 3, 4]
        anti_windup: back_calculation
        back_calculation_gain_1ps: 2
        velocity_feedforward: true
        drag_feedforward: false
        tilt_max_rad: 0.6
        thrust_min_N: 0.5
        thrust_max_fraction: 1
        min_vertical_accel_mps2: 1
        horizontal_priority_accel_mps2: 1
      position_reduced:
        kp_1ps2: [5, 5, 12]
        ki_1ps3: [2, 2, 8]
        kd_1ps: [4, 4, 7]
        integral_limit_mps2: [3, 3, 4]
        anti_windup: back_calculation
        back_calculation_gain_1ps: 2
        velocity_feedforward: true
        drag_feedforward: false
        tilt_max_rad: 0.6
        thrust_min_N: 0.5
        thrust_max_fraction: 1
        min_vertical_accel_mps2: 1
        horizontal_priority_accel_mps2: 1.3
      position_dual:
        kp_1ps2: [5, 5, 12]
        ki_1ps3: [2, 2, 8]
        kd_1ps: [12, 12, 7]
        integral_limit_mps2: [3, 3, 4]
        anti_windup: back_calculation
        back_calculation_gain_1ps: 2
        velocity_feedforward: true
        drag_feedforward: false
        tilt_max_rad: 0.6
        thrust_min_N: 0.5
        thrust_max_fraction: 1
        min_vertical_accel_mps2: 1
        horizontal_priority_accel_mps2: 1
      tilt_gain_1ps: 7
      reduced_tilt_gain_1ps: 7
      dual_loss_tilt_gain_1ps: 12
      yaw_gain_1ps: 3
      tilt_rate_limit_radps: 4
      yaw_rate_limit_radps: 1.5
      rate_gain_1ps: [60, 60, 8]
      indi_model_terms: true
      coupling_assist: true
      coupling_min_1ps: 1
      coupling_rate_limit_radps: 2
      coupling_time_constant_s: 0.05
      fdi:
        filter:
          natural_freq_radps: 50
          damping: 0.55
        detection_threshold: 0.15
        explained_min: 0.8
        residual_floor_radps2: 3
        persistence: 3
        min_speed_fraction: 0.2
        estimation_time_constant_s: 0.02
        thrust_weight: 0.1
        lost_threshold: 0.05
        max_faults: 2
        pair_hypotheses: true
      allocation:
        thrust_weight: 10
        moment_weights: [30, 30, 0.3]
        regularisation: 1e-04
        max_iterations: 40
      reduced_yaw_weight: 0
      spin:
        opposite_ratio: 0.75
        failed_usable_fraction: 0.9
      spin_schedule: true
      spin_schedule_exponent: 2
      hold_yaw_min_ratio: 0.98
      hold_yaw_return_ratio: 1.15
      mode_persistence_s: 0.04
      thrust_margin: 0.05
      reduced_speed_headroom: 0.97
      remove_coning: true
      coning_min_spin_radps: 5
    ndi:
      rate_gain_1ps: [30, 30, 8]
      rate_integral_gain_1ps2: [0, 0, 0]
      rate_integral_limit_radps2: [60, 60, 10]
      gyroscopic: true
      rotational_drag: true
      use_measured_rotor_speed: true
    pid:
      attitude:
        gain_1ps: [6.5, 6.5, 2.8]
        yaw_weight: 0.4
        rate_limit_radps: [3.84, 3.84, 3.49]
        yaw_rate_feedforward: true
      rate:
        kp_1ps: [30, 30, 8]
        ki_1ps2: [200, 200, 8]
        kd: [0.15, 0.15, 0]
        kff_1ps: [0, 0, 0]
        integral_limit_radps2: [60, 60, 5]
        i_factor_rate_radps: 6.981
        dterm_filter:
          natural_freq_radps: 188.5
          damping: 0.707
  model_error:
    inertia_scale: 1
    mass_scale: 1
    motor_bandwidth_scale: 1
    thrust_coeff_scale: 1
    torque_coeff_scale: 1
    gyro_delay_steps: 0
  faults:
    - {rotor: 1, type: step, loss: 0.5, t_start_s: 10, t_end_s: .inf, loss_start: 0, ramp_s: 0, period_s: 1, duty: 0.5}

