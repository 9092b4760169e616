#pragma once
// One scenario flown into a run directory: scenario.yaml, log.csv, metrics.json, figures/.
#include <string>

#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::app {

struct RunDirResult {
  scenario::RunOutput output;
  double wall_s = 0.0;
  std::vector<std::string> plot_messages;  // gnuplot missing or failed
};

/// The directory must exist. Plots when `plot` (messages are returned, not printed).
RunDirResult run_into_dir(const scenario::Scenario& s, const std::string& dir, bool plot);

/// Draws the figures of a run directory; returns what to tell the user (empty when all went well).
std::vector<std::string> plot_run_dir(const std::string& dir);

/// One line: "name: completed at t = 40.00 s; position RMSE ..."
std::string describe_run(const std::string& name, const scenario::Metrics& m);

}  // namespace rotorftc::app
