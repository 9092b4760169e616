#pragma once
// What the figures need from a run's metrics.json: scenario name, fault onset, end status, limits.
#include <filesystem>
#include <optional>
#include <string>

namespace rotorftc::report {

/// Actuator limits of Eq. 10 as recorded in metrics.json "limits"; absent ones are empty.
struct Limits {
  std::optional<double> rotor_speed_max_rpm;
  std::optional<double> thrust_max_N;
  std::optional<double> moment_xy_max_Nm;
  std::optional<double> moment_z_max_Nm;
};

struct RunInfo {
  std::string scenario;                 // metrics "scenario", else the run directory's name
  std::optional<double> fault_onset_s;  // empty for null or a missing metrics.json
  std::string status;                   // "completed", "diverged", "crashed" or empty
  std::optional<double> status_time_s;
  Limits limits;
  bool has_metrics = false;  // metrics.json was found
};

/// Reads run_dir/metrics.json when it exists (else only the scenario name is set, from the
/// directory). Throws std::runtime_error naming the file for invalid JSON or a field of the
/// wrong type.
RunInfo read_run_info(const std::filesystem::path& run_dir);

}  // namespace rotorftc::report
