#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotorftc/environment/wind.hpp"
#include "rotorftc/sim/simulation.hpp"
#include "rotorftc/sim/stepper.hpp"

namespace rotorftc::sim {
namespace {

/// A command that depends on what the source sees (time, state), so that any difference in the
/// order of faults, wind and integration shows.
RotorVector law(const model::MultirotorPlant& plant, double t, const model::PlantState& x) {
  const RotorVector hover =
      plant.airframe().hover_speed_rpm(plant.params().mass_kg * plant.params().gravity_mps2);
  RotorVector u = hover;
  for (int i = 0; i < u.size(); ++i)
    u[i] *= 1.0 + 0.05 * (x.p_W_m.z() + 2.0) + 0.05 * x.v_W_mps.z() +
            0.01 * x.omega_B_radps[i % 3] + 0.002 * std::sin(7.0 * t + i);
  return u;
}

class LawSource final : public CommandSource {
 public:
  explicit LawSource(const model::MultirotorPlant& p) : plant_(p) {}
  RotorVector command(const Observation& o) override { return law(plant_, o.t_s, o.truth); }

 private:
  const model::MultirotorPlant& plant_;
};

struct Rig {
  model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  model::FaultSchedule faults{4};
  Rig(double duration_s, int decimation) {
    cfg.duration_s = duration_s;
    cfg.control_decimation = decimation;
    model::FaultEvent e;
    e.rotor = 0;
    e.loss = 0.3;
    e.t_start_s = 0.2035;  // not on a control step
    faults.add(e);
  }
};

// The stepper integrates the vehicle's own rotor block (18 numbers for a quadrotor); the same
// flight written out with the padded-state integrator and the schedule's effectiveness at every
// step, in the documented order (faults, command at control steps, integration), must give the
// same numbers bit for bit.
TEST(Stepper, SameNumbersAsThePaddedIntegratorWrittenOut) {
  for (int decim : {1, 2, 5}) {
    Rig a(0.7, decim);
    Stepper st(a.plant, a.cfg, a.faults, nullptr);
    const model::PlantState s0 = a.plant.hover_state(Vec3(0, 0, -2));
    st.reset(s0);
    int calls = 0;
    while (!st.done()) {
      st.step(law(a.plant, st.t_s(), st.state()));
      ++calls;
    }

    model::StateVector x = model::pack(s0);
    model::PlantState s = s0;
    model::PlantInput in;
    const std::int64_t n = a.cfg.num_steps();
    for (std::int64_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * a.cfg.dt_s;
      in.effectiveness = a.faults.effectiveness(t);
      if (k % decim == 0) in.rotor_cmd_rpm = a.plant.airframe().saturate(law(a.plant, t, s));
      x = integrate(a.plant, a.cfg.integrator, x, a.plant.prepare(in), a.cfg.dt_s);
      s = model::unpack(x, 4);
    }
    EXPECT_EQ(st.physics_steps(), n);  // no stop (the open-loop law may end upside down)
    EXPECT_EQ(calls, (n + decim - 1) / decim) << "decimation " << decim;
    EXPECT_EQ(st.state().p_W_m, s.p_W_m) << "decimation " << decim;
    EXPECT_EQ(st.state().q_WB.coeffs(), s.q_WB.coeffs());
    EXPECT_EQ(st.state().rotor_speed_rpm, s.rotor_speed_rpm);
  }
}

TEST(Stepper, SimulationRunIsTheStepperDrivenByItsSource) {
  Rig a(0.7, 2);
  environment::WindParams wp;
  wp.dryden.enabled = true;
  environment::WindModel wind_a(wp, 11), wind_b(wp, 11);
  const model::PlantState s0 = a.plant.hover_state(Vec3(0, 0, -2));
  Simulation sim(a.plant, a.cfg, a.faults, &wind_a);
  LawSource src(a.plant);
  const RunResult r = sim.run(s0, src, nullptr);
  Stepper st(a.plant, a.cfg, a.faults, &wind_b);
  st.reset(s0);
  while (!st.done()) st.step(law(a.plant, st.t_s(), st.state()));
  EXPECT_EQ(st.result().steps, r.steps);
  EXPECT_EQ(st.state().p_W_m, r.final_state.p_W_m);
  EXPECT_EQ(st.state().v_W_mps, r.final_state.v_W_mps);
}

/// Records what the observer is shown.
class Seen final : public Observer {
 public:
  void on_step(const StepContext& c) override {
    steps.push_back(c.step);
    control.push_back(c.control_step);
    t.push_back(c.t_s);
  }
  void on_end(double t_s, Status s) override {
    end_t = t_s;
    end = s;
    ++ends;
  }
  std::vector<std::int64_t> steps;
  std::vector<bool> control;
  std::vector<double> t;
  double end_t = -1;
  Status end = Status::kRunning;
  int ends = 0;
};

TEST(Stepper, ObserverSeesEveryStepOnceThenTheFinalStateAndTheEnd) {
  Rig a(0.1, 3);  // 100 steps: control steps 0, 3, ..., 99
  Stepper st(a.plant, a.cfg, a.faults, nullptr);
  Seen seen;
  st.reset(a.plant.hover_state(Vec3(0, 0, -2)), &seen);
  const RotorVector hover = st.state().rotor_speed_rpm;
  while (!st.done()) st.step(hover);
  ASSERT_EQ(seen.steps.size(), 101u);  // steps 0..99, then the final state at step 100
  for (std::size_t k = 0; k < 100; ++k) {
    EXPECT_EQ(seen.steps[k], static_cast<std::int64_t>(k));
    EXPECT_EQ(seen.control[k], k % 3 == 0) << k;
  }
  EXPECT_FALSE(seen.control[100]);
  EXPECT_EQ(seen.t[100], 0.1);  // step_time_s: 100 / 1000, not 100 * 0.001
  EXPECT_EQ(seen.ends, 1);
  EXPECT_EQ(seen.end, Status::kCompleted);
  EXPECT_EQ(seen.end_t, 0.1);
}

TEST(Stepper, StopsOnACrashLikeRun) {
  Rig a(5.0, 2);
  a.cfg.crash_altitude_m = 0.0;
  const model::PlantState s0 = a.plant.hover_state(Vec3(0, 0, -1));
  Stepper st(a.plant, a.cfg, a.faults, nullptr);
  Seen seen;
  st.reset(s0, &seen);
  const RotorVector off = RotorVector::Zero(4);
  while (!st.done()) st.step(off);  // rotors off: it falls
  EXPECT_EQ(st.status(), Status::kCrashed);
  EXPECT_EQ(st.message(), "altitude below crash_altitude_m");
  EXPECT_LT(st.t_s(), 1.0);
  EXPECT_EQ(seen.steps.size(), static_cast<std::size_t>(st.physics_steps()))
      << "no final extra step after a stop";
  EXPECT_EQ(seen.end, Status::kCrashed);
  const double t = st.t_s();
  st.step(off);  // nothing moves after the end
  EXPECT_EQ(st.t_s(), t);
}

}  // namespace
}  // namespace rotorftc::sim
