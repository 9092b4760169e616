// Closed-loop tests of the paper's controller, flown as users fly it: sim::Simulation through
// run_scenario, the real metrics, the paper's helix (scenarios/paper) with a loss of effectiveness
// on rotor 1 at t = 10 s. Expectations follow from the physics of the vehicle (docs/model.md):
// hover at 4408 rpm; at 50% loss rotor 1 needs 6233 of 6250 rpm, so thrust with every moment
// balanced exceeds the weight by only 0.5%; above 50.3% it cannot hold altitude.
#include <cmath>

#include <gtest/gtest.h>

#include "rotorftc/math/rotation.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::scenario {
namespace {

#ifdef ROTORFTC_SANITIZE
constexpr double kDuration = 20.0;                   // keep the sanitizer build fast
constexpr double kRmseAfterFiftyPercentFault = 1.0;  // 10 s after the fault: the drop weighs more
#else
constexpr double kDuration = 40.0;
constexpr double kRmseAfterFiftyPercentFault = 0.8;
#endif
constexpr double kFaultTime = 10.0;
constexpr double kSettleS = 5.0;  // after the onset, before the "settled" statistics
constexpr double kHoverRpm = 4408.0;
const std::string kPaper = std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/";

/// What these tests measure beyond metrics.json: rotor means before and after the fault, the
/// largest Euler error and yaw deviation once settled, the share of steps with rotor 1 at max.
class Probe final : public sim::Observer {
 public:
  explicit Probe(const control::Controller& c) : c_(c) {}
  void on_step(const sim::StepContext& ctx) override {
    if (!ctx.control_step) return;
    const bool after = ctx.t_s >= kFaultTime;
    const bool settled = ctx.t_s >= kFaultTime + kSettleS;
    for (int i = 0; i < 4; ++i)
      (after ? sum_after[i] : sum_before[i]) += ctx.state.rotor_speed_rpm[i];
    (after ? n_after : n_before) += 1;
    if (after) {
      max_rotor1_after_rpm = std::max(max_rotor1_after_rpm, ctx.state.rotor_speed_rpm[0]);
      at_max += ctx.input.rotor_cmd_rpm[0] >= 6250.0 - 0.5 ? 1 : 0;
    }
    if (settled) {
      Vec3 de = c_.attitude_cmd_rad() - math::euler_from_quat(ctx.state.q_WB);
      de[2] = math::wrap_pi(de[2]);
      max_euler_error_settled_rad = std::max(max_euler_error_settled_rad, de.cwiseAbs().maxCoeff());
      max_yaw_settled_rad =
          std::max(max_yaw_settled_rad, std::abs(math::euler_from_quat(ctx.state.q_WB)[2]));
    }
  }
  double mean_before(int i) const { return sum_before[i] / std::max(n_before, 1.0); }
  double mean_after(int i) const { return sum_after[i] / std::max(n_after, 1.0); }
  double at_max_fraction() const { return at_max / std::max(n_after, 1.0); }

  double sum_before[4] = {}, sum_after[4] = {}, n_before = 0, n_after = 0, at_max = 0;
  double max_rotor1_after_rpm = 0, max_euler_error_settled_rad = 0, max_yaw_settled_rad = 0;

 private:
  const control::Controller& c_;
};

struct Flight {
  Metrics metrics;
  Probe probe;
};

Flight fly(double loss, std::vector<std::string> sets = {}) {
  sets.push_back("duration_s=" + std::to_string(kDuration));
  sets.push_back("log.rate_hz=0");
  sets.push_back("faults.0.loss=" + std::to_string(loss));
  const Scenario s = load_scenario(kPaper + "fault50.yaml", sets);
  auto controller = make_controller(s, s.vehicle);
  Flight f{{}, Probe(*controller)};
  RunOptions ro;
  ro.controller = controller.get();
  ro.observer = &f.probe;
  f.metrics = run_scenario(s, ro).metrics;
  return f;
}

TEST(ClosedLoop, HealthyHelixTracksWithinFiveCentimetresNearHoverSpeed) {
  const Flight f = fly(0.0);
  ASSERT_EQ(f.metrics.status, "completed");
  EXPECT_LT(f.metrics.position_rmse_m, 0.05);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.probe.mean_before(i), kHoverRpm, 0.02 * kHoverRpm);
}

TEST(ClosedLoop, FortyPercentLossIsTrackedWithinTenCentimetres) {
  const Flight f = fly(0.4);
  ASSERT_EQ(f.metrics.status, "completed");
  EXPECT_LT(f.metrics.position_rmse_after_fault_m, 0.10);
  // Rotor 1 holds its share of the weight: Omega_1 = Omega_hover / sqrt(1 - f).
  EXPECT_NEAR(f.probe.mean_after(0), kHoverRpm / std::sqrt(0.6), 100.0);
  EXPECT_LT(f.probe.max_euler_error_settled_rad, 0.05);
}

TEST(ClosedLoop, FiftyPercentLossKeepsFullAttitudeControlWithRotorOneNearItsLimit) {
  const Flight f = fly(0.5);
  ASSERT_EQ(f.metrics.status, "completed");
  // Roll, pitch and yaw held after the transient.
  EXPECT_LT(f.probe.max_euler_error_settled_rad, 0.05);
  EXPECT_LT(f.probe.max_yaw_settled_rad, 0.05);
  // Rotor 1 at the speed it needs (6233 rpm), i.e. at the 6250 rpm limit.
  EXPECT_GT(f.probe.mean_after(0), 6150.0);
  EXPECT_LE(f.probe.max_rotor1_after_rpm, 6250.0 + 1e-6);
  // Position: the altitude lost while rotor 1 spins up can only be regained with the 0.5%
  // thrust margin (docs/controller.md): bounded, not the 10 cm of the lighter faults.
  EXPECT_LT(f.metrics.max_position_error_after_fault_m, 1.5);
  EXPECT_LT(f.metrics.position_rmse_after_fault_m, kRmseAfterFiftyPercentFault);
}

TEST(ClosedLoop, SixtyPercentLossSaturatesRotorOneAndLosesAltitude) {
  // With the ground at 0 m the flight ends as crashed; without ground it keeps sinking.
  const Flight f = fly(0.6, {"sim.crash_altitude_m=-.inf"});
  EXPECT_GT(f.probe.at_max_fraction(), 0.9);
  EXPECT_GT(f.metrics.max_position_error_after_fault_m, 5.0);  // it cannot hold its weight
}

TEST(ClosedLoop, PapersCommandedMomentFeedbackIsUnstableWithTheSlowRotors) {
  // Eq. 18 with U_c(k-1) is a pure integrator of the acceleration error at gain 1/dt, in a loop
  // with the 30 rad/s rotors and the 50 rad/s filter: it cannot be stable (docs/controller.md).
  const Flight f = fly(0.0, {"controller.indi.feedback=commanded_moment"});
  EXPECT_TRUE(f.metrics.status != "completed" || f.metrics.position_rmse_m > 1.0);
}

TEST(ClosedLoop, TheIndiTypeIsTheCascadeWithMracOff) {
  Scenario a = load_scenario(kPaper + "fault40.yaml", {"log.rate_hz=0", "duration_s=15"});
  Scenario b = a;
  a.controller_type = "indi";
  b.controller.mrac.enabled = false;
  const Metrics ma = run_scenario(a).metrics, mb = run_scenario(b).metrics;
  EXPECT_EQ(ma.position_rmse_m, mb.position_rmse_m);
  const Metrics mrac =
      run_scenario(load_scenario(kPaper + "fault40.yaml", {"log.rate_hz=0", "duration_s=15"}))
          .metrics;
  EXPECT_NE(mrac.position_rmse_m, ma.position_rmse_m);
}

// The paper's cascade after a complete loss of rotor 1, with no ground to hit: it cannot hold
// attitude with three rotors and yaw held, tumbles, and must not be logged as completed (the
// defect of issue 9: "the tumbling vehicle is even logged as completed").
TEST(ClosedLoop, TumblingAfterACompleteLossWithNoGroundIsLostControlNotCompleted) {
  const Scenario s = load_scenario(
      kPaper + "fault50.yaml", {"log.rate_hz=0", "faults.0.loss=1", "sim.crash_altitude_m=-.inf"});
  const RunOutput out = run_scenario(s);
  EXPECT_EQ(out.metrics.status, "lost_control") << out.metrics.status_reason;
  EXPECT_EQ(out.result.status, sim::Status::kLostControl);
  EXPECT_GT(out.result.end_time_s, 10.0);  // after the onset at 10 s
  EXPECT_LT(out.result.end_time_s, 40.0);  // and before the end of the flight
  EXPECT_FALSE(out.metrics.recovered);
}

}  // namespace
}  // namespace rotorftc::scenario
