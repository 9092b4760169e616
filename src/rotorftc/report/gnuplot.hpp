#pragma once
// Finding and running gnuplot as a child process (fork and exec, no shell), stderr captured.
#include <filesystem>
#include <optional>
#include <string>

namespace rotorftc::report {

/// The environment variable that names the gnuplot executable when no explicit one is given.
inline constexpr const char* kGnuplotEnvVar = "ROTORFTC_GNUPLOT";
/// What to tell a user who has no gnuplot.
inline constexpr const char* kGnuplotMissingHint =
    "gnuplot not found: install it with `sudo apt-get install gnuplot-nox`";

/// The gnuplot to use: `requested` when non-empty, else $ROTORFTC_GNUPLOT when set, else
/// "gnuplot". A name without '/' is searched on PATH.
std::string gnuplot_command(const std::string& requested);

/// The executable a command resolves to (a path with '/' as is, a bare name on PATH), or empty
/// when it does not exist or is not executable.
std::optional<std::filesystem::path> find_executable(const std::string& command);

struct GnuplotRun {
  bool started = false;  // the process was spawned
  int exit_code = -1;    // exit status; -1 when it did not exit normally (or did not start)
  std::string stderr_text;
  bool ok() const { return started && exit_code == 0; }
};

/// Runs `gnuplot script` with stdin and stdout on /dev/null; returns its exit code and stderr.
/// The child dies with the process that started it, however that ends (PR_SET_PDEATHSIG,
/// SIGKILL included).
GnuplotRun run_gnuplot(const std::filesystem::path& executable,
                       const std::filesystem::path& script);

/// Handlers for SIGTERM, SIGINT and SIGHUP that kill (SIGKILL) and reap every gnuplot this
/// process is running and then end the process by the same signal, so that none is left
/// running or unreaped after it. The CLI installs them first thing; a program embedding the
/// library (the Python module) keeps its own handlers.
void kill_children_on_termination_signals();

}  // namespace rotorftc::report
