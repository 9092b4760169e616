#pragma once
// Helpers for tests that run the rotorftc executable.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

namespace rotorftc::testing {

struct CliResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs a shell command line and collects its output (stdout and stderr) and exit code.
inline CliResult run_command(const std::string& command_line) {
  const std::string cmd = command_line + " 2>&1";
  CliResult r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CliResult run_cli(const std::string& args) {
  return run_command(std::string(ROTORFTC_CLI) + " " + args);
}

/// The CLI run from the working directory `dir`.
inline CliResult run_cli_in(const std::string& dir, const std::string& args) {
  return run_command("cd '" + dir + "' && " + std::string(ROTORFTC_CLI) + " " + args);
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// A fresh temporary directory, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("rotorftc_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string vehicle_path() {
  return std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/s500.yaml";
}

/// Exit 2, no "internal error", every fragment in the message.
inline void expect_input_error(const CliResult& r, std::initializer_list<std::string> fragments) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  for (const auto& f : fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in: " << r.output;
}

inline std::string paper_scenario(const std::string& name) {
  return std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/" + name;
}

/// A quick scenario: one second, no log.
inline const std::string kQuick = "duration_s: 1\nlog:\n  rate_hz: 0\n";

}  // namespace rotorftc::testing
