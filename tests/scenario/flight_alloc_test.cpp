// The closed loop allocates nothing per step: sensors (with a delayed, faulty gyro and the
// rotor-speed telemetry), the estimator, the controller, the actuator (a stuck motor), the
// metrics and the CSV log, in turbulence, for each controller.
#include <gtest/gtest.h>

#include <filesystem>

#include "rotorftc/scenario/runner.hpp"

#include "../support/allocation_counter.hpp"

namespace rotorftc::scenario {
namespace {

class Counting final : public sim::Observer {
 public:
  void on_step(const sim::StepContext& c) override {
    if (c.step == 1000) start = testing::allocations();
  }
  void on_end(double, sim::Status) override { end = testing::allocations(); }
  long start = -1, end = -1;
};

TEST(FlightAllocations, NoneAfterTheFirstSecondForAnyController) {
  const auto log = std::filesystem::temp_directory_path() / "rotorftc_flight_alloc_log.csv";
  for (const std::string& type : controller_type_names()) {
    const Scenario s = default_scenario(
        {"controller.type=" + type, "duration_s=4", "wind.dryden.enabled=true",
         "model_error.gyro_delay_steps=2", "sensors.measured_rotor_speed=true",
         "faults=[{rotor: 1, loss: 0.3, t_start_s: 2}, {target: gyro_stuck, axis: 1, loss: 0.5, "
         "t_start_s: 2.5, type: intermittent, period_s: 0.2}, {target: actuator, rotor: 2, "
         "loss: 0.2, t_start_s: 3}]"});
    Counting c;
    RunOptions o;
    o.observer = &c;
    o.log_path = log.string();
    const RunOutput out = run_scenario(s, o);
    ASSERT_GE(c.start, 0) << type;
    EXPECT_EQ(c.end - c.start, 0) << type << ": heap allocations after step 1000 ("
                                  << sim::to_string(out.result.status) << ")";
  }
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace rotorftc::scenario
