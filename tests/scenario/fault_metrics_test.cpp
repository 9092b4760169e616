// max_altitude_loss_m and position_rmse_settled_m on a hand-made flight: a stub controller at
// 100 Hz, the reference held at 10 m (NED z = -10), positions chosen so that both metrics follow
// by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "rotorftc/scenario/metrics.hpp"

namespace rotorftc::scenario {
namespace {

class Stub final : public control::Controller {
 public:
  void reset(const control::ControllerObservation&) override {}
  RotorVector update(const control::ControllerObservation&) override {
    return RotorVector::Zero(4);
  }
  double dt_s() const override { return 0.01; }
  int n_rotors() const override { return 4; }
  Vec3 attitude_cmd_rad() const override { return Vec3::Zero(); }
  std::vector<std::string> telemetry_names() const override { return {}; }
  void write_telemetry(double*) const override {}
};

/// Flies 10 s at 100 Hz with the position `p(t)` against the reference (0, 0, -10).
template <class P>
Metrics fly(double onset_s, double settle_after_s, P p) {
  const model::Airframe airframe{model::VehicleParams{}};
  Stub c;
  control::ControllerObservation obs;
  obs.ref.p_W_m = Vec3(0, 0, -10);
  MetricsConfig cfg;
  cfg.fault_onset_s = onset_s;
  cfg.settle_after_fault_s = settle_after_s;
  MetricsAccumulator acc(c, obs, airframe, cfg);
  model::PlantState s;
  s.rotor_speed_rpm = RotorVector::Constant(4, 4408.0);
  model::PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  for (int k = 0; k < 1000; ++k) {
    const double t = k / 100.0;  // exact at whole seconds
    s.p_W_m = p(t);
    acc.on_step(sim::StepContext{k, t, s, in, true});
  }
  acc.on_end(10.0, sim::Status::kCompleted);
  return acc.metrics();
}

// Before the onset (t < 5) a 3 m sink that must not count; 5-7 s: 1.5 m below the reference;
// 7-8 and 9-10 s: 0.5 m off horizontally; 8-9 s: 1 m above (an error, but no altitude loss).
Vec3 hand_made(double t) {
  if (t >= 1.0 && t < 2.0) return Vec3(0, 0, -7.0);
  if (t < 5.0) return Vec3(0, 0, -10.0);
  if (t < 7.0) return Vec3(0, 0, -8.5);
  if (t >= 8.0 && t < 9.0) return Vec3(0, 0, -11.0);
  return Vec3(0.3, 0.4, -10.0);
}

TEST(FaultMetrics, AltitudeLossAndSettledRmseByHand) {
  const Metrics m = fly(5.0, 2.0, hand_made);
  EXPECT_NEAR(m.max_altitude_loss_m, 1.5, 1e-12);
  // From 7 s: 100 samples of 0.5^2, 100 of 1^2, 100 of 0.5^2 -> sqrt(0.5).
  EXPECT_NEAR(m.position_rmse_settled_m, std::sqrt(0.5), 1e-12);
  // The whole post-onset RMSE also includes 200 samples of 1.5^2: sqrt((450 + 150) / 500).
  EXPECT_NEAR(m.position_rmse_after_fault_m, std::sqrt(600.0 / 500.0), 1e-12);
}

TEST(FaultMetrics, SettleWindowMovesTheStart) {
  // From 8 s only: 100 samples of 1 and 100 of 0.25 -> sqrt(0.625).
  EXPECT_NEAR(fly(5.0, 3.0, hand_made).position_rmse_settled_m, std::sqrt(0.625), 1e-12);
  // Settling past the end: nothing to average.
  EXPECT_TRUE(std::isnan(fly(5.0, 6.0, hand_made).position_rmse_settled_m));
}

TEST(FaultMetrics, AboveTheReferenceIsNoLoss) {
  const Metrics m = fly(8.0, 0.0, [](double) { return Vec3(0, 0, -11.0); });
  EXPECT_EQ(m.max_altitude_loss_m, 0.0);
  EXPECT_NEAR(m.position_rmse_settled_m, 1.0, 1e-12);
}

TEST(FaultMetrics, NotApplicableWithoutAFault) {
  const Metrics m = fly(kNotApplicable, 2.0, hand_made);
  EXPECT_TRUE(std::isnan(m.max_altitude_loss_m));
  EXPECT_TRUE(std::isnan(m.position_rmse_settled_m));
  const std::string j = metrics_json(m, "x", model::Airframe{model::VehicleParams{}});
  EXPECT_NE(j.find("\"max_altitude_loss_m\": null"), std::string::npos);
  EXPECT_NE(j.find("\"position_rmse_settled_m\": null"), std::string::npos);
}

}  // namespace
}  // namespace rotorftc::scenario
