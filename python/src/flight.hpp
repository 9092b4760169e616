#pragma once
// One flight of a scenario flown step by step: the plant, faults, wind and IMU that
// scenario::run_scenario builds, around a sim::Stepper. The Python module's Simulation is one
// Flight; BatchSimulation is n of them, so a batch equals n single simulations bit for bit.
#include <cstdint>
#include <memory>
#include <optional>

#include "rotorftc/environment/wind.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sim/stepper.hpp"

namespace rotorftc::python {

inline sim::SimConfig sim_config(const scenario::Scenario& s) {
  sim::SimConfig cfg;
  cfg.dt_s = s.dt_s;
  cfg.duration_s = s.duration_s;
  cfg.integrator = s.integrator;
  cfg.control_decimation = s.control_decimation();
  cfg.crash_altitude_m = s.crash_altitude_m;
  return cfg;
}

/// What a flight shares with every other flight of the same scenario (read-only while flying).
struct FlightShared {
  explicit FlightShared(const scenario::Scenario& sc)
      : s(sc), plant(scenario::true_vehicle(sc)), cfg(sim_config(sc)) {
    const auto traj = scenario::make_trajectory(s);
    const control::TrajectoryPoint start = traj->evaluate(0.0);
    initial = plant.hover_state(start.p_W_m + s.initial_offset_m, start.yaw_rad);
  }
  scenario::Scenario s;
  model::MultirotorPlant plant;
  sim::SimConfig cfg;
  model::PlantState initial;
};

/// A single fault replacing the scenario's (BatchSimulation's per-flight draws).
struct FaultOverride {
  int rotor = 0;  // 0-based
  double loss = 0.0;
  double t_start_s = 0.0;
};

class Flight {
 public:
  explicit Flight(const FlightShared& shared)
      : sh_(shared),
        faults_(shared.plant.n_rotors()),
        wind_(shared.s.wind, 0),
        imu_(shared.s.imu, 0),
        stepper_(shared.plant, shared.cfg, faults_, &wind_, &imu_) {}

  /// The scenario's seeds as in run_scenario (same numbers as `rotorftc run` with seed=seed);
  /// `fault` replaces the scenario's faults when given.
  void reset(std::uint64_t seed, const std::optional<FaultOverride>& fault = std::nullopt) {
    faults_.clear();
    if (fault) {
      model::FaultEvent e;
      e.rotor = fault->rotor;
      e.loss = fault->loss;
      e.t_start_s = fault->t_start_s;
      faults_.add(e);
    } else {
      for (const auto& f : sh_.s.faults) faults_.add(f);
    }
    using math::Stream;
    wind_.reset(math::derive_seed(seed, static_cast<std::uint64_t>(Stream::kTurbulence)));
    imu_.reset(seed);
    stepper_.reset(sh_.initial);
  }
  sim::Status step(const RotorVector& cmd) { return stepper_.step(cmd); }
  const sim::Stepper& stepper() const { return stepper_; }
  const FlightShared& shared() const { return sh_; }

 private:
  const FlightShared& sh_;
  model::FaultSchedule faults_;
  environment::WindModel wind_;
  sensors::Imu imu_;
  sim::Stepper stepper_;
};

}  // namespace rotorftc::python
