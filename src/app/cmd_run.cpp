// rotorftc run: one closed-loop flight of a scenario.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::app {
namespace {

struct RunCliOptions {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out;
  bool force = false;
  bool no_plot = false;
};

int run_run(const RunCliOptions& o) {
  const scenario::Scenario s =
      o.scenario.empty() ? scenario::default_scenario(o.sets) : scenario::load_scenario(o.scenario, o.sets);
  io::prepare_output_dir(o.out, o.force);
  const std::filesystem::path dir(o.out);
  io::write_text_file_atomic((dir / "scenario.yaml").string(), scenario::to_yaml(s));
  scenario::RunOptions ro;
  if (s.log_rate_hz > 0) ro.log_path = (dir / "log.csv").string();
  const auto t0 = std::chrono::steady_clock::now();
  const scenario::RunOutput r = scenario::run_scenario(s, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const model::QuadrotorPlant plant(s.vehicle);
  io::write_text_file_atomic((dir / "metrics.json").string(),
                             scenario::metrics_json(r.metrics, s.name, plant.mixer()));
  const auto& m = r.metrics;
  std::printf("%s: %s at t = %.2f s; position RMSE %.4f m", s.name.c_str(), m.status.c_str(),
              m.status_time_s, m.position_rmse_m);
  if (m.fault_onset_s >= 0) std::printf(", after fault %.4f m", m.position_rmse_after_fault_m);
  std::printf("; rotor max [%.0f %.0f %.0f %.0f] rpm; %.2f s wall\n", m.rotor_speed_max_rpm[0],
              m.rotor_speed_max_rpm[1], m.rotor_speed_max_rpm[2], m.rotor_speed_max_rpm[3], wall);
  if (!o.no_plot) plot_run_dir(o.out);
  std::printf("wrote %s\n", o.out.c_str());
  if (r.result.status != sim::Status::kCompleted)
    std::fprintf(stderr, "rotorftc: the flight stopped early (%s): %s\n", m.status.c_str(),
                 r.result.message.c_str());
  return r.result.status == sim::Status::kCompleted ? 0 : 1;
}

}  // namespace

void add_run_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* c = app.add_subcommand("run", "Fly one scenario closed loop; writes log.csv, metrics.json, scenario.yaml, figures");
  c->add_option("scenario", o->scenario, "scenario YAML file (omit for the built-in defaults)");
  c->add_option("--set", o->sets, "override a scenario key: key.path=value (repeatable)");
  c->add_option("--out", o->out, "output directory")->required();
  c->add_flag("--force", o->force, "write into an existing, non-empty output directory");
  c->add_flag("--no-plot", o->no_plot, "do not draw figures");
  c->callback([o, &run]() { run = [o]() { return run_run(*o); }; });
}

}  // namespace rotorftc::app
