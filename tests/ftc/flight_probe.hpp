#pragma once
// What the ftc_indi flight tests measure beside metrics.json, on the real path: a scenario file
// with --set-style overrides (load_scenario), the controller the registry builds for
// controller.type: ftc_indi, flown by run_scenario with a sim::Observer of its own. The probe
// recomputes the altitude loss and the settled RMSE from the plant state and the scenario's own
// trajectory (an independent check of the new metrics), and averages the late rotor speeds and
// body rates (the spinning hover).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "rotorftc/control/ftc/ftc_indi_controller.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::ftc_testing {

inline const std::string kScenarios = std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/";

class Probe final : public sim::Observer {
 public:
  Probe(const model::VehicleParams& vehicle, const control::Trajectory& traj, double onset_s,
        double settle_s, double late_from_s)
      : vehicle_(vehicle),
        traj_(traj),
        onset_s_(onset_s),
        settle_s_(settle_s),
        late_from_s_(late_from_s) {}
  void on_step(const sim::StepContext& ctx) override {
    if (!ctx.control_step) return;
    const control::TrajectoryPoint ref = traj_.evaluate(ctx.t_s);
    const Vec3& p = ctx.state.p_W_m;
    if (ctx.t_s >= onset_s_) sink_m = std::max(sink_m, p.z() - ref.p_W_m.z());  // NED: z down
    if (ctx.t_s >= onset_s_ + settle_s_) {
      sum_e2 += (p - ref.p_W_m).squaredNorm();
      ++n_settled;
      const double yaw = math::euler_from_quat(ctx.state.q_WB).z();
      max_yaw_error_settled_rad =
          std::max(max_yaw_error_settled_rad, std::abs(math::wrap_pi(ref.yaw_rad - yaw)));
    }
    final_error_m = (p - ref.p_W_m).norm();
    if (ctx.t_s >= late_from_s_) {
      const Vec3& w = ctx.state.omega_B_radps;
      if (late_rpm.empty())
        late_rpm.assign(static_cast<std::size_t>(ctx.state.rotor_speed_rpm.size()), 0.0);
      for (std::size_t i = 0; i < late_rpm.size(); ++i)
        late_rpm[i] += ctx.state.rotor_speed_rpm[static_cast<Eigen::Index>(i)];
      spin_sum += w.norm();
      // Yaw moment of the rotors with their true effectiveness, yaw drag k r|r| (the vehicle
      // model's), and the vertical part of the thrust: what a steady spinning hover balances.
      const RotorVector& e = ctx.input.effectiveness;
      const auto& v = vehicle_;
      double mz = 0.0, thrust = 0.0;
      for (int i = 0; i < v.n_rotors(); ++i) {
        const double w2 = ctx.state.rotor_speed_rpm[i] * ctx.state.rotor_speed_rpm[i] *
                          (e.size() == 0 ? 1.0 : e[i]);
        mz += (v.rotors[static_cast<std::size_t>(i)].spin == model::Spin::kCcw ? 1.0 : -1.0) *
              v.torque_coeff(i) * w2;
        thrust += v.thrust_coeff(i) * w2;
      }
      yaw_rotor_sum += mz;
      yaw_drag_sum += v.drag_rotational_Nms2.z() * w.z() * std::abs(w.z());
      const Quat& q = ctx.state.q_WB;
      const double c22 = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());  // cos(tilt of z_B)
      vertical_thrust_sum += thrust * c22;
      tilt_sum += std::acos(std::min(1.0, std::abs(w.z()) / std::max(w.norm(), 1e-9)));
      ++n_late;
    }
  }
  double settled_rmse_m() const { return std::sqrt(sum_e2 / std::max(n_settled, 1.0)); }
  double late_rpm_mean(int i) const {
    return late_rpm[static_cast<std::size_t>(i)] / std::max(n_late, 1.0);
  }
  double late_spin_radps() const { return spin_sum / std::max(n_late, 1.0); }
  double late_tilt_rad() const { return tilt_sum / std::max(n_late, 1.0); }
  double late_mean(double sum) const { return sum / std::max(n_late, 1.0); }

  double sink_m = 0.0, sum_e2 = 0.0, n_settled = 0.0, final_error_m = 0.0;
  double max_yaw_error_settled_rad = 0.0;  // heading error from onset + settle to the end
  std::vector<double> late_rpm;
  double spin_sum = 0.0, tilt_sum = 0.0, n_late = 0.0;
  double yaw_rotor_sum = 0.0, yaw_drag_sum = 0.0, vertical_thrust_sum = 0.0;

 private:
  model::VehicleParams vehicle_;
  const control::Trajectory& traj_;
  double onset_s_, settle_s_, late_from_s_;
};

struct Flight {
  scenario::Scenario scenario;
  scenario::RunOutput out;
  control::ftc::FtcMode final_mode = control::ftc::FtcMode::kNominal;
  std::unique_ptr<Probe> probe;
  bool completed() const { return out.metrics.status == "completed"; }
  bool has_event(const std::string& kind, const std::string& detail_part) const {
    for (const auto& e : out.events)
      if (kind == e.kind && std::string(e.detail).find(detail_part) != std::string::npos)
        return true;
    return false;
  }
  int count_events(const std::string& kind) const {
    int n = 0;
    for (const auto& e : out.events) n += kind == e.kind ? 1 : 0;
    return n;
  }
};

/// Flies `file` (below scenarios/) with controller.type=ftc_indi and the overrides.
inline Flight fly(const std::string& file, const std::vector<std::string>& overrides,
                  double late_from_s = 1e9) {
  std::vector<std::string> all;
  all.push_back("controller.type=ftc_indi");
  all.push_back("log.rate_hz=0");
  for (const std::string& o : overrides) all.push_back(o);
  Flight f;
  f.scenario = scenario::load_scenario(kScenarios + file, all);
  const scenario::Scenario& s = f.scenario;
  const auto ctrl = scenario::make_controller(s, s.vehicle);
  const auto traj = scenario::make_trajectory(s);
  double onset = 1e9;
  for (const auto& e : s.faults) onset = std::min(onset, e.t_start_s);
  f.probe = std::make_unique<Probe>(scenario::true_vehicle(s), *traj, onset,
                                    s.metrics.settle_after_fault_s, late_from_s);
  scenario::RunOptions o;
  o.controller = ctrl.get();
  o.observer = f.probe.get();
  f.out = scenario::run_scenario(s, o);
  if (const auto* ftc = dynamic_cast<const control::ftc::FtcIndiController*>(ctrl.get()))
    f.final_mode = ftc->status().mode;
  return f;
}

}  // namespace rotorftc::ftc_testing
