// rotorftc: fault-tolerant flight control of multirotors (command-line tool).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "rotorftc/text/atomic_file.hpp"
#include "rotorftc/text/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rotorftc: fault-tolerant flight control of multirotors (INDI + robust MRAC)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rotorftc 0.1.0");
  rotorftc::app::Runner run;
  rotorftc::app::add_replay_command(app, run);
  rotorftc::app::add_run_command(app, run);
  rotorftc::app::add_paper_command(app, run);
  rotorftc::app::add_campaign_command(app, run);
  rotorftc::app::add_merge_command(app, run);
  rotorftc::app::add_view_command(app, run);
  rotorftc::app::add_controllability_command(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run ? run() : 0;
  } catch (const rotorftc::io::IoError& e) {  // an output could not be written: exit 4
    std::fprintf(stderr, "rotorftc: I/O error: %s\n", e.what());
    return rotorftc::io::kExitIoError;
  } catch (const rotorftc::io::InputError& e) {
    std::fprintf(stderr, "rotorftc: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rotorftc: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotorftc: internal error: %s\n", e.what());
    return 3;
  }
}
