// rotorftc view: write RUN_DIR/view.html, the browser 3D replay of a flight.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "rotorftc/viewer/viewer.hpp"

namespace rotorftc::app {
namespace {

struct ViewOptions {
  std::string run_dir;
  std::string out;
};

int run_view(const ViewOptions& o) {
  const std::string path = viewer::write_view(o.run_dir, o.out);
  std::printf("view %s: wrote %s (open it in a browser; no server or network needed)\n",
              o.run_dir.c_str(), path.c_str());
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* c = app.add_subcommand(
      "view", "Write RUN_DIR/view.html: a self-contained 3D replay of the flight for a browser");
  c->add_option("run_dir", o->run_dir, "run directory of `rotorftc run` or `replay` (with log.csv)")
      ->required();
  c->add_option("--out", o->out, "page to write (default RUN_DIR/view.html)");
  c->callback([o, &run]() { run = [o]() { return run_view(*o); }; });
}

}  // namespace rotorftc::app
