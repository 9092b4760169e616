// The controller and the closed loop: one CascadeController::update, its trajectory and metrics
// neighbours, one closed-loop physics step, and whole flights of the paper's scenario.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bench_common.hpp"
#include "rotorftc/control/cascade_controller.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::bench {
namespace {

struct Loop {
  scenario::Scenario s = paper_scenario(40.0);
  std::unique_ptr<control::Trajectory> traj = scenario::make_trajectory(s);
  model::MultirotorPlant plant{s.vehicle};
  control::CascadeController controller{s.vehicle, s.controller};
  control::ControllerObservation in;
  Loop() {
    const model::PlantState h = plant.hover_state(traj->evaluate(0).p_W_m);
    in.p_W_m = h.p_W_m;
    in.rotor_speed_rpm = h.rotor_speed_rpm;
    in.has_rotor_speed = true;
    controller.reset(in);
    in.has_rotor_speed = false;
  }
};

// One controller step (position PID, attitude, INDI, MRAC, allocation) along the helix, with a
// small tracking error and gyro noise-like inputs.
void BM_ControllerStep(benchmark::State& st) {
  Loop l;
  double t = 5.0;
  const double dt = l.controller.dt_s();
  for (auto _ : st) {
    const control::TrajectoryPoint ref = l.traj->evaluate(t);
    l.in.t_s = t;
    l.in.p_W_m = ref.p_W_m + Vec3(0.01 * std::sin(t), 0.01, -0.01);
    l.in.v_W_mps = ref.v_W_mps;
    l.in.euler_rad = Vec3(0.01 * std::sin(3 * t), 0.01, ref.yaw_rad);
    l.in.gyro_B_radps = Vec3(0.02 * std::cos(5 * t), -0.01, 0.003);
    l.in.ref = ref;
    RotorVector u = l.controller.update(l.in);
    benchmark::DoNotOptimize(u);
    t += dt;
  }
}
BENCHMARK(BM_ControllerStep);

void BM_HelixTrajectoryEvaluate(benchmark::State& st) {
  Loop l;
  double t = 5.0;
  for (auto _ : st) {
    control::TrajectoryPoint p = l.traj->evaluate(t);
    benchmark::DoNotOptimize(p);
    t += 2e-3;
  }
}
BENCHMARK(BM_HelixTrajectoryEvaluate);

void BM_MetricsControlStep(benchmark::State& st) {
  Loop l;
  scenario::MetricsConfig mc;
  mc.fault_onset_s = 10.0;
  mc.recovery_window_s = 1.0;
  scenario::MetricsAccumulator m(l.controller, l.in, l.plant.airframe(), mc);
  model::PlantState state = l.plant.hover_state(Vec3(0, 0, -2));
  model::PlantInput input;
  input.rotor_cmd_rpm = state.rotor_speed_rpm;
  double t = 11.0;
  for (auto _ : st) {
    m.on_step(sim::StepContext{0, t, state, input, true});
    t += 2e-3;
  }
  benchmark::DoNotOptimize(m.metrics());
}
BENCHMARK(BM_MetricsControlStep);

// One closed-loop physics step: plant (RK4), Dryden turbulence, IMU, and every other step the
// controller (INDI + MRAC + PID at 500 Hz) and the metrics; logging off. A 10 s helix flight of
// the paper's scenario with 50% loss, divided by its 10000 physics steps.
void closed_loop(benchmark::State& st, const std::string& vehicle) {
  const scenario::Scenario s = paper_scenario(10.0, true, vehicle);
  fly_per_step(st, s);
}
void BM_ClosedLoopStep(benchmark::State& st) { closed_loop(st, ""); }
BENCHMARK(BM_ClosedLoopStep)->Unit(benchmark::kMillisecond);
// The same flight on the hexarotor (vehicles/hexa_x.yaml, 50% loss on rotor 1).
void BM_ClosedLoopStepHexa(benchmark::State& st) { closed_loop(st, "hexa_x"); }
BENCHMARK(BM_ClosedLoopStepHexa)->Unit(benchmark::kMillisecond);

// The fault-tolerant controller ftc_indi through the same path, in turbulence, 20 s so that the
// fault at t = 10 s and its reconfiguration are inside the flight: 50% loss of rotor 1 on the
// paper's helix, and the complete loss of rotor 1 on the helix raised to 10 m
// (scenarios/ftc/complete_loss.yaml).
void ftc_flight(benchmark::State& st, const std::string& file, const std::string& loss) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/" + file,
                              {"controller.type=ftc_indi", "wind.dryden.enabled=true",
                               "log.rate_hz=0", "duration_s=20", "faults.0.loss=" + loss});
  fly_per_step(st, s);
}
void BM_ClosedLoopStepFtc(benchmark::State& st) { ftc_flight(st, "paper/fault50.yaml", "0.5"); }
BENCHMARK(BM_ClosedLoopStepFtc)->Unit(benchmark::kMillisecond);
void BM_ClosedLoopStepFtcCompleteLoss(benchmark::State& st) {
  ftc_flight(st, "ftc/complete_loss.yaml", "1");
}
BENCHMARK(BM_ClosedLoopStepFtcCompleteLoss)->Unit(benchmark::kMillisecond);

// scenarios/paper/fault50.yaml as it is (40 s, calm air) through run_scenario, log.rate_hz = 0.
void BM_PaperScenario40s(benchmark::State& st) {
  const scenario::Scenario s = scenario::load_scenario(paper_file(), {"log.rate_hz=0"});
  fly_per_step(st, s);
}
BENCHMARK(BM_PaperScenario40s)->Unit(benchmark::kMillisecond);

// Cost against flight length (s) and physics step (us): arguments {duration_s, dt_us}.
void BM_FlightScaling(benchmark::State& st) {
  const double dt_s = static_cast<double>(st.range(1)) * 1e-6;
  const scenario::Scenario s =
      scenario::load_scenario(paper_file(), {"log.rate_hz=0", "wind.dryden.enabled=true",
                                             "duration_s=" + std::to_string(st.range(0)),
                                             "sim.dt_s=" + std::to_string(dt_s)});
  fly_per_step(st, s);
}
BENCHMARK(BM_FlightScaling)
    ->Args({10, 1000})
    ->Args({20, 1000})
    ->Args({40, 1000})
    ->Args({80, 1000})
    ->Args({40, 2000})
    ->Args({40, 500})
    ->Args({40, 250})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rotorftc::bench
