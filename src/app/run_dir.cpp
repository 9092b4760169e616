#include "run_dir.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/report/plot.hpp"

namespace rotorftc::app {

RunDirResult run_into_dir(const scenario::Scenario& s, const std::string& dir, bool plot) {
  const std::filesystem::path d(dir);
  io::write_text_file_atomic((d / "scenario.yaml").string(), scenario::to_yaml(s));
  scenario::RunOptions ro;
  if (s.log_rate_hz > 0) ro.log_path = (d / "log.csv").string();
  RunDirResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.output = scenario::run_scenario(s, ro);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const model::QuadrotorPlant plant(s.vehicle);
  io::write_text_file_atomic((d / "metrics.json").string(),
                             scenario::metrics_json(r.output.metrics, s.name, plant.mixer()));
  if (plot && s.log_rate_hz > 0) r.plot_messages = plot_run_dir(dir);
  return r;
}

std::vector<std::string> plot_run_dir(const std::string& dir) {
  return report::plot_run(dir).errors;
}

std::string describe_run(const std::string& name, const scenario::Metrics& m) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "%s: %s at t = %.2f s; position RMSE %.4f m", name.c_str(),
                        m.status.c_str(), m.status_time_s, m.position_rmse_m);
  if (m.fault_onset_s >= 0)
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ", after fault %.4f m",
                       m.position_rmse_after_fault_m);
  std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "; rotor max [%.0f %.0f %.0f %.0f] rpm",
                m.rotor_speed_max_rpm[0], m.rotor_speed_max_rpm[1], m.rotor_speed_max_rpm[2],
                m.rotor_speed_max_rpm[3]);
  return buf;
}

}  // namespace rotorftc::app
