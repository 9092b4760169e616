#pragma once
// Small campaign files for the tests, written into a temporary folder.
#include <filesystem>
#include <fstream>
#include <string>

namespace rotorftc::testing {

#ifdef ROTORFTC_SANITIZE
inline constexpr const char* kFlightS = "1.0";  // sanitizer builds are ~20x slower
inline constexpr const char* kOnsetS = "0.5";
#else
inline constexpr const char* kFlightS = "3.0";
inline constexpr const char* kOnsetS = "1.0";
#endif

inline std::string base_scenario() {
  return std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/fault50.yaml";
}

/// Header of a campaign on the paper's fault50 scenario, short flights.
inline std::string campaign_head(const std::string& name = "t") {
  return "name: " + name + "\nbase: " + base_scenario() +
         "\nseed: 3\nset:\n  duration_s: " + kFlightS + "\n  faults.0.t_start_s: " + kOnsetS + "\n";
}

/// 3 losses x 2 winds x 2 seeds = 12 runs.
inline std::string grid_campaign() {
  return campaign_head() +
         "seeds: 2\ngrid:\n  faults.0.loss: [0.0, 0.5, 0.97]\n  wind.dryden.enabled: [false, "
         "true]\n";
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace rotorftc::testing
