// The closed loop allocates nothing per step: sensors (with a delayed, faulty gyro and the
// rotor-speed telemetry), the estimator, the controller, the actuator (a stuck motor), the
// metrics and the CSV log, in turbulence, for each controller.
#include <gtest/gtest.h>

#include <filesystem>

#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/runner.hpp"

#include "../support/allocation_counter.hpp"

namespace rotorftc::scenario {
namespace {

/// The registry's controller, counting the allocations made inside its own update().
class Counted final : public control::Controller {
 public:
  explicit Counted(std::unique_ptr<control::Controller> c) : c_(std::move(c)) {}
  void reset(const control::ControllerObservation& o) override { c_->reset(o); }
  RotorVector update(const control::ControllerObservation& o) override {
    const long before = testing::allocations();
    RotorVector u = c_->update(o);
    if (o.t_s >= 1.0) inside += testing::allocations() - before;
    return u;
  }
  double dt_s() const override { return c_->dt_s(); }
  int n_rotors() const override { return c_->n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return c_->attitude_cmd_rad(); }
  std::vector<std::string> telemetry_names() const override { return c_->telemetry_names(); }
  void write_telemetry(double* out) const override { c_->write_telemetry(out); }
  control::FaultDiagnosis diagnosis() const override { return c_->diagnosis(); }
  bool pop_event(control::ControllerEvent* e) override { return c_->pop_event(e); }
  long inside = 0;

 private:
  std::unique_ptr<control::Controller> c_;
};

/// Allocations from step 1000 to the last step (the end of a flight may allocate: metrics.json's
/// effectiveness estimate is a vector filled once at on_end).
class Counting final : public sim::Observer {
 public:
  void on_step(const sim::StepContext& c) override {
    if (c.step == 1000) start = testing::allocations();
    end = testing::allocations();
  }
  long start = -1, end = -1;
};

TEST(FlightAllocations, NoneAfterTheFirstSecondForAnyController) {
  const auto log = std::filesystem::temp_directory_path() / "rotorftc_flight_alloc_log.csv";
  for (const std::string& type : controller_type_names()) {
    const Scenario s = default_scenario(
        {"controller.type=" + type, "duration_s=4", "wind.dryden.enabled=true",
         "model_error.gyro_delay_steps=2", "sensors.rotor_speed.rate_hz=500",
         "faults=[{rotor: 1, loss: 0.3, t_start_s: 2}, {target: gyro_stuck, axis: 1, loss: 0.5, "
         "t_start_s: 2.5, type: intermittent, period_s: 0.2}, {target: actuator, rotor: 2, "
         "loss: 0.2, t_start_s: 3}]"});
    Counting c;
    Counted controller(make_controller(s, s.vehicle));
    RunOptions o;
    o.observer = &c;
    o.controller = &controller;
    o.log_path = log.string();
    const RunOutput out = run_scenario(s, o);
    ASSERT_GE(c.start, 0) << type;
    EXPECT_EQ(c.end - c.start, 0) << type << ": heap allocations after step 1000 ("
                                  << sim::to_string(out.result.status) << ")";
    EXPECT_EQ(controller.inside, 0) << type << ": of them inside the controller's update()";
  }
  std::filesystem::remove(log);
}

// The sensor chain and the estimators of issue 20 allocate nothing while flying either: every
// sensor, both filters, the delay lines (IMU, telemetry, fix, actuator) and the EKF's replay.
TEST(FlightAllocations, NoneAfterTheFirstSecondForAnyEstimatorAndSensor) {
  const auto log = std::filesystem::temp_directory_path() / "rotorftc_flight_alloc_log2.csv";
  for (const char* est : {"ekf", "complementary"})
    for (const char* fix : {"mocap", "gps"}) {
      const Scenario s = default_scenario(
          {std::string("estimator.type=") + est, std::string("sensors.position.source=") + fix,
           "controller.type=ftc_indi", "duration_s=4", "sensors.imu.delay_s=0.004",
           "sensors.imu.position_m=[0.03, 0, 0]", "sensors.gyro.bias_walk_radps2_rthz=1e-4",
           "sensors.mag.rate_hz=50", "sensors.rotor_speed.rate_hz=500",
           "sensors.rotor_speed.delay_s=0.002", "sensors.rotor_speed.noise_rpm=5",
           "actuator.delay_s=0.004", "sensors.position.outage_start_s=2",
           "sensors.position.outage_duration_s=0.5", "trajectory.helix.centre_m=[0, 0, -10]"});
      Counting c;
      RunOptions o;
      o.observer = &c;
      o.log_path = log.string();
      const RunOutput out = run_scenario(s, o);
      ASSERT_GE(c.start, 0) << est << " " << fix;
      EXPECT_EQ(c.end - c.start, 0) << est << " " << fix << ": heap allocations after step 1000 ("
                                    << sim::to_string(out.result.status) << ")";
    }
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace rotorftc::scenario
