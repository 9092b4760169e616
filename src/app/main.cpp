// rotorftc: fault-tolerant flight control of multirotors (command-line tool).
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <ios>
#include <new>
#include <stdexcept>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "rotorftc/report/gnuplot.hpp"
#include "rotorftc/text/atomic_file.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace {

/// The one exit-code table of the tool (docs/cli.md, "Exit codes").
enum ExitCode : int {
  kSuccess = 0,
  kFlightIncomplete = 1,  // a flight that did not complete, or figures that could not be drawn
  kBadInput = 2,          // bad input or usage: a message names the file, line, key or option
  kInternalError = 3,     // a bug in rotorftc: no input may produce it (the fuzzers check)
  kIoFailure = 4,         // reading or writing failed (disk full, permissions, ...)
};

/// Maps the exception in flight onto the table and prints its message: the only place where
/// exception types become exit codes.
int exit_code_of_current_exception() {
  try {
    throw;
  } catch (const rotorftc::text::IoError& e) {  // an output could not be written
    std::fprintf(stderr, "rotorftc: I/O error: %s\n", e.what());
    return kIoFailure;
  } catch (const rotorftc::text::InputError& e) {
    std::fprintf(stderr, "rotorftc: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rotorftc: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "rotorftc: I/O error: %s\n", e.what());
    return kIoFailure;
  } catch (const std::ios_base::failure& e) {
    std::fprintf(stderr, "rotorftc: I/O error: %s\n", e.what());
    return kIoFailure;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "rotorftc: internal error: out of memory\n");
    return kInternalError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotorftc: internal error: %s\n", e.what());
    return kInternalError;
  } catch (...) {
    std::fprintf(stderr, "rotorftc: internal error: unknown exception\n");
    return kInternalError;
  }
}

std::vector<CLI::App*> all_subcommands(CLI::App& app) {
  return app.get_subcommands(std::function<bool(CLI::App*)>([](CLI::App*) { return true; }));
}

CLI::App* find_subcommand(CLI::App& app, const std::string& name) {
  for (CLI::App* c : all_subcommands(app))
    if (c->get_name() == name) return c;
  return nullptr;
}

std::string subcommand_list(CLI::App& app) {
  std::string s;
  for (const CLI::App* c : all_subcommands(app)) s += (s.empty() ? "" : ", ") + c->get_name();
  return s;
}

/// The sub-command the parse got to ("run"), or "" when none.
std::string parsed_subcommand(CLI::App& app) {
  for (const CLI::App* c : all_subcommands(app))
    if (c->parsed()) return c->get_name();
  return "";
}

/// A usage error in words, then exit 2: unknown options and arguments named, with where to
/// find the valid ones.
int usage_error(CLI::App& app, const CLI::ParseError& e) {
  const std::string sub = parsed_subcommand(app);
  const std::string help = sub.empty() ? "rotorftc --help" : "rotorftc " + sub + " --help";
  const std::string where = sub.empty() ? "" : sub + ": ";
  std::string msg = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    // "The following argument(s) was/were not expected: a b"
    const auto colon = msg.find(": ");
    const std::string extras = colon == std::string::npos ? msg : msg.substr(colon + 2);
    const bool option = !extras.empty() && extras[0] == '-';
    msg = (option ? "unknown option '" : "unexpected argument '") + extras + "'";
  } else if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && sub.empty()) {
    msg = "a command is required: one of " + subcommand_list(app);
  }
  std::fprintf(stderr, "rotorftc: error: %s%s (%s lists the options)\n", where.c_str(),
               msg.c_str(), help.c_str());
  return kBadInput;
}

/// Examples under each command's --help.
void add_examples(CLI::App& app) {
  const auto footer = [&](const char* name, const std::string& text) {
    if (CLI::App* c = find_subcommand(app, name)) c->footer("\nExamples:\n" + text + "\n");
  };
  footer("run",
         "  rotorftc run scenarios/paper/fault40.yaml --out out/fault40\n"
         "  rotorftc run scenarios/paper/fault40.yaml --set faults.0.loss=0.45 --out out/f45\n"
         "  rotorftc run --set duration_s=20 --set log.rate_hz=0 --out out/quick --no-plot\n"
         "Every key --set accepts, with its unit, default and range: rotorftc keys\n"
         "(rotorftc keys --json for programs; docs/scenarios.md).");
  footer("replay",
         "  rotorftc replay commands.csv --vehicle vehicles/s500.yaml --out out/replay\n"
         "  rotorftc replay commands.csv --fault 1:0.5@10 --duration 30 --out out/replay_fault");
  footer("plot",
         "  rotorftc plot out/fault40\n"
         "  rotorftc plot out/fault40 --style paper --width both");
  footer("paper",
         "  rotorftc paper --out out/paper\n"
         "  rotorftc paper --out out/paper --jobs 2 --no-plot");
  footer("campaign",
         "  rotorftc campaign campaigns/quick.yaml --out out/quick\n"
         "  rotorftc campaign campaigns/quick.yaml --out out/quick --resume\n"
         "  rotorftc campaign campaigns/all_rotors.yaml --shard 0/4 --out out/shard0");
  footer("merge", "  rotorftc merge out/shard0 out/shard1 out/shard2 out/shard3 --out out/all");
  footer("keys",
         "  rotorftc keys            (Markdown: the table of docs/scenarios.md)\n"
         "  rotorftc keys --json     (for programs)");
  footer("view", "  rotorftc view out/fault40\n  rotorftc view out/fault40 --out /tmp/f40.html");
  footer("vehicle",
         "  rotorftc vehicle from-px4 examples/px4/x500.params --keys examples/px4/x500_keys.yaml "
         "--out x500.yaml");
  footer("controllability",
         "  rotorftc controllability vehicles/s500.yaml --each-rotor\n"
         "  rotorftc controllability vehicles/hexa_x.yaml --fault 1:1 --json");
}

}  // namespace

int main(int argc, char** argv) {
  // SIGTERM, SIGINT and SIGHUP kill the gnuplot children first (none is left as an orphan).
  rotorftc::report::kill_children_on_termination_signals();
  CLI::App app{"rotorftc: fault-tolerant flight control of multirotors (INDI + robust MRAC)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rotorftc 0.1.0");
  app.footer(
      "\nExamples:\n"
      "  rotorftc run scenarios/paper/fault40.yaml --out out/fault40\n"
      "  rotorftc keys\n"
      "  rotorftc campaign campaigns/quick.yaml --out out/quick\n"
      "`rotorftc COMMAND --help` shows each command's options and examples.\n"
      "Exit codes: 0 success, 1 a flight that did not complete, 2 bad input or usage, 3 internal\n"
      "error (a bug), 4 I/O failure (docs/cli.md).\n");
  rotorftc::app::Runner run;
  rotorftc::app::add_replay_command(app, run);
  rotorftc::app::add_run_command(app, run);
  rotorftc::app::add_paper_command(app, run);
  rotorftc::app::add_campaign_command(app, run);
  rotorftc::app::add_merge_command(app, run);
  rotorftc::app::add_view_command(app, run);
  rotorftc::app::add_controllability_command(app, run);
  rotorftc::app::add_vehicle_command(app, run);
  add_examples(app);
  try {
    // Names and paths end up in JSON and Markdown: every argument must be UTF-8.
    for (int i = 1; i < argc; ++i)
      rotorftc::text::require_utf8(argv[i], "argument " + std::to_string(i));
    // An unknown command is named (CLI11 would only say that one is required).
    if (argc > 1 && argv[1][0] != '-' && find_subcommand(app, argv[1]) == nullptr)
      throw rotorftc::text::InputError(std::string("unknown command '") + argv[1] +
                                       "': expected one of " + subcommand_list(app) +
                                       " (rotorftc --help)");
  } catch (...) {
    return exit_code_of_current_exception();
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return usage_error(app, e);
  }
  try {
    return run ? run() : kSuccess;
  } catch (...) {
    return exit_code_of_current_exception();
  }
}
