#pragma once
// Sub-commands of the rotorftc tool; each registers itself on the CLI11 app.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace rotorftc::app {

/// Each returns the exit code of the sub-command once parsed.
using Runner = std::function<int()>;
void add_replay_command(CLI::App& app, Runner& run);
void add_run_command(CLI::App& app, Runner& run);

/// Draws the figures of a run directory (prints how to install gnuplot when it is missing).
void plot_run_dir(const std::string& dir);

}  // namespace rotorftc::app
