// The realistic preset's closed-loop step (scenarios/realistic/, docs/sensing.md): the same
// step as BM_ClosedLoopStepFtc plus the sensor chain (IMU 2 ms late and 3 cm off the centre of
// mass, mocap 10 ms late, magnetometer, rotor telemetry 2 ms late), the EKF with its
// rewind-and-replay of delayed fixes, and the 5 ms actuator delay. 20 s, fault at 10 s, no log.
#include <benchmark/benchmark.h>

#include <string>

#include "bench_common.hpp"
#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::bench {
namespace {

void realistic(benchmark::State& st, const std::string& file) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/realistic/" + file,
                              {"log.rate_hz=0", "duration_s=20"});
  fly_per_step(st, s);
}
void BM_RealisticStepFtc50(benchmark::State& st) { realistic(st, "fault50.yaml"); }
BENCHMARK(BM_RealisticStepFtc50)->Unit(benchmark::kMillisecond);
void BM_RealisticStepGpsFtc50(benchmark::State& st) { realistic(st, "gps_fault50.yaml"); }
BENCHMARK(BM_RealisticStepGpsFtc50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rotorftc::bench
