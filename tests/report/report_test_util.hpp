#pragma once
// Helpers for the report tests: temporary run directories with analytic logs, and independent
// checks of PNG and SVG files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "rotorftc/report/gnuplot.hpp"

namespace rotorftc::report::testing {

namespace fs = std::filesystem;

constexpr double kDt = 0.01;         // log period (s)
constexpr double kDuration = 4.0;    // log length (s)
constexpr double kFaultOnset = 2.0;  // fault onset (s)
constexpr double kRpmLimit = 6250.0;
constexpr double kThrustLimit = 31.56;
constexpr double kMxyLimit = 1.917;
constexpr double kMzLimit = 0.3266;
constexpr double kRadius = 2.0;     // helix radius (m)
constexpr double kOmegaPath = 0.5;  // helix angular speed (rad/s)
constexpr double kClimb = 0.25;     // climb rate (m/s)

/// A fresh, empty directory under the system temp dir, removed at destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "rotorftc_report_" + tag + "_" + std::to_string(::getpid());
    if (info != nullptr) name += std::string("_") + info->test_suite_name() + "_" + info->name();
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline std::string shortest(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// Analytic signals: a helix flown with a small lag, sinusoidal attitude, rates and rotors.
inline double signal(const std::string& name, double t) {
  const double w = 2.0 * std::numbers::pi * 0.5;  // 0.5 Hz attitude/rate oscillation
  const double lag = 0.1;
  if (name == "t_s") return t;
  if (name == "x_ref_m") return kRadius * std::cos(kOmegaPath * t);
  if (name == "y_ref_m") return kRadius * std::sin(kOmegaPath * t);
  if (name == "z_ref_m") return -1.0 - kClimb * t;
  if (name == "x_m") return kRadius * std::cos(kOmegaPath * (t - lag));
  if (name == "y_m") return kRadius * std::sin(kOmegaPath * (t - lag));
  if (name == "z_m") return -1.0 - kClimb * (t - lag);
  if (name == "vx_mps") return -kRadius * kOmegaPath * std::sin(kOmegaPath * t);
  if (name == "vy_mps") return kRadius * kOmegaPath * std::cos(kOmegaPath * t);
  if (name == "vz_mps") return -kClimb;
  if (name == "phi_rad") return 0.1 * std::sin(w * t);
  if (name == "theta_rad") return 0.05 * std::cos(w * t);
  if (name == "psi_rad") return 0.2 * t;
  if (name == "phi_cmd_rad") return 0.1 * std::sin(w * (t + lag));
  if (name == "theta_cmd_rad") return 0.05 * std::cos(w * (t + lag));
  if (name == "psi_cmd_rad") return 0.2 * (t + lag);
  if (name == "p_radps") return 0.1 * w * std::cos(w * t);
  if (name == "q_radps") return -0.05 * w * std::sin(w * t);
  if (name == "r_radps") return 0.2;
  if (name == "p_cmd_radps") return 0.1 * w * std::cos(w * (t + lag));
  if (name == "q_cmd_radps") return -0.05 * w * std::sin(w * (t + lag));
  if (name == "r_cmd_radps") return 0.2;
  if (name.rfind("omega", 0) == 0 && name.size() >= 6 && name[5] >= '1' && name[5] <= '4') {
    const double i = name[5] - '0';
    const double cmd = name.find("_cmd_") != std::string::npos ? 50.0 : 0.0;
    const double fault_boost = (i == 1.0 && t >= kFaultOnset) ? 1200.0 : 0.0;
    return 4000.0 + 300.0 * std::sin(w * t + i) + cmd + fault_boost;
  }
  if (name == "thrust_N") return 15.0 + std::sin(w * t);
  if (name == "thrust_cmd_N") return 15.0 + std::sin(w * (t + lag));
  if (name == "mx_Nm" || name == "my_Nm") return 0.5 * std::sin(w * t);
  if (name == "mx_cmd_Nm" || name == "my_cmd_Nm") return 0.5 * std::sin(w * (t + lag));
  if (name == "mz_Nm") return 0.05 * std::cos(w * t);
  if (name == "mz_cmd_Nm") return 0.05 * std::cos(w * (t + lag));
  if (name == "fault1") return t >= kFaultOnset ? 0.4 : 0.0;
  if (name == "fault2" || name == "fault3" || name == "fault4") return 0.0;
  if (name.rfind("wind_", 0) == 0) return 0.0;
  if (name.rfind("theta_hat_", 0) == 0)
    return t >= kFaultOnset ? 0.4 * (1.0 - std::exp(-(t - kFaultOnset))) : 0.0;
  if (name.rfind("sigma_hat_", 0) == 0) return 0.01 * std::sin(w * t);
  if (name == "omega_hat_p") return signal("p_radps", t) + 0.001;
  if (name == "omega_hat_q") return signal("q_radps", t) + 0.001;
  if (name == "omega_hat_r") return signal("r_radps", t) + 0.001;
  return 42.0;  // unknown columns
}

inline std::vector<std::string> plant_columns() {
  std::vector<std::string> c = {"t_s",     "x_m",     "y_m",     "z_m",       "vx_mps",
                                "vy_mps",  "vz_mps",  "phi_rad", "theta_rad", "psi_rad",
                                "p_radps", "q_radps", "r_radps"};
  for (int i = 1; i <= 4; ++i) c.push_back("omega" + std::to_string(i) + "_rpm");
  for (int i = 1; i <= 4; ++i) c.push_back("omega" + std::to_string(i) + "_cmd_rpm");
  for (const char* n : {"thrust_N", "mx_Nm", "my_Nm", "mz_Nm", "fault1", "fault2", "fault3",
                        "fault4", "wind_n_mps", "wind_e_mps", "wind_d_mps"}) {
    c.push_back(n);
  }
  return c;
}

inline std::vector<std::string> controller_columns() {
  std::vector<std::string> c = {"x_ref_m",       "y_ref_m",      "z_ref_m",     "phi_cmd_rad",
                                "theta_cmd_rad", "psi_cmd_rad",  "p_cmd_radps", "q_cmd_radps",
                                "r_cmd_radps",   "thrust_cmd_N", "mx_cmd_Nm",   "my_cmd_Nm",
                                "mz_cmd_Nm"};
  for (const char* base : {"theta_hat_", "sigma_hat_", "omega_hat_"}) {
    for (const char* a : {"p", "q", "r"}) c.push_back(std::string(base) + a);
  }
  return c;
}

using Override = std::function<double(const std::string& column, double t)>;

/// Writes dir/log.csv with the given columns, in reverse order (lookups must go by name), plus
/// an unknown column.
inline void write_log(const fs::path& dir, std::vector<std::string> columns,
                      const Override& override_fn = {}) {
  columns.push_back("extra_unknown_column");
  std::reverse(columns.begin(), columns.end());
  std::ofstream out(dir / "log.csv");
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  const int n = static_cast<int>(std::lround(kDuration / kDt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * kDt;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = override_fn ? override_fn(columns[c], t) : signal(columns[c], t);
      out << (c ? "," : "") << shortest(v);
    }
    out << '\n';
  }
}

inline std::vector<std::string> all_columns() {
  auto c = plant_columns();
  const auto more = controller_columns();
  c.insert(c.end(), more.begin(), more.end());
  return c;
}

inline void write_metrics(const fs::path& dir, const std::string& scenario,
                          const std::string& fault_onset_json) {
  std::ofstream out(dir / "metrics.json");
  out << "{\n  \"status\": \"completed\",\n  \"status_time_s\": " << kDuration << ",\n"
      << "  \"fault_onset_s\": " << fault_onset_json << ",\n"
      << "  \"limits\": {\"rotor_speed_max_rpm\": " << kRpmLimit
      << ", \"thrust_max_N\": " << kThrustLimit << ", \"moment_xy_max_Nm\": " << kMxyLimit
      << ", \"moment_z_max_Nm\": " << kMzLimit << "},\n"
      << "  \"scenario\": \"" << scenario << "\",\n"
      << "  \"rms_position_error_m\": 0.1234567,\n"
      << "  \"rotor_speed_max_rpm\": [5200.5, 4300, 4310.25, 4299.75]\n}\n";
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct PngSize {
  bool valid = false;
  std::uint32_t width = 0, height = 0;
};

/// Reads the PNG signature and the IHDR chunk (the first chunk) of a file.
inline PngSize read_png_size(const fs::path& file) {
  const auto bytes = read_text(file);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  PngSize s;
  if (bytes.size() < 33) return s;
  for (int i = 0; i < 8; ++i) {
    if (static_cast<unsigned char>(bytes[i]) != signature[i]) return s;
  }
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  if (be32(8) != 13 || bytes.substr(12, 4) != "IHDR") return s;
  s.width = be32(16);
  s.height = be32(20);
  s.valid = true;
  return s;
}

/// A tiny XML well-formedness check: every element closes in order, one root element named svg.
/// Returns an empty string when well-formed, else what is wrong.
inline std::string svg_problem(const std::string& text) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  int roots = 0;
  std::string root;
  const auto trimmed = text.substr(text.find_first_not_of(" \t\r\n"));
  if (trimmed.rfind("<?xml", 0) != 0 && trimmed.rfind("<svg", 0) != 0)
    return "does not start with <?xml or <svg";
  if (text.find("</svg>") == std::string::npos) return "no </svg>";
  while ((i = text.find('<', i)) != std::string::npos) {
    auto skip_to = [&](const char* end) {
      const auto e = text.find(end, i);
      if (e == std::string::npos) return false;
      i = e + std::char_traits<char>::length(end);
      return true;
    };
    if (text.compare(i, 4, "<!--") == 0) {
      if (!skip_to("-->")) return "unterminated comment";
      continue;
    }
    if (text.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_to("]]>")) return "unterminated CDATA";
      continue;
    }
    if (text.compare(i, 2, "<?") == 0) {
      if (!skip_to("?>")) return "unterminated processing instruction";
      continue;
    }
    if (text.compare(i, 2, "<!") == 0) {
      if (!skip_to(">")) return "unterminated declaration";
      continue;
    }
    // A tag: scan to '>' outside quotes.
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < text.size(); ++j) {
      const char c = text[j];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (j >= text.size()) return "unterminated tag at " + std::to_string(i);
    std::string tag = text.substr(i + 1, j - i - 1);
    i = j + 1;
    const bool closing = !tag.empty() && tag.front() == '/';
    const bool self_closing = !tag.empty() && tag.back() == '/';
    const auto name_start = closing ? 1 : 0;
    const auto name_end = tag.find_first_of(" \t\r\n/", static_cast<std::size_t>(name_start));
    const std::string name = tag.substr(
        name_start, name_end == std::string::npos ? std::string::npos : name_end - name_start);
    if (name.empty()) return "empty tag name";
    if (closing) {
      if (stack.empty() || stack.back() != name) {
        return "</" + name + "> closes " +
               (stack.empty() ? std::string("nothing") : "<" + stack.back() + ">");
      }
      stack.pop_back();
    } else if (!self_closing) {
      if (stack.empty()) {
        ++roots;
        root = name;
      }
      stack.push_back(name);
    } else if (stack.empty()) {
      ++roots;
      root = name;
    }
  }
  if (!stack.empty()) return "<" + stack.back() + "> never closed";
  if (roots != 1 || root != "svg")
    return "expected one root <svg>, got " + std::to_string(roots) + " root(s), " + root;
  return "";
}

/// Parses a CSV file with a header into columns by name (numbers only).
inline std::map<std::string, std::vector<double>> read_numeric_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> cols;
  std::getline(in, line);
  {
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) names.push_back(f);
  }
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string f;
    std::size_t c = 0;
    while (std::getline(s, f, ',')) cols[names.at(c++)].push_back(std::stod(f));
  }
  return cols;
}

inline bool have_gnuplot() { return find_executable(gnuplot_command("")).has_value(); }

}  // namespace rotorftc::report::testing
