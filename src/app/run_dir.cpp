#include "run_dir.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "rotorftc/text/format.hpp"
#include "rotorftc/scenario/csv_log.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/report/plot.hpp"
#include "rotorftc/scenario/run_dir.hpp"

namespace rotorftc::app {

RunDirResult run_into_dir(const scenario::Scenario& s, const std::string& dir, bool plot,
                          const report::PlotOptions& figures) {
  RunDirResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.output = scenario::fly_into_dir(s, dir);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (plot && s.log_rate_hz > 0) r.plot_messages = plot_run_dir(dir, figures);
  return r;
}

std::vector<std::string> plot_run_dir(const std::string& dir, const report::PlotOptions& figures) {
  return report::plot_run(dir, figures).errors;
}

void FigureStyleCli::add_to(CLI::App* command) {
  command
      ->add_option("--style", style,
                   "figures: default (PNG + SVG for the screen) or paper (vector PDF at column "
                   "width, 8 pt text, into figures/paper/)")
      ->capture_default_str();
  command
      ->add_option("--width", width,
                   "paper figures: single (3.5 in), double (7.16 in) column, or both")
      ->capture_default_str();
}

report::PlotOptions FigureStyleCli::options() const {
  report::PlotOptions o;
  try {
    o.style = report::parse_figure_style(style);
    o.paper_width = report::parse_paper_width(width);
  } catch (const std::invalid_argument& e) {
    throw text::InputError(e.what());
  }
  return o;
}

std::string describe_run(const std::string& name, const scenario::Metrics& m) {
  auto fixed = [](double v, int digits) { return text::fixed_text(v, digits); };
  std::string out = name + ": " + m.status + " at t = " + fixed(m.status_time_s, 2) +
                    " s; position RMSE " + fixed(m.position_rmse_m, 4) + " m";
  if (m.has_fault())
    out += std::isfinite(m.position_rmse_after_fault_m)
               ? ", after fault " + fixed(m.position_rmse_after_fault_m, 4) + " m"
               : ", fault after the end of the flight";
  out += "; rotor max [";
  for (std::size_t i = 0; i < m.rotor_speed_max_rpm.size(); ++i)
    out.append(i ? " " : "").append(fixed(m.rotor_speed_max_rpm[i], 0));
  return out + "] rpm";
}

}  // namespace rotorftc::app
