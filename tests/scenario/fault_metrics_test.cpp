// max_altitude_loss_m and position_rmse_settled_m on a hand-made flight: a stub controller at
// 100 Hz, the reference held at 10 m (NED z = -10), positions chosen so that both metrics follow
// by hand. The isolation metrics (false_alarm, isolated_rotors, false_isolations,
// isolation_correct) from a stub diagnosis against the faulty rotors, each case by hand.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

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
  control::FaultDiagnosis diagnosis() const override { return diag; }
  control::FaultDiagnosis diag;
};

/// A diagnosis that isolated `rotors` (0-based), the first at `t_s`.
control::FaultDiagnosis isolating(std::vector<int> rotors, double t_s) {
  control::FaultDiagnosis d;
  d.isolates = true;
  d.n_isolated = static_cast<int>(rotors.size());
  for (std::size_t k = 0; k < rotors.size(); ++k) d.isolated[k] = rotors[k];
  d.detection_time_s = rotors.empty() ? -1.0 : t_s;
  if (!rotors.empty()) d.detected_rotor = rotors[0];
  return d;
}

/// Flies `steps` at 100 Hz with the position `p(t)` against the reference (0, 0, -10), the
/// controller reporting the diagnosis `d` at the end.
template <class P>
Metrics accumulate(const MetricsConfig& cfg, const control::FaultDiagnosis& d, int steps, P p) {
  const model::Airframe airframe{model::VehicleParams{}};
  Stub c;
  c.diag = d;
  control::ControllerObservation obs;
  obs.ref.p_W_m = Vec3(0, 0, -10);
  MetricsAccumulator acc(c, obs, airframe, cfg);
  model::PlantState s;
  s.rotor_speed_rpm = RotorVector::Constant(4, 4408.0);
  model::PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  for (int k = 0; k < steps; ++k) {
    const double t = k / 100.0;  // exact at whole seconds
    s.p_W_m = p(t);
    acc.on_step(sim::StepContext{k, t, s, in, true});
  }
  acc.on_end(steps / 100.0, sim::Status::kCompleted);
  return acc.metrics();
}

/// Flies 10 s with the position `p(t)` (a controller without isolation).
template <class P>
Metrics fly(double onset_s, double settle_after_s, P p) {
  MetricsConfig cfg;
  cfg.fault_onset_s = onset_s;
  cfg.settle_after_fault_s = settle_after_s;
  return accumulate(cfg, control::FaultDiagnosis{}, 1000, p);
}

/// The metrics of a 0.1 s hover whose controller reports `d`, with rotor faults `faulted` (bit
/// i: rotor i) from `onset_s` (NaN: none).
Metrics isolation(const control::FaultDiagnosis& d, std::uint32_t faulted, double onset_s) {
  MetricsConfig cfg;
  cfg.fault_onset_s = onset_s;
  cfg.rotor_fault_onset_s = onset_s;
  cfg.faulted_rotors = faulted;
  return accumulate(cfg, d, 10, [](double) { return Vec3(0, 0, -10); });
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

TEST(IsolationMetrics, TheRightRotorAfterTheOnsetIsCorrect) {
  const Metrics m = isolation(isolating({0}, 10.1), 1u << 0, 10.0);
  EXPECT_FALSE(m.false_alarm);
  EXPECT_EQ(m.isolated_rotors, std::vector<int>{0});
  EXPECT_EQ(m.false_isolations, 0);
  EXPECT_EQ(m.isolation_correct, 1.0);
  const std::string j = metrics_json(m, "x", model::Airframe{model::VehicleParams{}});
  EXPECT_NE(j.find("\"isolated_rotors\": [\n    1\n  ]"), std::string::npos) << j;
  // runs.csv: the list is one cell of 1-based numbers.
  const auto cols = metric_columns(4);
  const auto cells = metric_cells(m, 4);
  const auto at = std::find(cols.begin(), cols.end(), "isolated_rotors") - cols.begin();
  ASSERT_LT(static_cast<std::size_t>(at), cols.size());
  EXPECT_EQ(cells[static_cast<std::size_t>(at)], "1");
}

TEST(IsolationMetrics, ASecondHealthyRotorIsAFalseIsolationNotAFalseAlarm) {
  // Rotor 1 is lost; the controller isolates it, then rotor 2 (its opposite) as well.
  const Metrics m = isolation(isolating({0, 1}, 10.1), 1u << 0, 10.0);
  EXPECT_FALSE(m.false_alarm);
  EXPECT_EQ(m.false_isolations, 1);
  EXPECT_EQ(m.isolation_correct, 0.0);
  const auto cols = metric_columns(4);
  const auto cells = metric_cells(m, 4);
  const auto at = std::find(cols.begin(), cols.end(), "isolated_rotors") - cols.begin();
  EXPECT_EQ(cells[static_cast<std::size_t>(at)], "1 2");
}

TEST(IsolationMetrics, AnIsolationBeforeTheOnsetOrWithoutAFaultIsAFalseAlarm) {
  // Before the onset, even of the rotor that later fails.
  const Metrics early = isolation(isolating({0}, 9.9), 1u << 0, 10.0);
  EXPECT_TRUE(early.false_alarm);
  EXPECT_EQ(early.false_isolations, 0);
  // A healthy flight: any isolation is a false alarm and a false isolation.
  const Metrics healthy = isolation(isolating({2}, 3.0), 0u, kNotApplicable);
  EXPECT_TRUE(healthy.false_alarm);
  EXPECT_EQ(healthy.false_isolations, 1);
  EXPECT_EQ(healthy.isolation_correct, 0.0);
  // A healthy flight with nothing isolated is correct.
  const Metrics quiet = isolation(isolating({}, 0.0), 0u, kNotApplicable);
  EXPECT_FALSE(quiet.false_alarm);
  EXPECT_EQ(quiet.isolation_correct, 1.0);
  EXPECT_TRUE(quiet.isolated_rotors.empty());
}

TEST(IsolationMetrics, AMissedFaultIsNotCorrectAndAControllerWithoutIsolationIsNull) {
  const Metrics missed = isolation(isolating({}, 0.0), 1u << 3, 10.0);
  EXPECT_FALSE(missed.false_alarm);
  EXPECT_EQ(missed.false_isolations, 0);
  EXPECT_EQ(missed.isolation_correct, 0.0);
  const Metrics none = isolation(control::FaultDiagnosis{}, 1u << 3, 10.0);
  EXPECT_FALSE(none.false_alarm);
  EXPECT_TRUE(std::isnan(none.isolation_correct));
  const std::string j = metrics_json(none, "x", model::Airframe{model::VehicleParams{}});
  EXPECT_NE(j.find("\"isolation_correct\": null"), std::string::npos);
  EXPECT_NE(j.find("\"isolated_rotors\": []"), std::string::npos);
}

}  // namespace
}  // namespace rotorftc::scenario
