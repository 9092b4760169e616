// rotorftc run: one closed-loop flight of a scenario; rotorftc plot: redraw a run's figures.
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "commands.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/scenario/reference.hpp"
#include "run_dir.hpp"

namespace rotorftc::app {
namespace {

struct RunCliOptions {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out;
  bool force = false;
  bool no_plot = false;
  bool allow_large_log = false;
  FigureStyleCli figures;
};

int print_plot_messages(const std::vector<std::string>& msgs) {
  for (const auto& m : msgs) std::fprintf(stderr, "rotorftc: figures: %s\n", m.c_str());
  return msgs.empty() ? 0 : 1;
}

// `rotorftc plot DIR`: the figures are drawn into a staging folder beside DIR/figures (or
// DIR/figures/paper) and put in place whole; a symlinked figures folder is refused.
std::vector<std::string> plot_into_place(const std::string& dir, report::PlotOptions figures) {
  namespace fs = std::filesystem;
  const fs::path root = fs::absolute(fs::path(dir)).lexically_normal();
  std::error_code ec;
  if (fs::is_symlink(root / "figures", ec))
    throw text::InputError(text::located((root / "figures").string(), 0,
                                         "is a symbolic link: rotorftc never writes through one"));
  const bool paper = figures.style == report::FigureStyle::kPaper;
  const fs::path target = paper ? root / "figures" / "paper" : root / "figures";
  if (paper) fs::create_directories(root / "figures", ec);
  // plot_run reads DIR and writes into the stage, which stands in for the figures folder; the
  // old folder's paper/ (figures of the other style) is carried over.
  io::StagedDir stage(target.string(), true, io::StagedDir::Kind::kFigures);
  figures.output_dir = stage.path();
  figures.staging_dir = stage.path();
  figures.final_dir = target;
  std::vector<std::string> messages = plot_run_dir(dir, figures);
  stage.commit();
  return messages;
}

int run_run(const RunCliOptions& o) {
  const scenario::Scenario s = o.scenario.empty() ? scenario::default_scenario(o.sets)
                                                  : scenario::load_scenario(o.scenario, o.sets);
  report::PlotOptions figures = o.figures.options();
  check_run_log_size(s, o.allow_large_log);
  // Everything is written into a staging directory beside --out and put in place at the end:
  // a failed or killed run leaves --out as it was.
  io::StagedDir out(o.out, o.force);
  RunDirResult r = run_into_dir(s, out.path(), false, figures);
  std::printf("%s (%.2f s wall)\n", describe_run(s.name, r.output.metrics).c_str(), r.wall_s);
  if (!o.no_plot && s.log_rate_hz > 0) {
    std::printf("drawing figures with gnuplot (about 10 s; --no-plot skips them)...\n");
    std::fflush(stdout);
    figures.staging_dir = out.path();
    figures.final_dir = out.final_path();
    r.plot_messages = plot_run_dir(out.path(), figures);
  }
  out.commit();
  print_plot_messages(r.plot_messages);
  std::printf("wrote %s\n", o.out.c_str());
  if (r.output.result.status != sim::Status::kCompleted)
    std::fprintf(stderr,
                 "rotorftc: the flight stopped early (%s at t = %.3f s): %s; its log is kept\n",
                 r.output.metrics.status.c_str(), r.output.result.end_time_s,
                 r.output.result.message.c_str());
  return r.output.result.status == sim::Status::kCompleted ? 0 : 1;
}

}  // namespace

void add_run_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* c = app.add_subcommand(
      "run", "Fly one scenario closed loop; writes log.csv, metrics.json, scenario.yaml, figures/");
  c->add_option("scenario", o->scenario, "scenario YAML file (omit for the built-in defaults)");
  c->add_option("--set", o->sets, "override a scenario key: key.path=value (repeatable)");
  c->add_option("--out", o->out, "output directory")->required();
  c->add_flag("--force", o->force, "write into an existing, non-empty output directory");
  c->add_flag("--no-plot", o->no_plot, "do not draw figures");
  c->add_flag("--allow-large-log", o->allow_large_log,
              "write a log.csv larger than 2 GB (refused otherwise, before the run)");
  o->figures.add_to(c);
  c->callback([o, &run]() { run = [o]() { return run_run(*o); }; });

  auto keys_json = std::make_shared<bool>(false);
  CLI::App* k = app.add_subcommand(
      "keys", "Print every scenario key with its unit, default and range (Markdown, or --json)");
  k->add_flag("--json", *keys_json,
              "machine-readable JSON: key, type, unit, default, range, choices, description");
  k->callback([keys_json, &run]() {
    run = [keys_json]() {
      std::fputs((*keys_json ? scenario::key_reference_json() : scenario::key_reference_markdown())
                     .c_str(),
                 stdout);
      return 0;
    };
  });

  struct PlotCli {
    std::string dir;
    FigureStyleCli figures;
  };
  auto po = std::make_shared<PlotCli>();
  CLI::App* p =
      app.add_subcommand("plot", "Redraw the figures of a run directory from its log.csv");
  p->add_option("dir", po->dir, "run directory (holds log.csv and metrics.json)")->required();
  po->figures.add_to(p);
  p->callback([po, &run]() {
    run = [po]() {
      const report::PlotOptions figures = po->figures.options();
      try {
        const int rc = print_plot_messages(plot_into_place(po->dir, figures));
        if (rc == 0)
          std::printf("wrote %s/figures%s\n", po->dir.c_str(),
                      figures.style == report::FigureStyle::kPaper ? "/paper" : "");
        return rc;
      } catch (const text::IoError&) {
        throw;  // exit 4
      } catch (const std::system_error&) {
        throw;  // a file system error (std::filesystem, streams): exit 4
      } catch (const std::runtime_error& e) {
        throw text::InputError(e.what());
      }
    };
  });
}

}  // namespace rotorftc::app
