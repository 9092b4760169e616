#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::sim {
namespace {

class ConstantSource final : public CommandSource {
 public:
  explicit ConstantSource(const Vec4& c) : c_(c) {}
  RotorVector command(const Observation& obs) override {
    times.push_back(obs.t_s);
    return c_;
  }
  std::vector<double> times;

 private:
  RotorVector c_;
};

class Recorder final : public Observer {
 public:
  void on_step(const StepContext& ctx) override {
    t.push_back(ctx.t_s);
    eff1.push_back(ctx.input.effectiveness[0]);
  }
  void on_end(double, Status s) override { end = s; }
  std::vector<double> t, eff1;
  Status end = Status::kRunning;
};

TEST(Simulation, HoverStaysPutAndCompletes) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 5.0;
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  const model::PlantState s0 = plant.hover_state(Vec3(0, 0, -2));
  ConstantSource src(s0.rotor_speed_rpm);
  const RunResult r = sim.run(s0, src, nullptr);
  EXPECT_EQ(r.status, Status::kCompleted);
  EXPECT_EQ(r.steps, 5000);
  EXPECT_LT((r.final_state.p_W_m - s0.p_W_m).norm(), 1e-9);
}

TEST(Simulation, CommandSourceRunsEveryDecimationSteps) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 0.1;
  cfg.control_decimation = 4;
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  const model::PlantState s0 = plant.hover_state(Vec3::Zero());
  ConstantSource src(s0.rotor_speed_rpm);
  sim.run(s0, src, nullptr);
  ASSERT_EQ(src.times.size(), 25u);
  EXPECT_NEAR(src.times[1] - src.times[0], 4e-3, 1e-12);
}

TEST(Simulation, FaultOnsetIsSeenAtItsTime) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 0.02;
  model::FaultSchedule faults(4);
  model::FaultEvent e;
  e.loss = 0.3;
  e.t_start_s = 0.01;
  faults.add(e);
  Simulation sim(plant, cfg, faults, nullptr);
  const model::PlantState s0 = plant.hover_state(Vec3::Zero());
  ConstantSource src(s0.rotor_speed_rpm);
  Recorder rec;
  sim.run(s0, src, &rec);
  ASSERT_EQ(rec.t.size(), 21u);  // steps 0..19 plus the final state
  EXPECT_DOUBLE_EQ(rec.eff1[9], 1.0);
  EXPECT_DOUBLE_EQ(rec.eff1[10], 0.7);
  EXPECT_EQ(rec.end, Status::kCompleted);
}

TEST(Simulation, StopsAsCrashedBelowTheAltitudeFloor) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 10.0;
  cfg.crash_altitude_m = 0.0;
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  model::PlantState s0;
  s0.p_W_m = Vec3(0, 0, -1.0);  // 1 m up, rotors off: falls
  ConstantSource src(RotorVector::Zero(4));
  Recorder rec;
  const RunResult r = sim.run(s0, src, &rec);
  EXPECT_EQ(r.status, Status::kCrashed);
  EXPECT_EQ(rec.end, Status::kCrashed);
  // Free fall from 1 m with little drag takes about sqrt(2 h / g) = 0.45 s.
  EXPECT_NEAR(r.end_time_s, std::sqrt(2.0 / 9.81), 0.02);
}

TEST(Simulation, StopsAsDivergedWhenRatesExceedTheGuard) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 100.0;
  cfg.max_rate_radps = 20.0;  // rotational drag alone would stop the spin-up near 44 rad/s
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  ConstantSource src(rotorftc::testing::rv({6250, 0, 0, 0}));  // one rotor flat out: rolls up fast
  const RunResult r = sim.run(plant.hover_state(Vec3::Zero()), src, nullptr);
  EXPECT_EQ(r.status, Status::kDiverged);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LT(r.end_time_s, 100.0);
}

TEST(SimConfig, ValidateRejectsAZeroStep) {
  SimConfig cfg;
  cfg.dt_s = 0.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
}

// The one place a rotor command is saturated: commands beyond the limits reach the plant (and
// the log, through the step context) clamped to each rotor's [min, max].
class RecordingObserver final : public Observer {
 public:
  void on_step(const StepContext& ctx) override { last = ctx.input.rotor_cmd_rpm; }
  RotorVector last;
};

class BeyondLimits final : public CommandSource {
 public:
  RotorVector command(const Observation&) override {
    return rotorftc::testing::rv({9000, -50, 3000, 6250});
  }
};

TEST(Simulation, SaturatesRotorCommandsToTheLimitsOnce) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 0.01;
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  BeyondLimits src;
  RecordingObserver rec;
  sim.run(plant.hover_state(Vec3(0, 0, -50)), src, &rec);
  ASSERT_EQ(rec.last.size(), 4);
  EXPECT_EQ(rec.last[0], 6250.0);
  EXPECT_EQ(rec.last[1], 0.0);
  EXPECT_EQ(rec.last[2], 3000.0);
  EXPECT_EQ(rec.last[3], 6250.0);
}

// Upside down at hover speeds, no ground: the thrust pushes the vehicle down and nothing turns
// it over, so it is inverted from the first step and the run stops as lost_control once
// max_inverted_s has passed (never "completed", whatever the altitude).
TEST(Simulation, UpsideDownWithNoGroundIsLostControlAfterMaxInvertedTime) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  cfg.duration_s = 10.0;
  cfg.max_inverted_s = 1.5;
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  model::PlantState s0 = plant.hover_state(Vec3(0, 0, -100));
  s0.q_WB = Quat(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
  ConstantSource src(s0.rotor_speed_rpm);
  const RunResult r = sim.run(s0, src, nullptr);
  EXPECT_EQ(r.status, Status::kLostControl);
  EXPECT_STREQ(to_string(r.status), "lost_control");
  EXPECT_NEAR(r.end_time_s, 1.5, 2e-3);
  EXPECT_NE(r.message.find("max_inverted_s"), std::string::npos) << r.message;
}

// Tumbling at a constant roll rate with no moment (hover speeds on a symmetric "+" airframe):
// the body z axis turns at p, so the vehicle is upside down half of each turn and the total
// time inverted reaches max_inverted_s at about 2 max_inverted_s (within a turn).
TEST(Simulation, TumblingIsLostControlWhenTotalInvertedTimeExceedsTheLimit) {
  model::VehicleParams v;
  v.drag_rotational_Nms2 = Vec3::Zero();  // no moment at all: the roll rate stays constant
  const model::MultirotorPlant plant{v};
  SimConfig cfg;
  cfg.duration_s = 30.0;
  cfg.max_inverted_s = 1.9;
  model::FaultSchedule none(4);
  Simulation sim(plant, cfg, none, nullptr);
  model::PlantState s0 = plant.hover_state(Vec3(0, 0, -1000));
  const double p = 2.0 * kPi;  // one turn per second: upside down from 0.25 s to 0.75 s of each
  s0.omega_B_radps = Vec3(p, 0.0, 0.0);
  ConstantSource src(s0.rotor_speed_rpm);
  const RunResult r = sim.run(s0, src, nullptr);
  EXPECT_EQ(r.status, Status::kLostControl);
  // 1.9 s upside down in total: three half turns (1.5 s) and 0.4 s of the fourth, which starts
  // at 3.25 s.
  EXPECT_NEAR(r.end_time_s, 3.65, 2e-3);
  EXPECT_NEAR(r.final_state.omega_B_radps.x(), p, 1e-9);
}

// Briefly inverted and ending so: shorter than the limit, but a flight that ends upside down is
// not completed. Turned over and back before the end, it completes.
TEST(Simulation, EndingUpsideDownIsLostControlButATurnOverAndBackCompletes) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  model::FaultSchedule none(4);
  model::PlantState s0 = plant.hover_state(Vec3(0, 0, -100));
  s0.q_WB = Quat(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
  ConstantSource src(s0.rotor_speed_rpm);
  SimConfig cfg;
  cfg.duration_s = 0.5;
  Simulation sim(plant, cfg, none, nullptr);
  const RunResult r = sim.run(s0, src, nullptr);
  EXPECT_EQ(r.status, Status::kLostControl);
  EXPECT_NE(r.message.find("end of the flight"), std::string::npos) << r.message;

  // Level, one full roll turn in 1 s (inverted for 0.5 s in all), then level for the rest.
  model::PlantState s1 = plant.hover_state(Vec3(0, 0, -100));
  s1.omega_B_radps = Vec3(2.0 * kPi, 0.0, 0.0);
  cfg.duration_s = 0.9;  // ends before the turn is complete: about 0.15 s from level, right side up
  Simulation sim1(plant, cfg, none, nullptr);
  const RunResult r1 = sim1.run(s1, src, nullptr);
  EXPECT_EQ(r1.status, Status::kCompleted) << r1.message;
}

TEST(Simulation, MaxInvertedTimeMustBePositive) {
  SimConfig cfg;
  cfg.max_inverted_s = 0.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg.max_inverted_s = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(cfg.validate());
}

}  // namespace
}  // namespace rotorftc::sim
