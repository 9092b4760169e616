#include "rotorftc/report/run_info.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rotorftc::report {
namespace {

using nlohmann::json;

std::string directory_name(const std::filesystem::path& dir) {
  auto name = dir.filename().string();
  if (name.empty() || name == ".") name = dir.parent_path().filename().string();
  if (name.empty()) name = std::filesystem::absolute(dir).lexically_normal().filename().string();
  return name.empty() ? std::string("run") : name;
}

std::optional<double> number_or_null(const json& obj, const char* key,
                                     const std::filesystem::path& file) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) {
    throw std::runtime_error(file.string() + ": \"" + key + "\" must be a number or null, got " +
                             it->dump());
  }
  return it->get<double>();
}

}  // namespace

RunInfo read_run_info(const std::filesystem::path& run_dir) {
  RunInfo info;
  info.scenario = directory_name(run_dir);
  const auto file = run_dir / "metrics.json";
  std::ifstream in(file);
  if (!in) return info;
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": invalid JSON (" + e.what() + ")");
  }
  if (!j.is_object())
    throw std::runtime_error(file.string() + ": expected a JSON object at the top");
  info.has_metrics = true;
  if (const auto it = j.find("scenario"); it != j.end() && !it->is_null()) {
    if (!it->is_string()) {
      throw std::runtime_error(file.string() + ": \"scenario\" must be a string, got " +
                               it->dump());
    }
    if (!it->get<std::string>().empty()) info.scenario = it->get<std::string>();
  }
  if (const auto it = j.find("status"); it != j.end() && !it->is_null()) {
    if (!it->is_string()) {
      throw std::runtime_error(file.string() + ": \"status\" must be a string, got " + it->dump());
    }
    info.status = it->get<std::string>();
  }
  info.fault_onset_s = number_or_null(j, "fault_onset_s", file);
  info.status_time_s = number_or_null(j, "status_time_s", file);
  if (const auto it = j.find("limits"); it != j.end() && !it->is_null()) {
    if (!it->is_object()) {
      throw std::runtime_error(file.string() + ": \"limits\" must be an object, got " + it->dump());
    }
    const auto limits_file = file.string() + " (limits)";
    info.limits.rotor_speed_max_rpm = number_or_null(*it, "rotor_speed_max_rpm", limits_file);
    info.limits.thrust_max_N = number_or_null(*it, "thrust_max_N", limits_file);
    info.limits.moment_xy_max_Nm = number_or_null(*it, "moment_xy_max_Nm", limits_file);
    info.limits.moment_z_max_Nm = number_or_null(*it, "moment_z_max_Nm", limits_file);
  }
  return info;
}

}  // namespace rotorftc::report
