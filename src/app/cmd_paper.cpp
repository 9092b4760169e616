// rotorftc paper: the paper's experiments (Sec. 4) in one command. Every scenario of
// scenarios/paper/, calm and in Dryden turbulence, with INDI + MRAC and with INDI alone, in
// parallel; per-run directories, comparison figures across fault levels, a summary table.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rotorftc/text/csv.hpp"
#include "rotorftc/text/format.hpp"
#include "rotorftc/text/text_file.hpp"
#include "commands.hpp"
#include "rotorftc/campaign/executor.hpp"
#include "rotorftc/campaign/parallel.hpp"
#include "rotorftc/campaign/xy_plot.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/report/plot.hpp"
#include "rotorftc/report/run_labels.hpp"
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
  unsigned seeds = 20;  // flights per run: the scenario's seed and the next seeds - 1
  bool force = false;
  bool no_plot = false;
  bool allow_large_log = false;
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
  return text::parse_integer(std::string_view(stem).substr(d, e == std::string::npos ? e : e - d),
                             &v, 0, 1'000'000)
             ? v
             : 1'000'001;
}

/// Fixed-point text with `digits` decimals; "-" for absent (negative or non-finite) values.
std::string num(double v, int digits) {
  if (!std::isfinite(v) || v < 0) return "-";
  return text::fixed_text(v, digits);
}

/// Mean, smallest and largest of the finite values of a metric over one run's seeds.
struct Spread {
  double mean = std::nan(""), lo = std::nan(""), hi = std::nan("");
  int n = 0;
};

Spread spread(const std::vector<double>& values) {
  Spread s;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    s.lo = s.n == 0 ? v : std::min(s.lo, v);
    s.hi = s.n == 0 ? v : std::max(s.hi, v);
    ++s.n;
  }
  if (s.n > 0) s.mean = sum / s.n;
  return s;
}

/// "mean [lo, hi]" ("mean" alone for one value, "-" for none).
std::string spread_cell(const Spread& s, int digits) {
  if (s.n == 0) return "-";
  const std::string mean = num(s.mean, digits), lo = num(s.lo, digits), hi = num(s.hi, digits);
  if (s.n == 1 || lo == hi) return mean;
  return mean + " [" + lo + ", " + hi + "]";
}

/// Every seed's metrics of one run (index 0: the flight with its log and figures in runs/).
using SeedMetrics = std::vector<scenario::Metrics>;

bool completed(const scenario::Metrics& m) { return m.status == "completed"; }

/// "20/20 completed", or "14/20 completed; 6 crashed at 11.6-17.9 s".
std::string status_cell(const SeedMetrics& seeds) {
  std::size_t ok = 0;
  std::vector<std::string> others;  // the other statuses in order of first appearance
  for (const auto& m : seeds) {
    if (completed(m)) {
      ++ok;
    } else if (std::find(others.begin(), others.end(), m.status) == others.end()) {
      others.push_back(m.status);
    }
  }
  std::string cell = std::to_string(ok) + "/" + std::to_string(seeds.size()) + " completed";
  for (const auto& status : others) {
    std::vector<double> times;
    for (const auto& m : seeds)
      if (m.status == status) times.push_back(m.status_time_s);
    const Spread t = spread(times);
    const std::string lo = num(t.lo, 1), hi = num(t.hi, 1);
    cell += "; " + std::to_string(times.size()) + " " + status + " at " +
            (lo == hi ? lo : lo + "-" + hi) + " s";
  }
  return cell;
}

/// One metric over the completed flights of a run.
template <class Get>
Spread over_completed(const SeedMetrics& seeds, Get get) {
  std::vector<double> v;
  for (const auto& m : seeds)
    if (completed(m)) v.push_back(get(m));
  return spread(v);
}

std::string key_table(const std::vector<Job>& jobs, const std::vector<SeedMetrics>& seeds) {
  std::ostringstream os;
  os << "| run | status | position RMSE (m) | RMSE after fault (m) | max error after fault (m) | "
        "rotor 1 max (rpm) | rotor 1 saturated (%) | recovery (s) | attitude RMSE (rad) |\n"
     << "|:---|:---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const SeedMetrics& s = seeds[i];
    using M = scenario::Metrics;
    os << "| " << report::md_text(jobs[i].name) << " | " << status_cell(s) << " | "
       << spread_cell(over_completed(s, [](const M& m) { return m.position_rmse_m; }), 4) << " | "
       << spread_cell(over_completed(s, [](const M& m) { return m.position_rmse_after_fault_m; }),
                      4)
       << " | "
       << spread_cell(
              over_completed(s, [](const M& m) { return m.max_position_error_after_fault_m; }), 3)
       << " | "
       << spread_cell(over_completed(s, [](const M& m) { return m.rotor_speed_max_rpm[0]; }), 0)
       << " | "
       << spread_cell(
              over_completed(s, [](const M& m) { return 100.0 * m.rotor_saturation_fraction[0]; }),
              1)
       << " | " << spread_cell(over_completed(s, [](const M& m) { return m.recovery_time_s; }), 2)
       << " | " << spread_cell(over_completed(s, [](const M& m) { return m.attitude_rmse_rad; }), 4)
       << " |\n";
  }
  return os.str();
}

/// A CSV cell: shortest round-trip text, empty for a value that does not apply (NaN).
std::string csv_number(double v) { return std::isfinite(v) ? text::shortest_text(v) : ""; }

/// seeds.csv: one row per flight of every run and seed: run, seed, then the metric columns of
/// runs.csv (scenario::metric_columns; one per rotor of the largest vehicle), and message.
std::string seeds_csv(const std::vector<Job>& jobs, const std::vector<SeedMetrics>& seeds) {
  int rotors = 1;
  for (const auto& j : jobs) rotors = std::max(rotors, j.scenario.vehicle.n_rotors());
  std::vector<std::string> header = {"run", "seed"};
  const auto cols = scenario::metric_columns(rotors);
  header.insert(header.end(), cols.begin(), cols.end());
  header.push_back("message");
  std::string out = text::join_csv(header);
  for (std::size_t i = 0; i < jobs.size(); ++i)
    for (std::size_t k = 0; k < seeds[i].size(); ++k) {
      const scenario::Metrics& m = seeds[i][k];
      std::vector<std::string> row = {jobs[i].name, std::to_string(jobs[i].scenario.seed + k)};
      const auto cells = scenario::metric_cells(m, rotors);
      row.insert(row.end(), cells.begin(), cells.end());
      std::string why = m.status_reason;
      for (auto& ch : why)
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
      row.push_back(why);
      out += text::join_csv(row);
    }
  return out;
}

/// The largest step loss of a scenario's faults, in percent (0: healthy).
double fault_percent(const scenario::Scenario& s) {
  double loss = 0.0;
  for (const auto& f : s.faults) loss = std::max(loss, f.loss);
  return 100.0 * loss;
}

/// comparison/seeds/: success rate and RMSE after the fault (mean and range over the completed
/// flights) against the fault level, one curve per wind and controller.
std::vector<std::string> seed_figures(const std::vector<Job>& jobs,
                                      const std::vector<SeedMetrics>& seeds,
                                      const std::vector<std::string>& groups,
                                      const std::vector<std::string>& titles,
                                      const fs::path& folder, bool render) {
  std::vector<double> levels;
  for (const auto& j : jobs) levels.push_back(fault_percent(j.scenario));
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  std::ostringstream csv;
  csv << "loss_pct";
  for (const auto& g : groups)
    csv << "," << g << "_success_pct," << g << "_rmse_mean_m," << g << "_rmse_min_m," << g
        << "_rmse_max_m";
  csv << "\n";
  for (double level : levels) {
    csv << csv_number(level);
    for (const auto& g : groups) {
      const SeedMetrics* run = nullptr;
      for (std::size_t i = 0; i < jobs.size(); ++i)
        if (jobs[i].group == g && fault_percent(jobs[i].scenario) == level) run = &seeds[i];
      if (run == nullptr) {
        csv << ",,,,";
        continue;
      }
      std::size_t ok = 0;
      for (const auto& m : *run) ok += completed(m);
      // Healthy runs have no after-fault RMSE: their whole-flight RMSE stands in at 0%.
      const Spread r = over_completed(*run, [](const scenario::Metrics& m) {
        return m.has_fault() ? m.position_rmse_after_fault_m : m.position_rmse_m;
      });
      csv << "," << csv_number(100.0 * static_cast<double>(ok) / static_cast<double>(run->size()))
          << "," << csv_number(r.mean) << "," << csv_number(r.lo) << "," << csv_number(r.hi);
    }
    csv << "\n";
  }
  fs::create_directories(folder);
  text::write_text_file_atomic((folder / "by_fault.csv").string(), csv.str());

  const std::size_t n = seeds.empty() ? 0 : seeds.front().size();
  campaign::XyFigure success{
      "success_vs_fault",
      "Flights completed against the loss of rotor 1 (" + std::to_string(n) + " seeds each)",
      "loss of rotor 1 (%)",
      "completed (%)",
      "by_fault.csv",
      "loss_pct",
      {},
      false,
      0.0,
      105.0};
  campaign::XyFigure rmse{"rmse_vs_fault",
                          "Position RMSE after the fault (healthy: whole flight), mean and range "
                          "over the completed flights",
                          "loss of rotor 1 (%)",
                          "RMSE (m)",
                          "by_fault.csv",
                          "loss_pct",
                          {},
                          true};
  for (std::size_t g = 0; g < groups.size(); ++g) {
    success.curves.push_back({groups[g] + "_success_pct", titles[g], "", ""});
    rmse.curves.push_back({groups[g] + "_rmse_mean_m", titles[g], groups[g] + "_rmse_min_m",
                           groups[g] + "_rmse_max_m"});
  }
  return campaign::write_figures({success, rmse}, folder, render);
}

/// The .yaml files of the paper's scenario folder, healthy first, then by fault level.
std::vector<fs::path> paper_scenario_files(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw text::InputError(
        folder + ": no such scenario folder, expected the paper's scenarios (scenarios/paper)");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".yaml") {
      // The file name becomes the run's name in JSON and Markdown: UTF-8 only.
      text::require_utf8(it->path().stem().string(), it->path().string() + ": the scenario name");
      files.push_back(it->path());
    }
  if (ec) throw text::InputError(folder + ": cannot be listed: " + ec.message());
  if (files.empty()) throw text::InputError(folder + ": no .yaml scenario files");
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    const int fa = fault_order(a.stem().string()), fb = fault_order(b.stem().string());
    return fa != fb ? fa < fb : a < b;
  });
  return files;
}

const std::vector<Variant>& paper_variants() {
  static const std::vector<Variant> variants = {
      {"calm", "mrac", {}},
      {"calm", "indi", {"controller.mrac.enabled=false"}},
      {"turbulent", "mrac", {"wind.dryden.enabled=true"}},
      {"turbulent", "indi", {"wind.dryden.enabled=true", "controller.mrac.enabled=false"}},
  };
  return variants;
}

/// Every run (variant x file), loaded and validated before anything runs or is written.
std::vector<Job> paper_jobs(const std::vector<fs::path>& files,
                            const std::vector<std::string>& user_sets) {
  std::vector<Job> jobs;
  for (const auto& v : paper_variants())
    for (const auto& f : files) {
      std::vector<std::string> sets = v.sets;
      sets.insert(sets.end(), user_sets.begin(), user_sets.end());
      Job j;
      j.label = f.stem().string();
      j.group = std::string(v.wind) + "_" + v.controller;
      j.name = j.label + "_" + j.group;
      j.scenario = scenario::load_scenario(f.string(), sets);
      j.scenario.name = j.name;
      jobs.push_back(std::move(j));
    }
  return jobs;
}

/// The first seed of every run into runs/NAME/ (log, metrics, figures), in parallel through the
/// campaign executor's loop (campaign::fly_batch).
std::vector<RunDirResult> fly_run_dirs(const std::vector<Job>& jobs, const fs::path& out,
                                       unsigned n_jobs, bool plot,
                                       const report::PlotOptions& figures) {
  std::vector<RunDirResult> results(jobs.size());
  std::size_t done = 0;
  campaign::fly_batch(
      jobs.size(), n_jobs,
      [&](std::size_t i) {
        const fs::path dir = out / "runs" / jobs[i].name;
        std::error_code dir_ec;
        fs::create_directories(dir, dir_ec);
        if (dir_ec)
          text::throw_io_error(dir.string(), "cannot create the directory", dir_ec.value());
        return run_into_dir(jobs[i].scenario, dir.string(), plot, figures);
      },
      [&](std::size_t i, RunDirResult r) {
        results[i] = std::move(r);
        ++done;
        std::printf("[%2zu/%zu] %s\n", done, jobs.size(),
                    describe_run(jobs[i].name, results[i].output.metrics).c_str());
        for (const auto& m : results[i].plot_messages)
          std::printf("        figures: %s\n", m.c_str());
        std::fflush(stdout);
      });
  return results;
}

/// The same runs over more seeds (turbulence and IMU noise): metrics only, in memory, through
/// the campaign executor's loop; index 0 of every run is its run directory's flight.
std::vector<SeedMetrics> fly_more_seeds(const std::vector<Job>& jobs,
                                        const std::vector<RunDirResult>& first, unsigned seeds,
                                        unsigned n_jobs) {
  std::vector<SeedMetrics> out(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    out[i].resize(seeds);
    out[i][0] = first[i].output.metrics;
  }
  if (seeds <= 1) return out;
  const std::size_t extra = jobs.size() * (seeds - 1);
  std::printf("paper: %zu more flights, seeds %llu to %llu of every run (metrics only)\n", extra,
              static_cast<unsigned long long>(jobs.front().scenario.seed + 1),
              static_cast<unsigned long long>(jobs.front().scenario.seed + seeds - 1));
  std::fflush(stdout);
  // Flight k: run k / (seeds - 1), seed index k % (seeds - 1) + 1.
  campaign::fly_batch(
      extra, n_jobs,
      [&](std::size_t k) {
        scenario::Scenario sc = jobs[k / (seeds - 1)].scenario;
        sc.seed += k % (seeds - 1) + 1;
        sc.log_rate_hz = 0.0;
        return scenario::run_scenario(sc).metrics;
      },
      [&](std::size_t k, scenario::Metrics m) {
        out[k / (seeds - 1)][k % (seeds - 1) + 1] = std::move(m);
      });
  return out;
}

/// comparison/GROUP/: the runs of one wind and controller overlaid, one set per group.
void plot_group_comparisons(const std::vector<Job>& jobs, const std::vector<std::string>& groups,
                            const std::vector<std::string>& titles, const fs::path& out,
                            bool label_with_fault, const report::PlotOptions& figures) {
  for (std::size_t g = 0; g < groups.size(); ++g) {
    report::RunList runs;
    for (const auto& j : jobs)
      if (j.group == groups[g]) {
        // With --set the file's name may no longer say what flew: add the fault as flown.
        const std::string flown = report::read_run_labels(out / "runs" / j.name).fault_short;
        runs.emplace_back(
            !label_with_fault || flown.empty() ? j.label : j.label + " (" + flown + ")",
            out / "runs" / j.name);
      }
    const report::PlotResult p =
        report::plot_comparison(runs, out / "comparison" / groups[g], titles[g], figures);
    for (const auto& e : p.errors) std::printf("comparison figures: %s\n", e.c_str());
  }
}

/// summary.md: the key figures over every seed first, then every metric of the first seed's
/// flights (the summary write_summary made). Returns the key table (also printed).
std::string write_paper_summary(const std::vector<Job>& jobs, const std::vector<SeedMetrics>& seeds,
                                unsigned n_seeds, const fs::path& out) {
  const std::string table = key_table(jobs, seeds);
  const std::string full = text::read_text_file((out / "summary.md").string());
  const std::uint64_t seed0 = jobs.front().scenario.seed;
  const std::string seed_words = n_seeds == 1 ? std::string("one seed")
                                              : std::to_string(n_seeds) + " seeds (" +
                                                    std::to_string(seed0) + " to " +
                                                    std::to_string(seed0 + n_seeds - 1) + ")";
  text::write_text_file_atomic(
      (out / "summary.md").string(),
      "# rotorftc paper: summary\n\nKey figures over " + seed_words +
          " of turbulence and IMU noise per run: mean [smallest, largest] over the flights that "
          "completed (every flight is a row of seeds.csv). RMSE after the fault runs from the "
          "onset to the end; '-' = no fault, not recovered, or no flight completed.\n\n" +
          table + "\n## All metrics of the first seed's flights (runs/)\n\n" + full);
  return table;
}

int run_paper(const PaperOptions& o) {
  const std::vector<fs::path> files =
      paper_scenario_files(o.scenarios.empty() ? default_scenario_dir() : o.scenarios);
  const std::vector<Job> jobs = paper_jobs(files, o.sets);
  report::PlotOptions figures = o.figures.options();
  const unsigned n_jobs = campaign::checked_jobs(o.jobs);
  for (const auto& j : jobs) check_run_log_size(j.scenario, o.allow_large_log);
  // Everything is written into a staging directory beside --out and put in place at the end:
  // a failed or killed run leaves --out as it was.
  io::StagedDir staged(o.out, o.force);
  const fs::path out(staged.path());
  figures.staging_dir = staged.path();
  figures.final_dir = staged.final_path();
  std::printf(
      "paper: %zu runs (%zu scenario files x calm/turbulent x INDI+MRAC/INDI alone) on %u "
      "threads, each over %u seeds\n",
      jobs.size(), files.size(), n_jobs, o.seeds);
  std::fflush(stdout);
  const std::vector<RunDirResult> results = fly_run_dirs(jobs, out, n_jobs, !o.no_plot, figures);
  const std::vector<SeedMetrics> seeds = fly_more_seeds(jobs, results, o.seeds, n_jobs);
  text::write_text_file_atomic((out / "seeds.csv").string(), seeds_csv(jobs, seeds));

  // Summary table, in job order.
  report::MetricsList list;
  for (const auto& j : jobs) list.emplace_back(j.name, out / "runs" / j.name / "metrics.json");
  report::write_summary(list, out / "summary.csv", out / "summary.md");

  // Comparison figures across fault levels, one set per wind and controller.
  std::vector<std::string> groups, titles;
  for (const auto& v : paper_variants()) {
    groups.push_back(std::string(v.wind) + "_" + v.controller);
    titles.push_back(std::string(v.wind == std::string("calm") ? "calm air" : "Dryden turbulence") +
                     (v.controller == std::string("mrac") ? ", INDI + MRAC" : ", INDI alone"));
  }
  if (!o.no_plot) plot_group_comparisons(jobs, groups, titles, out, !o.sets.empty(), figures);
  for (const auto& e :
       seed_figures(jobs, seeds, groups, titles, out / "comparison" / "seeds", !o.no_plot))
    std::printf("seed figures: %s\n", e.c_str());
  const std::string table = write_paper_summary(jobs, seeds, o.seeds, out);
  staged.commit();
  std::printf("\n%s\n", table.c_str());
  std::printf("wrote %s (runs/, comparison/, summary.md, summary.csv, seeds.csv)\n", o.out.c_str());
  std::size_t failed = 0, flights = 0;
  for (const auto& run : seeds)
    for (const auto& m : run) {
      failed += !completed(m);
      ++flights;
    }
  if (failed)
    std::printf("%zu of %zu flights did not complete (see summary.md)\n", failed, flights);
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
  c->add_option("--jobs,-j", o->jobs,
                "threads (default: all cores; at most 4 x the hardware threads)");
  c->add_option("--seeds", o->seeds,
                "flights per run, with the scenario's seed and the next ones; the first has "
                "its log and figures, all are in summary.md and seeds.csv (default 20)")
      ->check(CLI::Range(1u, 10000u));
  c->add_option("--set", o->sets, "override a key in every scenario: key.path=value (repeatable)");
  c->add_flag("--force", o->force,
              "replace what rotorftc wrote in an existing, non-empty output directory");
  c->add_flag("--no-plot", o->no_plot, "metrics and summary only, no figures");
  c->add_flag("--allow-large-log", o->allow_large_log,
              "write logs larger than 2 GB (refused otherwise, before any run)");
  o->figures.add_to(c);
  c->callback([o, &run]() { run = [o]() { return run_paper(*o); }; });
}

}  // namespace rotorftc::app
