#pragma once
// One scenario flown into a run directory: scenario.yaml, log.csv, metrics.json, figures/.
#include <CLI/CLI.hpp>
#include <string>

#include "rotorftc/report/plot.hpp"
#include "rotorftc/scenario/run_dir.hpp"
#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::app {

struct RunDirResult {
  scenario::RunOutput output;
  double wall_s = 0.0;
  std::vector<std::string> plot_messages;  // gnuplot missing or failed
};

/// The directory must exist (a staging directory, io::StagedDir). Plots when `plot` (messages
/// are returned, not printed).
RunDirResult run_into_dir(const scenario::Scenario& s, const std::string& dir, bool plot,
                          const report::PlotOptions& figures = {});

using scenario::check_run_log_size;

/// Draws the figures of a run directory; returns what to tell the user (empty when all went well).
std::vector<std::string> plot_run_dir(const std::string& dir,
                                      const report::PlotOptions& figures = {});

/// Adds --style default|paper and --width single|double|both to a command; options() turns
/// the parsed strings into plot options (throws text::InputError for a bad value).
struct FigureStyleCli {
  std::string style = "default";
  std::string width = "both";
  void add_to(CLI::App* command);
  report::PlotOptions options() const;
};

/// One line: "name: completed at t = 40.00 s; position RMSE ..."
std::string describe_run(const std::string& name, const scenario::Metrics& m);

}  // namespace rotorftc::app
