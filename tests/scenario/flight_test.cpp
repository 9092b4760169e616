// The flight builder and its stages: every way of flying a scenario is the same flight, the
// controller sees only the estimator and the sensors, and the scenario's keys reach a flight
// the caller commands (the Python module's path) as they reach `rotorftc run`.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "rotorftc/math/rotation.hpp"
#include "rotorftc/scenario/flight.hpp"

namespace rotorftc::scenario {
namespace {

const std::string kPaper = std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/fault50.yaml";

// The caller's loop (what Python's Simulation does), fed the registry's controller with the
// observation the flight gives, flies the numbers of run_scenario bit for bit: one builder.
TEST(Flight, CallerFlyingTheScenarioControllerIsRunScenarioBitForBit) {
  for (const char* type : {"indi_mrac", "ftc_indi", "pid"}) {
    const Scenario s = load_scenario(
        kPaper, {std::string("controller.type=") + type, "duration_s=12", "log.rate_hz=0",
                 "wind.dryden.enabled=true", "model_error.gyro_delay_steps=2",
                 "sensors.rotor_speed.rate_hz=500"});
    const RunOutput ref = run_scenario(s);

    const FlightBuilder b(s);
    Flight f(b, Pilot::kCaller);
    std::unique_ptr<control::Controller> c = b.make_controller();
    f.reset(s.seed);
    // The controller's reset as the flight does it (its initial estimate, initial speeds).
    control::ControllerObservation o0;
    o0.p_W_m = f.estimate().p_W_m;
    o0.v_W_mps = f.estimate().v_W_mps;
    o0.q_WB = f.estimate().q_WB;
    o0.euler_rad = f.estimate().euler_rad;
    o0.gyro_B_radps = b.initial_state().omega_B_radps;
    o0.rotor_speed_rpm = b.initial_state().rotor_speed_rpm;
    o0.has_rotor_speed = true;
    o0.ref = b.trajectory().evaluate(0.0);
    c->reset(o0);
    while (!f.done()) f.step(c->update(f.observation()));
    const sim::RunResult r = f.stepper().result();
    EXPECT_EQ(r.status, ref.result.status) << type;
    EXPECT_EQ(r.steps, ref.result.steps) << type;
    EXPECT_EQ(r.final_state.p_W_m, ref.result.final_state.p_W_m) << type;
    EXPECT_EQ(r.final_state.q_WB.coeffs(), ref.result.final_state.q_WB.coeffs()) << type;
    EXPECT_EQ(r.final_state.rotor_speed_rpm, ref.result.final_state.rotor_speed_rpm) << type;
  }
}

/// Records what the controller is given and the truth at the same control steps.
class Spy final : public control::Controller {
 public:
  void reset(const control::ControllerObservation& o) override { at_reset = o; }
  RotorVector update(const control::ControllerObservation& o) override {
    seen.push_back(o);
    return hover;
  }
  double dt_s() const override { return 0.002; }
  int n_rotors() const override { return 4; }
  Vec3 attitude_cmd_rad() const override { return Vec3::Zero(); }
  std::vector<std::string> telemetry_names() const override { return {}; }
  void write_telemetry(double*) const override {}
  RotorVector hover = RotorVector::Constant(4, 4408.0);
  control::ControllerObservation at_reset;
  std::vector<control::ControllerObservation> seen;
};

class Truths final : public sim::Observer {
 public:
  void on_step(const sim::StepContext& c) override {
    if (c.control_step) states.push_back(c.state);
    if (c.control_step) inputs.push_back(c.input.rotor_cmd_rpm);
  }
  std::vector<model::PlantState> states;
  std::vector<RotorVector> inputs;
};

struct Spied {
  Spy spy;
  Truths truth;
  RunOutput out;
};

void fly_spied(Spied* r, const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"trajectory.type=hover",
                                  "duration_s=0.2",
                                  "log.rate_hz=0",
                                  "sensors.gyro.noise_density_radps_rthz=0",
                                  "sensors.accel.noise_density_mps2_rthz=0",
                                  "initial.rate_radps=[0.3, -0.2, 0.1]"};
  all.insert(all.end(), sets.begin(), sets.end());
  const Scenario s = default_scenario(all);
  RunOptions o;
  o.controller = &r->spy;
  o.observer = &r->truth;
  r->out = run_scenario(s, o);
  ASSERT_EQ(r->spy.seen.size(), r->truth.states.size());
}

TEST(Flight, ControllerSeesTheGyroStageWithItsDelayNotTheTrueRates) {
  for (int k : {0, 3}) {
    Spied r;
    fly_spied(&r, {"model_error.gyro_delay_steps=" + std::to_string(k)});
    const auto& seen = r.spy.seen;
    for (std::size_t n = 0; n < seen.size(); ++n) {
      const Vec3 expected = n >= static_cast<std::size_t>(k) ? r.truth.states[n - k].omega_B_radps
                                                             : Vec3(0.3, -0.2, 0.1);
      EXPECT_EQ(seen[n].gyro_B_radps, expected) << "delay " << k << " step " << n;
      // The truth estimator: position and attitude of this very step.
      EXPECT_EQ(seen[n].p_W_m, r.truth.states[n].p_W_m);
      EXPECT_EQ(seen[n].euler_rad, math::euler_from_quat(r.truth.states[n].q_WB));
    }
  }
}

TEST(Flight, ControllerStartsFromTheInitialStateAndSeesNoTelemetryUnlessFitted) {
  Spied r;
  fly_spied(&r, {"initial.euler_rad=[0.2, -0.1, 0.3]"});
  EXPECT_EQ(r.spy.at_reset.gyro_B_radps, Vec3(0.3, -0.2, 0.1));
  EXPECT_NEAR(r.spy.at_reset.euler_rad[0], 0.2, 1e-12);
  EXPECT_NEAR(r.spy.at_reset.euler_rad[2], 0.3, 1e-12);
  for (const auto& o : r.spy.seen) EXPECT_FALSE(o.has_rotor_speed);
  Spied m;
  fly_spied(&m, {"sensors.rotor_speed.rate_hz=500"});
  for (std::size_t n = 0; n < m.spy.seen.size(); ++n) {
    ASSERT_TRUE(m.spy.seen[n].has_rotor_speed);
    EXPECT_EQ(m.spy.seen[n].rotor_speed_rpm, m.truth.states[n].rotor_speed_rpm);
  }
}

TEST(Flight, GyroBiasFaultReachesTheControllerFromItsOnset) {
  Spied r;
  fly_spied(&r,
            {"faults=[{target: gyro_bias, axis: 3, bias_radps: 0.5, loss: 1, t_start_s: 0.1}]"});
  for (std::size_t n = 0; n < r.spy.seen.size(); ++n) {
    Vec3 expected = r.truth.states[n].omega_B_radps;
    if (r.spy.seen[n].t_s >= 0.1) expected[2] += 0.5;
    EXPECT_EQ(r.spy.seen[n].gyro_B_radps, expected) << n;
  }
  // The plant's rotors are healthy: a gyro fault is no rotor's.
  EXPECT_EQ(r.out.result.status, sim::Status::kCompleted);
}

TEST(Flight, StuckActuatorHoldsTheMotorCommandTheControllerGaveAtTheOnset) {
  // A controller whose command rises: rotor 2's motor must stay at the onset's command.
  class Ramp final : public control::Controller {
   public:
    void reset(const control::ControllerObservation&) override {}
    RotorVector update(const control::ControllerObservation& o) override {
      return RotorVector::Constant(4, 4000.0 + 1000.0 * o.t_s);
    }
    double dt_s() const override { return 0.002; }
    int n_rotors() const override { return 4; }
    Vec3 attitude_cmd_rad() const override { return Vec3::Zero(); }
    std::vector<std::string> telemetry_names() const override { return {}; }
    void write_telemetry(double*) const override {}
  } ramp;
  Truths truth;
  RunOptions o;
  o.controller = &ramp;
  o.observer = &truth;
  const Scenario s =
      default_scenario({"trajectory.type=hover", "duration_s=0.2", "log.rate_hz=0",
                        "faults=[{target: actuator, rotor: 2, loss: 1, t_start_s: 0.1}]"});
  run_scenario(s, o);
  const double at_onset = truth.inputs[50][1];  // control step 50: t = 0.1 s
  EXPECT_DOUBLE_EQ(at_onset, 4000.0 + 1000.0 * 0.1);
  for (std::size_t n = 50; n < truth.inputs.size(); ++n) {
    EXPECT_EQ(truth.inputs[n][1], at_onset) << n;
    EXPECT_DOUBLE_EQ(truth.inputs[n][0], 4000.0 + 1000.0 * static_cast<double>(n) * 0.002) << n;
  }
}

// The keys of a scenario reach a flight the caller commands (the Python module's Simulation).
TEST(Flight, CallerFlightHonoursMaxInvertedTimeAndTheInitialAttitudeAndRates) {
  const Scenario s =
      default_scenario({"trajectory.type=hover", "duration_s=5", "sim.max_inverted_s=0.05",
                        "sim.crash_altitude_m=-inf", "initial.euler_rad=[3.141592653589793, 0, 0]",
                        "initial.rate_radps=[0, 0, 0.4]"});
  const FlightBuilder b(s);
  Flight f(b, Pilot::kCaller);
  f.reset(s.seed);
  EXPECT_NEAR(math::euler_from_quat(f.stepper().state().q_WB)[0], kPi, 1e-9);
  EXPECT_EQ(f.stepper().state().omega_B_radps, Vec3(0, 0, 0.4));
  const RotorVector hover = b.initial_state().rotor_speed_rpm;
  while (!f.done()) f.step(hover);
  EXPECT_EQ(f.stepper().status(), sim::Status::kLostControl);
  // Upside down from the start: stopped once more than 0.05 s in total (not after 2 s).
  EXPECT_NEAR(f.stepper().t_s(), 0.05, 1.5e-3);
}

TEST(Flight, ModelErrorBuildsTheControllersModelNotThePlant) {
  const Scenario s =
      default_scenario({"model_error.mass_scale=1.3", "model_error.inertia_scale=0.5"});
  const FlightBuilder b(s);
  EXPECT_DOUBLE_EQ(b.controller_model().mass_kg, 1.3 * s.vehicle.mass_kg);
  EXPECT_DOUBLE_EQ(b.controller_model().inertia_kgm2.x(), 0.5 * s.vehicle.inertia_kgm2.x());
  EXPECT_DOUBLE_EQ(b.plant().params().mass_kg, s.vehicle.mass_kg);
}

}  // namespace
}  // namespace rotorftc::scenario
