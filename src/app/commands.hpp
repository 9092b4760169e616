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
void add_paper_command(CLI::App& app, Runner& run);
void add_campaign_command(CLI::App& app, Runner& run);
void add_merge_command(CLI::App& app, Runner& run);
void add_view_command(CLI::App& app, Runner& run);
void add_controllability_command(CLI::App& app, Runner& run);
void add_vehicle_command(CLI::App& app, Runner& run);

}  // namespace rotorftc::app
