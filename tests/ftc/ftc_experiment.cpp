// Experiment driver for the tables of docs/ftc.md (not a test). Usage:
//   ftc_experiment case=<name> [rotor=1..4] [loss=0.5] [seed=1] [turb=0] [raised=0] [hover=0]
//                  [duration=40] [mass=1.6] [series=0] [key=value ...]
// Prints one line of metrics (and the events); series=1 prints a 20 Hz time series.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "ftc_flight.hpp"

using namespace rotorftc;
using namespace rotorftc::ftc_testing;

int main(int argc, char** argv) {
  std::map<std::string, std::string> kv;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    const auto p = a.find('=');
    if (p == std::string::npos) { std::fprintf(stderr, "bad argument %s\n", argv[i]); return 2; }
    kv[a.substr(0, p)] = a.substr(p + 1);
  }
  auto num = [&](const char* k, double d) { return kv.count(k) ? std::atof(kv[k].c_str()) : d; };
  FlightConfig c;
  c.duration_s = num("duration", 40.0);
  c.seed = static_cast<std::uint64_t>(num("seed", 1));
  c.turbulence = num("turb", 0) != 0;
  c.imu_noise = num("noise", 1) != 0;
  c.mass_kg = num("mass", 1.6);
  c.mass_scale = num("mass_scale", 1.0);
  c.crash_altitude_m = num("crash", 0.0);
  c.hover = num("hover", 0) != 0;
  const double loss = num("loss", 0.0);
  const int rotor = static_cast<int>(num("rotor", 1)) - 1;
  const double tf = num("tf", 10.0);
  if (loss > 0) c.faults.push_back(step_fault(rotor, loss, tf));
  if (kv.count("rotor2")) c.faults.push_back(step_fault(static_cast<int>(num("rotor2", 2)) - 1, num("loss2", 1.0), tf));
  if (num("raised", 0) != 0) c = raised(c);
  c.initial_euler_rad = Vec3(num("roll0", 0), num("pitch0", 0), num("yaw0", 0));
  c.initial_rates_radps = Vec3(num("p0", 0), num("q0", 0), num("r0", 0));
  if (kv.count("alt")) { c.hover_point_W_m.z() = -num("alt", 10); }
  auto& P = c.params;
  P.indi_model_terms = num("model_terms", 1) != 0;
  P.coupling_assist = num("assist", 1) != 0;
  P.coupling_time_constant_s = num("assist_tau", P.coupling_time_constant_s);
  P.coupling_rate_limit_radps = num("assist_lim", P.coupling_rate_limit_radps);
  P.reduced_speed_headroom = num("headroom", P.reduced_speed_headroom);
  P.remove_coning = num("coning", 1) != 0;
  P.position_reduced.kp_1ps2.x() = P.position_reduced.kp_1ps2.y() = num("rkp", P.position_reduced.kp_1ps2.x());
  P.position_reduced.kd_1ps.x() = P.position_reduced.kd_1ps.y() = num("rkd", P.position_reduced.kd_1ps.x());
  P.position_reduced.ki_1ps3.x() = P.position_reduced.ki_1ps3.y() = num("rki", P.position_reduced.ki_1ps3.x());
  P.spin_schedule_exponent = num("sched_exp", P.spin_schedule_exponent);
  P.position_reduced.horizontal_priority_accel_mps2 = num("rhp", P.position_reduced.horizontal_priority_accel_mps2);
  P.position_reduced.tilt_max_rad = num("rtilt", P.position_reduced.tilt_max_rad);
  P.position_reduced.kp_1ps2.z() = num("rkpz", P.position_reduced.kp_1ps2.z());
  P.position_reduced.kd_1ps.z() = num("rkdz", P.position_reduced.kd_1ps.z());
  P.position_reduced.ki_1ps3.z() = num("rkiz", P.position_reduced.ki_1ps3.z());
  P.fdi.estimation_time_constant_s = num("est_tau", P.fdi.estimation_time_constant_s);
  P.hold_yaw_min_ratio = num("hold_ratio", P.hold_yaw_min_ratio);
  P.mode_persistence_s = num("mode_persist", P.mode_persistence_s);
  P.tilt_gain_1ps = num("ktilt", P.tilt_gain_1ps);
  P.reduced_tilt_gain_1ps = num("rktilt", P.reduced_tilt_gain_1ps);
  P.dual_loss_tilt_gain_1ps = num("dktilt", P.dual_loss_tilt_gain_1ps);
  P.position_dual.kp_1ps2.x() = P.position_dual.kp_1ps2.y() = num("dkp", P.position_dual.kp_1ps2.x());
  P.position_dual.kd_1ps.x() = P.position_dual.kd_1ps.y() = num("dkd", P.position_dual.kd_1ps.x());
  P.position_dual.ki_1ps3.x() = P.position_dual.ki_1ps3.y() = num("dki", P.position_dual.ki_1ps3.x());
  P.position_dual.horizontal_priority_accel_mps2 = num("dhp", P.position_dual.horizontal_priority_accel_mps2);
  P.rate_gain_1ps.x() = P.rate_gain_1ps.y() = num("krate", P.rate_gain_1ps.x());
  P.rate_gain_1ps.z() = num("krate_z", P.rate_gain_1ps.z());
  P.allocation.weights[0] = num("wT", P.allocation.weights[0]);
  P.allocation.weights[1] = P.allocation.weights[2] = num("wpq", P.allocation.weights[1]);
  P.allocation.weights[3] = num("wr", P.allocation.weights[3]);
  P.reduced_yaw_weight = num("wr_red", P.reduced_yaw_weight);
  P.spin.opposite_ratio = num("rho", P.spin.opposite_ratio);
  P.spin_schedule = num("schedule", 1) != 0;
  P.tilt_rate_limit_radps = num("tilt_rate", P.tilt_rate_limit_radps);
  P.thrust_margin = num("margin", P.thrust_margin);
  P.fdi.detection_threshold = num("det_thr", P.fdi.detection_threshold);
  P.fdi.persistence = static_cast<int>(num("persist", P.fdi.persistence));
  P.position.tilt_max_rad = num("tilt_max", P.position.tilt_max_rad);
  if (num("known", 0) != 0) {
    c.known_fault_rotor = rotor;
    c.known_fault_effectiveness = 1.0 - loss;
    c.faults.clear();
    c.faults.push_back(step_fault(rotor, loss, 0.0));
  }
  c.start_spinning = num("start_eq", 0) != 0;
  c.measured_rotor_speed = num("rs", 1) != 0;
  c.sample_hz = num("series", 0) != 0 ? 20.0 : 0.0;

  if (num("eq", 0) != 0) {
    RotorVector e = RotorVector::Ones(4);
    e[rotor] = 1.0 - loss;
    const auto q = control::ftc::solve_spin_equilibrium(s500_airframe(), e, rotor, P.spin);
    std::printf("ok=%d it=%d res=%.2e omega=(%.3f %.3f %.3f) |w|=%.3f rpm=(%.0f %.0f %.0f %.0f) T=%.3f tilt=%.2f deg\n",
                q.ok, q.iterations, q.residual, q.omega_B_radps.x(), q.omega_B_radps.y(), q.omega_B_radps.z(),
                q.omega_B_radps.norm(), q.rotor_rpm[0], q.rotor_rpm[1], q.rotor_rpm[2], q.rotor_rpm[3],
                q.thrust_N, q.tilt_rad * 180 / kPi);
    return 0;
  }
  const FlightResult r = fly(c);
  std::printf("status=%s t_end=%.2f rmse_total=%.4f rmse_onset=%.4f rmse_onset5=%.4f max_err=%.3f "
              "max_sink=%.3f inverted=%.2f det_rotor=%d det_delay=%.4f mode=%d e_hat=[",
              sim::to_string(r.status), r.t_end_s, r.rmse_total_m, r.rmse_from_onset_m,
              r.rmse_from_onset5_m, r.max_err_from_onset_m, r.max_sink_m, r.longest_inverted_s,
              r.detected_rotor + 1, r.detection_time_s >= 0 ? r.detection_time_s - r.onset_s : -1.0,
              r.final_mode);
  for (int i = 0; i < r.e_hat_final.size(); ++i) std::printf("%s%.3f", i ? " " : "", r.e_hat_final[i]);
  std::printf("] e_hat2=[");
  for (int i = 0; i < r.e_hat_at_onset2.size(); ++i) std::printf("%s%.3f", i ? " " : "", r.e_hat_at_onset2[i]);
  std::printf("] rpm_late=[%.0f %.0f %.0f %.0f] spin_late=%.2f tilt_late=%.3f maxtilt_late=%.3f max_res=%.2f rms_resT=%.3f max_cand_loss=%.4f final_err=%.3f max_yaw_err=%.3f %s\n",
              r.mean_rpm_late[0], r.mean_rpm_late[1], r.mean_rpm_late[2], r.mean_rpm_late[3],
              r.mean_spin_late, r.mean_tilt_late, r.max_tilt_late_rad, r.max_residual_radps2, r.rms_residual_thrust_mps2, r.max_candidate_loss, r.final_error_m, r.max_yaw_error_from_onset_rad, r.message.c_str());
  for (const auto& e : r.events) std::printf("  event t=%.4f %s: %s\n", e.t_s, e.kind, e.detail);
  for (const auto& s : r.samples)
    std::printf("  %.2f err=(%.3f %.3f %.3f) tilt=%.3f spin=%.2f mode=%.0f e=(%.2f %.2f %.2f %.2f) rpm=(%.0f %.0f %.0f %.0f)\n",
                s.t, s.ex, s.ey, s.ez, s.tilt, s.spin, s.mode, s.e_hat[0], s.e_hat[1], s.e_hat[2],
                s.e_hat[3], s.rpm[0], s.rpm[1], s.rpm[2], s.rpm[3]);
  return 0;
}
