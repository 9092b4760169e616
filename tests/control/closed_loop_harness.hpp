#pragma once
// A small closed-loop simulator for the controller tests and tuning: QuadrotorPlant::derivative
// integrated with RK4 at 1 kHz, zero-order-hold rotor commands, a FaultSchedule, gyro white noise
// (sigma = density / sqrt(dt_ctrl)) and the true position, velocity and attitude. It stands in
// for src/rotorftc/sim until that exists; it is test code, not library code.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

#include "rotorftc/control/cascade_controller.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/model/multirotor.hpp"

namespace rotorftc::control::testing {

struct HarnessConfig {
  double duration_s = 40.0;
  double physics_dt_s = 1e-3;
  double fault_time_s = 10.0;
  double fault_loss = 0.0;      // loss of effectiveness of `fault_rotor` from fault_time_s
  int fault_rotor = 0;          // rotor 1 of the paper
  double gyro_noise_density_radps_rthz = 0.003;
  std::uint64_t seed = 1;
  bool measured_rotor_speed = false;  // give the controller the true rotor speeds
  double settle_s = 2.0;        // attitude-hold metrics start this long after the fault
};

struct HarnessResult {
  bool diverged = false;           // attitude lost or state non-finite (run stopped)
  double t_end_s = 0.0;
  double rmse_total_m = 0.0;        // whole flight
  double rmse_before_fault_m = 0.0;
  double rmse_after_fault_m = 0.0;  // from the fault time to the end
  double max_error_after_fault_m = 0.0;
  Vec4 mean_rotor_before_rpm = Vec4::Zero();
  Vec4 mean_rotor_after_rpm = Vec4::Zero();   // from fault + settle to the end
  double max_rotor1_after_rpm = 0.0;
  double rotor_cmd_at_max_fraction = 0.0;     // after the fault: steps with a command at max
  Vec3 max_euler_error_settled_rad = Vec3::Zero();  // |euler_cmd - euler| after fault + settle
  Vec3 rms_euler_error_settled_rad = Vec3::Zero();
  double max_yaw_deviation_settled_rad = 0.0;  // |psi - psi_ref| after fault + settle
  double max_tilt_rad = 0.0;                   // whole flight
  Vec3 final_omega_hat = Vec3::Ones();
  Vec3 final_sigma_hat = Vec3::Zero();
  Vec3 final_theta_hat = Vec3::Zero();
};

/// Called after every controller step with the time, the plant state and the controller status.
using StepObserver =
    std::function<void(double, const model::PlantState&, const ControllerStatus&)>;

/// Flies `traj` with the plant `vehicle`; the controller uses `ctrl_vehicle` as its model
/// (the plant's parameters when not given).
inline HarnessResult run_closed_loop(const model::VehicleParams& vehicle,
                                     const ControllerParams& ctrl_params, const Trajectory& traj,
                                     const HarnessConfig& cfg, const StepObserver& observer = {},
                                     const model::VehicleParams* ctrl_vehicle = nullptr) {
  const model::MultirotorPlant plant(vehicle);
  CascadeController ctrl(ctrl_vehicle ? *ctrl_vehicle : vehicle, ctrl_params);
  model::FaultSchedule faults;
  if (cfg.fault_loss > 0.0) {
    model::FaultEvent e;
    e.rotor = cfg.fault_rotor;
    e.t_start_s = cfg.fault_time_s;
    e.loss = cfg.fault_loss;
    faults.add(e);
  }
  math::Rng rng(math::derive_seed(cfg.seed, static_cast<std::uint64_t>(math::Stream::kGyro)));

  const double dt_c = ctrl.dt_s();
  const int substeps = std::max(1, static_cast<int>(std::lround(dt_c / cfg.physics_dt_s)));
  const double h = dt_c / substeps;
  const double gyro_sigma = cfg.gyro_noise_density_radps_rthz / std::sqrt(dt_c);

  const TrajectoryPoint ref0 = traj.evaluate(0.0);
  model::PlantState s = plant.hover_state(ref0.p_W_m, ref0.yaw_rad);
  model::StateVector x = model::pack(s);

  ControllerInput in;
  in.p_W_m = s.p_W_m;
  in.euler_rad = math::euler_from_quat(s.q_WB);
  in.rotor_speed_rpm = s.rotor_speed_rpm;
  in.has_rotor_speed = true;  // start at the true hover speeds
  ctrl.reset(in);
  in.has_rotor_speed = cfg.measured_rotor_speed;

  HarnessResult res;
  double se_total = 0, se_before = 0, se_after = 0;
  long n_total = 0, n_before = 0, n_after = 0, n_settled = 0, n_at_max = 0;
  Vec3 se_euler = Vec3::Zero();
  Vec4 sum_before = Vec4::Zero(), sum_after = Vec4::Zero();
  long n_rot_before = 0;
  const long steps = std::lround(cfg.duration_s / dt_c);
  model::PlantInput u;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt_c;
    s = model::unpack(x);
    in.t_s = t;
    in.p_W_m = s.p_W_m;
    in.v_W_mps = s.v_W_mps;
    in.euler_rad = math::euler_from_quat(s.q_WB);
    for (int i = 0; i < 3; ++i) in.gyro_B_radps[i] = s.omega_B_radps[i] + gyro_sigma * rng.normal();
    in.rotor_speed_rpm = s.rotor_speed_rpm;
    const TrajectoryPoint ref = traj.evaluate(t);
    u.rotor_cmd_rpm = ctrl.update(in, ref);
    const ControllerStatus& st = ctrl.status();
    if (observer) observer(t, s, st);

    // Metrics at the sample instant.
    // Lost: non-finite state, beyond 1 km, or tilted past 80 degrees (attitude control lost).
    const double e2 = (ref.p_W_m - s.p_W_m).squaredNorm();
    const double cos_tilt = std::cos(in.euler_rad[0]) * std::cos(in.euler_rad[1]);
    if (!std::isfinite(e2) || e2 > 1e6 || cos_tilt < std::cos(80.0 * kPi / 180.0)) {
      res.diverged = true;
      res.t_end_s = t;
      break;
    }
    res.max_tilt_rad = std::max(res.max_tilt_rad, std::acos(std::clamp(cos_tilt, -1.0, 1.0)));
    se_total += e2;
    ++n_total;
    if (t < cfg.fault_time_s) {
      se_before += e2;
      ++n_before;
      sum_before += s.rotor_speed_rpm;
      ++n_rot_before;
    } else {
      se_after += e2;
      ++n_after;
      res.max_error_after_fault_m = std::max(res.max_error_after_fault_m, std::sqrt(e2));
      if (u.rotor_cmd_rpm.maxCoeff() >= vehicle.rotor_speed_max_rpm - 1e-6) ++n_at_max;
      if (t >= cfg.fault_time_s + cfg.settle_s) {
        Vec3 ee = st.euler_cmd_rad - in.euler_rad;
        ee[2] = math::wrap_pi(ee[2]);
        res.max_euler_error_settled_rad = res.max_euler_error_settled_rad.cwiseMax(ee.cwiseAbs());
        se_euler += ee.cwiseProduct(ee);
        res.max_yaw_deviation_settled_rad =
            std::max(res.max_yaw_deviation_settled_rad,
                     std::abs(math::wrap_pi(ref.yaw_rad - in.euler_rad[2])));
        sum_after += s.rotor_speed_rpm;
        res.max_rotor1_after_rpm = std::max(res.max_rotor1_after_rpm, s.rotor_speed_rpm[0]);
        ++n_settled;
      }
    }

    for (int j = 0; j < substeps; ++j) {
      const double tj = t + j * h;
      // RK4 with the fault evaluated at each stage time and the command held (ZOH).
      u.effectiveness = faults.effectiveness(tj);
      const model::StateVector k1 = plant.derivative(x, u);
      u.effectiveness = faults.effectiveness(tj + 0.5 * h);
      const model::StateVector k2 = plant.derivative(x + 0.5 * h * k1, u);
      const model::StateVector k3 = plant.derivative(x + 0.5 * h * k2, u);
      u.effectiveness = faults.effectiveness(tj + h);
      const model::StateVector k4 = plant.derivative(x + h * k3, u);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      x.segment<4>(6).normalize();
    }
    res.t_end_s = t + dt_c;
  }
  auto rms = [](double se, long n) { return n > 0 ? std::sqrt(se / static_cast<double>(n)) : 0.0; };
  res.rmse_total_m = rms(se_total, n_total);
  res.rmse_before_fault_m = rms(se_before, n_before);
  res.rmse_after_fault_m = rms(se_after, n_after);
  if (n_rot_before > 0) res.mean_rotor_before_rpm = sum_before / static_cast<double>(n_rot_before);
  if (n_settled > 0) {
    res.mean_rotor_after_rpm = sum_after / static_cast<double>(n_settled);
    res.rms_euler_error_settled_rad = (se_euler / static_cast<double>(n_settled)).cwiseSqrt();
  }
  if (n_after > 0) res.rotor_cmd_at_max_fraction = static_cast<double>(n_at_max) / static_cast<double>(n_after);
  const ControllerStatus& st = ctrl.status();
  res.final_omega_hat = st.omega_hat;
  res.final_sigma_hat = st.sigma_hat_radps2;
  res.final_theta_hat = st.theta_hat_1ps;
  if (res.diverged) res.rmse_after_fault_m = res.rmse_total_m = 1e9;
  return res;
}

}  // namespace rotorftc::control::testing
