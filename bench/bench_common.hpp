#pragma once
// Shared set-up of the benchmarks: the paper's scenario (S500, helix, 50% loss on rotor 1 at
// 10 s), with Dryden turbulence on and logging off, and whole flights timed per physics step.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::bench {

inline std::string paper_file() {
  return std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/fault50.yaml";
}

/// scenarios/paper/fault50.yaml with turbulence on, no log, and `duration_s`; `vehicle` names
/// another file under vehicles/ (e.g. "hexa_x"), "" keeps the paper's S500.
inline scenario::Scenario paper_scenario(double duration_s, bool turbulence = true,
                                         const std::string& vehicle = "") {
  std::vector<std::string> sets = {
      "wind.dryden.enabled=" + std::string(turbulence ? "true" : "false"), "log.rate_hz=0",
      "duration_s=" + std::to_string(duration_s)};
  if (!vehicle.empty())
    sets.push_back("vehicle=" + std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/" + vehicle +
                   ".yaml");
  return scenario::load_scenario(paper_file(), sets);
}

/// Flies `s` once per benchmark iteration (run_scenario, the CLI's path) and reports per physics
/// step: ns_per_step and steps_per_s.
inline void fly_per_step(benchmark::State& st, const scenario::Scenario& s) {
  std::int64_t steps = 0;
  for (auto _ : st) {
    const scenario::RunOutput out = scenario::run_scenario(s);
    steps += out.result.steps;
    benchmark::DoNotOptimize(out.metrics.position_rmse_m);
  }
  st.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

}  // namespace rotorftc::bench
