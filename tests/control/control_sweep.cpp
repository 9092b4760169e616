// Tuning and comparison tool (not a test): flies the helix scenario with the closed-loop harness
// for a list of fault levels and prints one row per level. Reproduces the tables in
// docs/controller.md. Usage:
//   control_sweep [key=value ...]
// keys: rate_hz, feedback=cmd|act, mrac=0|1, omega=scalar|axis, alloc=clamp|yawlast,
//       losses=0,0.2,0.4,0.5,0.6, duration, fault_time, noise, seed, measured=0|1, yaw=const|tangent
//       and gains: am_rp, am_y, att_rp, att_y, g_theta, g_sigma, g_omega, kp_xy, ki_xy, kd_xy,
//       kp_z, ki_z, kd_z, aw=none|cond|back, drag_ff=0|1, hold=0|1, inc_gain
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "closed_loop_harness.hpp"

using namespace rotorftc;
using namespace rotorftc::control;

int main(int argc, char** argv) {
  ControllerParams cp;
  testing::HarnessConfig cfg;
  HelixParams hp;
  std::vector<double> losses{0.0, 0.2, 0.4, 0.5, 0.6};
  std::string trace;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "bad argument %s\n", a.c_str());
      return 2;
    }
    const std::string k = a.substr(0, eq), v = a.substr(eq + 1);
    const double d = std::atof(v.c_str());
    if (k == "rate_hz") cp.rate_hz = d;
    else if (k == "feedback") cp.indi.feedback = v == "cmd" ? IndiFeedback::kCommandedMoment : IndiFeedback::kFilteredActuator;
    else if (k == "mrac") cp.mrac.enabled = d != 0.0;
    else if (k == "omega") cp.mrac.omega_mode = v == "axis" ? OmegaMode::kPerAxis : OmegaMode::kScalar;
    else if (k == "alloc") cp.allocation.mode = v == "yawlast" ? AllocationMode::kYawLast : v == "thrustlast" ? AllocationMode::kThrustLast : AllocationMode::kClamp;
    else if (k == "losses") {
      losses.clear();
      std::stringstream ss(v);
      std::string item;
      while (std::getline(ss, item, ',')) losses.push_back(std::atof(item.c_str()));
    } else if (k == "duration") cfg.duration_s = d;
    else if (k == "fault_time") cfg.fault_time_s = d;
    else if (k == "noise") cfg.gyro_noise_density_radps_rthz = d;
    else if (k == "seed") cfg.seed = static_cast<std::uint64_t>(d);
    else if (k == "measured") cfg.measured_rotor_speed = d != 0.0;
    else if (k == "yaw") hp.yaw_mode = v == "tangent" ? YawMode::kTangent : YawMode::kConstant;
    else if (k == "am_rp") cp.mrac.reference_poles_radps.head<2>().setConstant(d);
    else if (k == "am_y") cp.mrac.reference_poles_radps[2] = d;
    else if (k == "att_rp") cp.attitude.gain_1ps.head<2>().setConstant(d);
    else if (k == "att_y") cp.attitude.gain_1ps[2] = d;
    else if (k == "g_theta") cp.mrac.gamma_theta = d;
    else if (k == "g_sigma") cp.mrac.gamma_sigma = d;
    else if (k == "g_omega") cp.mrac.gamma_omega = d;
    else if (k == "kp_xy") cp.position.kp_1ps2.head<2>().setConstant(d);
    else if (k == "ki_xy") cp.position.ki_1ps3.head<2>().setConstant(d);
    else if (k == "kd_xy") cp.position.kd_1ps.head<2>().setConstant(d);
    else if (k == "kp_z") cp.position.kp_1ps2[2] = d;
    else if (k == "ki_z") cp.position.ki_1ps3[2] = d;
    else if (k == "kd_z") cp.position.kd_1ps[2] = d;
    else if (k == "aw") cp.position.anti_windup = v == "none" ? AntiWindup::kNone : v == "cond" ? AntiWindup::kConditional : AntiWindup::kBackCalculation;
    else if (k == "drag_ff") cp.position.drag_feedforward = d != 0.0;
    else if (k == "trace") trace = v;
    else if (k == "motor_bw" || k == "inertia_scale") continue;
    else if (k == "ybud") cp.allocation.yaw_error_budget_rad = d;
    else if (k == "tfilt") cp.thrust_available_filter_s = d;
    else if (k == "om_min") cp.mrac.omega_min = d;
    else if (k == "om_max") cp.mrac.omega_max = d;
    else if (k == "filt_wn") cp.indi.filter.natural_freq_radps = d;
    else if (k == "tlim") cp.thrust_limit_from_allocation = d != 0.0;
    else if (k == "hprio") cp.position.horizontal_priority_accel_mps2 = d;
    else {
      std::fprintf(stderr, "unknown key %s\n", k.c_str());
      return 2;
    }
  }
  model::VehicleParams vehicle;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("motor_bw=", 0) == 0) vehicle.motor_bandwidth_radps = std::atof(a.c_str() + 9);
  }
  // Controller's model of the vehicle: inertia scaled by inertia_scale (model mismatch).
  model::VehicleParams ctrl_vehicle = vehicle;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("inertia_scale=", 0) == 0) ctrl_vehicle.inertia_kgm2 *= std::atof(a.c_str() + 14);
  }
  const HelixTrajectory traj(hp);
  std::printf("%5s %8s %8s %8s %8s %7s %7s %7s %7s %7s %6s %6s %6s %6s %6s %6s\n", "loss", "rmse", "before",
              "after", "maxerr", "w1_rpm", "w2_rpm", "w1max", "atmax", "yawdev", "rollE", "pitchE",
              "yawE", "om_r", "om_y", "tilt");
  for (double loss : losses) {
    cfg.fault_loss = loss;
    std::ofstream out;
    testing::StepObserver obs;
    if (!trace.empty()) {
      out.open(trace + "_" + std::to_string(static_cast<int>(loss * 100)) + ".csv");
      out << "t,ex,ey,ez,phi,theta,psi,phic,thetac,psic,p,q,r,Rp,Rq,Rr,xmp,xmq,xmr,vp,vq,vr,w1,w2,w3,w4,c1,c2,c3,c4,T,Mx,My,Mz,om0,om1,om2,s0,s1,s2,iz\n";
      obs = [&out](double t, const model::PlantState& s, const ControllerStatus& st) {
        const Vec3 e = math::euler_from_quat(s.q_WB);
        out << t;
        auto w = [&out](const auto& v) { for (int i = 0; i < v.size(); ++i) out << ',' << v[i]; };
        w(st.position_error_m); w(e); w(st.euler_cmd_rad); w(s.omega_B_radps); w(st.rate_cmd_radps);
        w(st.xm_radps); w(st.v_radps2); w(s.rotor_speed_rpm); w(st.rotor_cmd_rpm);
        out << ',' << st.thrust_cmd_N; w(st.moment_cmd_Nm); w(st.omega_hat); w(st.sigma_hat_radps2);
        out << ',' << st.position_integral_mps2[2] << '\n';
      };
    }
    const testing::HarnessResult r = testing::run_closed_loop(vehicle, cp, traj, cfg, obs, &ctrl_vehicle);
    if (r.diverged) {
      std::printf("%5.2f diverged at t = %.2f s\n", loss, r.t_end_s);
      continue;
    }
    std::printf("%5.2f %8.4f %8.4f %8.4f %8.4f %7.0f %7.0f %7.0f %7.3f %7.4f %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f\n",
                loss, r.rmse_total_m, r.rmse_before_fault_m, r.rmse_after_fault_m,
                r.max_error_after_fault_m, r.mean_rotor_after_rpm[0], r.mean_rotor_after_rpm[1],
                r.max_rotor1_after_rpm, r.rotor_cmd_at_max_fraction, r.max_yaw_deviation_settled_rad,
                r.max_euler_error_settled_rad[0], r.max_euler_error_settled_rad[1],
                r.max_euler_error_settled_rad[2], r.final_omega_hat[0], r.final_omega_hat[2], r.max_tilt_rad);
  }
  return 0;
}
