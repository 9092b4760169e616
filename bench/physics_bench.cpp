// The plant alone: one RK4 physics step (full plant, Dryden turbulence on), its parts, and a 60 s
// open-loop replay through the simulation engine.
#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/sim/integrator.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::bench {
namespace {

struct Plant {
  explicit Plant(const std::string& vehicle = "") : s(paper_scenario(60.0, true, vehicle)) {
    input.rotor_cmd_rpm = state.rotor_speed_rpm * 1.01;
    input.effectiveness = RotorVector::Ones(plant.n_rotors());
    state.v_W_mps = Vec3(1.0, 0.2, -0.1);
    state.omega_B_radps = Vec3(0.1, -0.05, 0.02);
  }
  scenario::Scenario s;
  model::MultirotorPlant plant{s.vehicle};
  model::PlantState state = plant.hover_state(Vec3(0, 0, -2));
  model::PlantInput input;
};

// One physics step as the engine does it: wind at the vehicle, then RK4 with the quaternion
// renormalised, on the state at the vehicle's own rotor count (sim::Simulation::run_n).
template <int N>
void physics_step_n(benchmark::State& st, const std::string& vehicle) {
  Plant p(vehicle);
  environment::WindModel wind(p.s.wind, 1);
  model::StateVectorN<N> x = model::pack_n<N>(p.state);
  const double dt = p.s.dt_s;
  // As the engine steps between control steps: the command and the effectiveness are held,
  // the wind moves.
  model::MultirotorPlant::StepInput in = p.plant.prepare(p.input);
  for (auto _ : st) {
    in.wind_W_mps = wind.step(dt, x.template segment<3>(0), x.template segment<3>(3));
    x = sim::integrate_n<N>(p.plant, sim::Integrator::kRk4, x, in, dt);
    benchmark::DoNotOptimize(x);
  }
}
void physics_step(benchmark::State& st, const std::string& vehicle) {
  if (vehicle.empty())
    physics_step_n<4>(st, vehicle);
  else
    physics_step_n<6>(st, vehicle);
}
void BM_PhysicsStepRk4Turbulence(benchmark::State& st) { physics_step(st, ""); }
BENCHMARK(BM_PhysicsStepRk4Turbulence);
// The same for the hexarotor (vehicles/hexa_x.yaml: 6 rotors, spin-up reaction torque on).
void BM_PhysicsStepRk4TurbulenceHexa(benchmark::State& st) { physics_step(st, "hexa_x"); }
BENCHMARK(BM_PhysicsStepRk4TurbulenceHexa);

void BM_PlantDerivative(benchmark::State& st) {
  Plant p;
  const model::StateVector x = model::pack(p.state);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    model::StateVector dx = p.plant.derivative(x, p.input);
    benchmark::DoNotOptimize(dx);
  }
}
BENCHMARK(BM_PlantDerivative);

void BM_DrydenWindStep(benchmark::State& st) {
  Plant p;
  environment::WindModel wind(p.s.wind, 1);
  const Vec3 pos(0, 0, -2), vel(1, 0, 0);
  for (auto _ : st) {
    Vec3 w = wind.step(p.s.dt_s, pos, vel);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_DrydenWindStep);

void BM_ImuSample(benchmark::State& st) {
  Plant p;
  sensors::Imu imu(p.s.imu, 1);
  const Vec3 f = p.plant.specific_force_B(p.state, p.input);
  for (auto _ : st) {
    auto s = imu.sample(p.state.omega_B_radps, f, 2e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ImuSample);

void BM_EulerFromQuat(benchmark::State& st) {
  Quat q = math::quat_from_euler(Vec3(0.1, -0.2, 0.3));
  for (auto _ : st) {
    benchmark::DoNotOptimize(q);
    Vec3 e = math::euler_from_quat(q);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_EulerFromQuat);

// Hover commands as a command source (what `rotorftc replay` does with a table).
class Hold final : public sim::CommandSource {
 public:
  explicit Hold(const RotorVector& u) : u_(u) {}
  RotorVector command(const sim::Observation&) override { return u_; }

 private:
  RotorVector u_;
};

// 60 s open loop at 1 kHz: engine, plant, turbulence, no observer (an open-loop source reads
// no sensors: the IMU is a stage of closed-loop flights, scenario::Flight).
void BM_OpenLoopReplay60s(benchmark::State& st) {
  Plant p;
  p.s.faults.clear();
  sim::SimConfig cfg;
  cfg.dt_s = p.s.dt_s;
  cfg.duration_s = 60.0;
  cfg.control_decimation = 2;
  const model::FaultSchedule faults(p.plant.n_rotors());
  std::int64_t steps = 0;
  for (auto _ : st) {
    environment::WindModel wind(p.s.wind, 1);
    sim::Simulation sim(p.plant, cfg, faults, &wind);
    Hold hold(p.plant.hover_state(Vec3(0, 0, -2)).rotor_speed_rpm);
    const sim::RunResult r = sim.run(p.plant.hover_state(Vec3(0, 0, -100)), hold, nullptr);
    steps += r.steps;
    benchmark::DoNotOptimize(r.final_state);
  }
  st.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.SetItemsProcessed(steps);
}
BENCHMARK(BM_OpenLoopReplay60s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rotorftc::bench
