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
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::ftc_testing {

inline const std::string kScenarios = std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/";

class Probe final : public sim::Observer {
 public:
  Probe(const control::Trajectory& traj, double onset_s, double settle_s, double late_from_s)
      : traj_(traj), onset_s_(onset_s), settle_s_(settle_s), late_from_s_(late_from_s) {}
  void on_step(const sim::StepContext& ctx) override {
    if (!ctx.control_step) return;
    const control::TrajectoryPoint ref = traj_.evaluate(ctx.t_s);
    const Vec3& p = ctx.state.p_W_m;
    if (ctx.t_s >= onset_s_) sink_m = std::max(sink_m, p.z() - ref.p_W_m.z());  // NED: z down
    if (ctx.t_s >= onset_s_ + settle_s_) {
      sum_e2 += (p - ref.p_W_m).squaredNorm();
      ++n_settled;
    }
    final_error_m = (p - ref.p_W_m).norm();
    if (ctx.t_s >= late_from_s_) {
      const Vec3& w = ctx.state.omega_B_radps;
      if (late_rpm.empty()) late_rpm.assign(static_cast<std::size_t>(ctx.state.rotor_speed_rpm.size()), 0.0);
      for (std::size_t i = 0; i < late_rpm.size(); ++i)
        late_rpm[i] += ctx.state.rotor_speed_rpm[static_cast<Eigen::Index>(i)];
      spin_sum += w.norm();
      tilt_sum += std::acos(std::min(1.0, std::abs(w.z()) / std::max(w.norm(), 1e-9)));
      ++n_late;
    }
  }
  double settled_rmse_m() const { return std::sqrt(sum_e2 / std::max(n_settled, 1.0)); }
  double late_rpm_mean(int i) const { return late_rpm[static_cast<std::size_t>(i)] / std::max(n_late, 1.0); }
  double late_spin_radps() const { return spin_sum / std::max(n_late, 1.0); }
  double late_tilt_rad() const { return tilt_sum / std::max(n_late, 1.0); }

  double sink_m = 0.0, sum_e2 = 0.0, n_settled = 0.0, final_error_m = 0.0;
  std::vector<double> late_rpm;
  double spin_sum = 0.0, tilt_sum = 0.0, n_late = 0.0;

 private:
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
      if (kind == e.kind && std::string(e.detail).find(detail_part) != std::string::npos) return true;
    return false;
  }
};

/// Flies `file` (below scenarios/) with controller.type=ftc_indi and the overrides.
inline Flight fly(const std::string& file, std::vector<std::string> overrides,
                  double late_from_s = 1e9) {
  overrides.insert(overrides.begin(), "controller.type=ftc_indi");
  Flight f;
  f.scenario = scenario::load_scenario(kScenarios + file, overrides);
  const scenario::Scenario& s = f.scenario;
  const auto ctrl = scenario::make_controller(s, s.vehicle);
  const auto traj = scenario::make_trajectory(s);
  double onset = 1e9;
  for (const auto& e : s.faults) onset = std::min(onset, e.t_start_s);
  f.probe = std::make_unique<Probe>(*traj, onset, s.metrics.settle_after_fault_s, late_from_s);
  scenario::RunOptions o;
  o.controller = ctrl.get();
  o.observer = f.probe.get();
  f.out = scenario::run_scenario(s, o);
  if (const auto* ftc = dynamic_cast<const control::ftc::FtcIndiController*>(ctrl.get()))
    f.final_mode = ftc->status().mode;
  return f;
}

}  // namespace rotorftc::ftc_testing
