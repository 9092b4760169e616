// rotorftc paper: the paper's experiments (Sec. 4) in one command. Every scenario of
// scenarios/paper/, calm and in Dryden turbulence, with INDI + MRAC and with INDI alone, in
// parallel; per-run directories, comparison figures across fault levels, a summary table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "rotorftc/campaign/parallel.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/report/plot.hpp"
#include "rotorftc/report/summary.hpp"
#include "rotorftc/text/text_file.hpp"
#include "run_dir.hpp"

namespace rotorftc::app {
namespace {

namespace fs = std::filesystem;

struct PaperOptions {
  std::string out;
  std::string scenarios;  // folder of scenario files
  unsigned jobs = 0;
  bool force = false;
  bool no_plot = false;
  std::vector<std::string> sets;
  FigureStyleCli figures;
};

struct Variant {
  const char* wind;        // calm | turbulent
  const char* controller;  // mrac | indi
  std::vector<std::string> sets;
};

std::string default_scenario_dir() {
  if (fs::is_directory("scenarios/paper")) return "scenarios/paper";
  return std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper";
}

struct Job {
  std::string name;   // e.g. fault50_calm_mrac
  std::string group;  // calm_mrac
  std::string label;  // fault50
  scenario::Scenario scenario;
};

// Orders healthy, fault20, fault40, ... by the number in the name.
int fault_order(const std::string& stem) {
  const auto d = stem.find_first_of("0123456789");
  if (d == std::string::npos) return 0;
  const auto e = stem.find_first_not_of("0123456789", d);
  int v = 0;
  // Beyond int: sorted last (a name, not a number the table can order).
  return io::parse_integer(std::string_view(stem).substr(d, e == std::string::npos ? e : e - d),
                           &v, 0, 1'000'000)
             ? v
             : 1'000'001;
}

/// Fixed-point text with `digits` decimals; "-" for absent (negative or non-finite) values.
std::string num(double v, int digits) {
  if (!std::isfinite(v) || v < 0) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string key_table(const std::vector<Job>& jobs, const std::vector<RunDirResult>& results) {
  std::ostringstream os;
  os << "| run | status | position RMSE (m) | RMSE after fault (m) | max error after fault (m) | "
        "rotor 1 max (rpm) | rotor 1 saturated (%) | recovery (s) | attitude RMSE (rad) |\n"
     << "|:---|:---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const scenario::Metrics& m = results[i].output.metrics;
    std::string status = m.status;
    if (m.status != "completed") status += " at " + num(m.status_time_s, 1) + " s";
    os << "| " << jobs[i].name << " | " << status << " | " << num(m.position_rmse_m, 4) << " | "
       << num(m.position_rmse_after_fault_m, 4) << " | "
       << num(m.max_position_error_after_fault_m, 3) << " | " << num(m.rotor_speed_max_rpm[0], 0)
       << " | " << num(100.0 * m.rotor_saturation_fraction[0], 1) << " | "
       << num(m.recovery_time_s, 2) << " | " << num(m.attitude_rmse_rad, 4) << " |\n";
  }
  return os.str();
}

int run_paper(const PaperOptions& o) {
  const std::string folder = o.scenarios.empty() ? default_scenario_dir() : o.scenarios;
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw io::InputError(
        folder + ": no such scenario folder, expected the paper's scenarios (scenarios/paper)");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".yaml") {
      // The file name becomes the run's name in JSON and Markdown: UTF-8 only.
      io::require_utf8(it->path().stem().string(), it->path().string() + ": the scenario name");
      files.push_back(it->path());
    }
  if (ec) throw io::InputError(folder + ": cannot be listed: " + ec.message());
  if (files.empty()) throw io::InputError(folder + ": no .yaml scenario files");
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    const int fa = fault_order(a.stem().string()), fb = fault_order(b.stem().string());
    return fa != fb ? fa < fb : a < b;
  });

  const std::vector<Variant> variants = {
      {"calm", "mrac", {}},
      {"calm", "indi", {"controller.mrac.enabled=false"}},
      {"turbulent", "mrac", {"wind.dryden.enabled=true"}},
      {"turbulent", "indi", {"wind.dryden.enabled=true", "controller.mrac.enabled=false"}},
  };
  // Load and validate everything before anything runs or is written.
  std::vector<Job> jobs;
  for (const auto& v : variants)
    for (const auto& f : files) {
      std::vector<std::string> sets = v.sets;
      sets.insert(sets.end(), o.sets.begin(), o.sets.end());
      Job j;
      j.label = f.stem().string();
      j.group = std::string(v.wind) + "_" + v.controller;
      j.name = j.label + "_" + j.group;
      j.scenario = scenario::load_scenario(f.string(), sets);
      j.scenario.name = j.name;
      jobs.push_back(std::move(j));
    }

  const report::PlotOptions figures = o.figures.options();
  io::prepare_output_dir(o.out, o.force);
  const fs::path out(o.out);
  const unsigned n_jobs = o.jobs > 0 ? o.jobs : campaign::default_jobs();
  std::printf(
      "paper: %zu runs (%zu scenario files x calm/turbulent x INDI+MRAC/INDI alone) on %u "
      "threads\n",
      jobs.size(), files.size(), n_jobs);
  std::fflush(stdout);
  std::vector<RunDirResult> results(jobs.size());
  std::mutex print_mutex;
  std::size_t done = 0;
  campaign::parallel_for(jobs.size(), n_jobs, [&](std::size_t i) {
    const fs::path dir = out / "runs" / jobs[i].name;
    fs::create_directories(dir);
    results[i] = run_into_dir(jobs[i].scenario, dir.string(), !o.no_plot, figures);
    std::lock_guard<std::mutex> lock(print_mutex);
    ++done;
    std::printf("[%2zu/%zu] %s\n", done, jobs.size(),
                describe_run(jobs[i].name, results[i].output.metrics).c_str());
    for (const auto& m : results[i].plot_messages) std::printf("        figures: %s\n", m.c_str());
    std::fflush(stdout);
  });

  // Summary table, in job order.
  report::MetricsList list;
  for (const auto& j : jobs) list.emplace_back(j.name, out / "runs" / j.name / "metrics.json");
  report::write_summary(list, out / "summary.csv", out / "summary.md");

  // Comparison figures across fault levels, one set per wind and controller.
  if (!o.no_plot) {
    for (const auto& v : variants) {
      const std::string group = std::string(v.wind) + "_" + v.controller;
      report::RunList runs;
      for (const auto& j : jobs)
        if (j.group == group) runs.emplace_back(j.label, out / "runs" / j.name);
      const std::string title =
          std::string(v.wind == std::string("calm") ? "calm air" : "Dryden turbulence") +
          (v.controller == std::string("mrac") ? ", INDI + MRAC" : ", INDI alone");
      const report::PlotResult p =
          report::plot_comparison(runs, out / "comparison" / group, title, figures);
      for (const auto& e : p.errors) std::printf("comparison figures: %s\n", e.c_str());
    }
  }

  // summary.md: the key figures first (also printed), then every metric.
  const std::string table = key_table(jobs, results);
  std::string full;
  {
    std::ifstream md(out / "summary.md");
    full.assign(std::istreambuf_iterator<char>(md), {});
  }
  io::write_text_file_atomic(
      (out / "summary.md").string(),
      "# rotorftc paper: summary\n\nKey figures (all metrics below and in summary.csv; "
      "RMSE after the fault runs from the onset to the end; '-' = no fault or not recovered):\n\n" +
          table + "\n## All metrics\n\n" + full);
  std::printf("\n%s\n", table.c_str());
  std::printf("wrote %s (runs/, comparison/, summary.md, summary.csv)\n", o.out.c_str());
  std::size_t failed = 0;
  for (const auto& r : results) failed += r.output.result.status != sim::Status::kCompleted;
  if (failed)
    std::printf("%zu of %zu runs did not complete (see summary.md)\n", failed, results.size());
  return 0;
}

}  // namespace

void add_paper_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PaperOptions>();
  CLI::App* c = app.add_subcommand(
      "paper",
      "Reproduce the paper's experiments: every scenario of scenarios/paper, calm and turbulent, "
      "INDI + MRAC and INDI alone");
  c->add_option("--out", o->out, "output directory")->required();
  c->add_option("--scenarios", o->scenarios, "folder of scenario files (default: scenarios/paper)");
  c->add_option("--jobs,-j", o->jobs, "threads (default: all cores)");
  c->add_option("--set", o->sets, "override a key in every scenario: key.path=value (repeatable)");
  c->add_flag("--force", o->force, "write into an existing, non-empty output directory");
  c->add_flag("--no-plot", o->no_plot, "metrics and summary only, no figures");
  o->figures.add_to(c);
  c->callback([o, &run]() { run = [o]() { return run_paper(*o); }; });
}

}  // namespace rotorftc::app
