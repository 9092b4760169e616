// Per-step work allocates nothing: count heap allocations around thousands of steps with
// turbulence, faults and the CSV log all on (the closed loop with sensors, estimator, controller
// and actuator: tests/scenario/flight_alloc_test.cpp).
#include <gtest/gtest.h>

#include "../support/ring_vehicle.hpp"

#include <cmath>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <new>

#include "rotorftc/scenario/csv_log.hpp"
#include "rotorftc/sim/simulation.hpp"

#include "../support/allocation_counter.hpp"

namespace rotorftc::sim {
namespace {

// Counts allocations from step 1000 (after warm-up: first rows, lazy set-up) to the end.
class CountingObserver final : public Observer {
 public:
  explicit CountingObserver(Observer* inner) : inner_(inner) {}
  void on_step(const StepContext& ctx) override {
    if (ctx.step == 1000) start = testing::allocations();
    inner_->on_step(ctx);
  }
  void on_end(double t, Status s) override {
    end = testing::allocations();
    inner_->on_end(t, s);
  }
  long start = -1, end = -1;

 private:
  Observer* inner_;
};

// Commands around each rotor's hover speed, wobbling.
class WobbleSource final : public CommandSource {
 public:
  explicit WobbleSource(const RotorVector& hover) : hover_(hover) {}
  RotorVector command(const Observation& obs) override {
    RotorVector u = hover_;
    for (int i = 0; i < u.size(); ++i)
      u[i] += 50.0 * std::sin(3.0 * obs.t_s + i) + 1e-3 * obs.truth.omega_B_radps.norm();
    return u;
  }

 private:
  RotorVector hover_;
};

/// The layout the allocation test flies: phase 0 (rotor 1 on the nose), reaction torque on.
model::VehicleParams ring_vehicle_reacting(int n) {
  return rotorftc::testing::ring_vehicle(n, 0.25, 0.0, true);
}

class StepsAllocateNothing : public ::testing::TestWithParam<int> {};

TEST_P(StepsAllocateNothing, WithTurbulenceFaultsAndTheLogOn) {
  const model::MultirotorPlant plant{ring_vehicle_reacting(GetParam())};
  ASSERT_EQ(plant.n_rotors(), GetParam());
  SimConfig cfg;
  cfg.duration_s = 10.0;
  cfg.control_decimation = 2;
  // The wobbling open-loop commands turn the vehicle over: fly on regardless, every step counts.
  cfg.max_inverted_s = std::numeric_limits<double>::infinity();
  model::FaultSchedule faults(plant.n_rotors());
  model::FaultEvent e;
  e.loss = 0.2;
  e.t_start_s = 3.0;
  faults.add(e);
  environment::WindParams wp;
  wp.mean_W_mps = Vec3(2, 1, 0);
  wp.dryden.enabled = true;
  environment::WindModel wind(wp, 7);
  Simulation sim(plant, cfg, faults, &wind);
  const auto path = std::filesystem::temp_directory_path() / "rotorftc_alloc_test_log.csv";
  scenario::CsvLog log(path.string(), 100.0, plant);
  CountingObserver obs(&log);
  const model::PlantState start = plant.hover_state(Vec3(0, 0, -20));
  WobbleSource src(start.rotor_speed_rpm);
  const RunResult r = sim.run(start, src, &obs);
  EXPECT_EQ(r.status, Status::kCompleted) << r.message;
  EXPECT_GT(log.rows(), 900);
  ASSERT_GE(obs.start, 0);
  EXPECT_EQ(obs.end - obs.start, 0) << "heap allocations during 9000 steps";
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Rotors, StepsAllocateNothing, ::testing::Values(4, 6, 8));

// The counter itself works (a test that cannot fail is a defect).
TEST(Simulation, AllocationCounterSeesAnAllocation) {
  const long before = testing::allocations();
  auto* v = new std::vector<int>(100);
  const long after = testing::allocations();
  delete v;
  EXPECT_GE(after - before, 1);
}

}  // namespace
}  // namespace rotorftc::sim
