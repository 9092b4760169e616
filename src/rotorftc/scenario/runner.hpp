#pragma once
// Runs one scenario: builds the plant (with model errors), the controller (nominal model), the
// trajectory, faults, wind and sensors, flies it, and returns the metrics. Optional CSV log.
#include <memory>
#include <string>

#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::scenario {

struct RunOptions {
  std::string log_path;  // empty: no log (also when scenario.log_rate_hz is 0)
};

struct RunOutput {
  sim::RunResult result;
  Metrics metrics;
};

/// Independent of every other run (no shared mutable state): safe to call from many threads.
RunOutput run_scenario(const Scenario& s, const RunOptions& options = {});

/// The trajectory a scenario flies.
std::unique_ptr<control::Trajectory> make_trajectory(const Scenario& s);

/// The controller-side columns appended to the plant's in log.csv.
std::vector<std::string> controller_columns();

}  // namespace rotorftc::scenario
