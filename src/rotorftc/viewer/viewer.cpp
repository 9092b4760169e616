#include "rotorftc/viewer/viewer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rotorftc/text/format.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/io/yaml_util.hpp"

namespace rotorftc::viewer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using text::InputError;
using text::located;

constexpr const char* kPlaceholder = "__ROTORFTC_FLIGHT_DATA__";
constexpr double kFallbackRadius_m = 0.25;

/// log.csv, by column name.
struct Log {
  std::string path;
  std::vector<std::string> names;
  std::map<std::string, std::size_t, std::less<>> index;
  std::vector<std::vector<double>> cols;                 // only the columns the page needs
  std::map<std::string, std::size_t, std::less<>> kept;  // name -> position in cols
  std::size_t rotors = 0;
  std::size_t rows = 0;
  std::optional<double> truncated_at_s;  // the log ends in non-finite values here

  bool has(std::string_view name) const { return kept.find(name) != kept.end(); }
  const std::vector<double>& col(std::string_view name) const {
    return cols[kept.find(name)->second];
  }
};

/// Columns the page uses, with the quantum they are stored at. Listed in the page's order.
struct Wanted {
  std::string name;
  double scale;
};

bool is_non_finite_word(std::string_view s) {
  s = text::trim(s);
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  std::string low(s);
  std::transform(low.begin(), low.end(), low.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return low == "nan" || low == "inf" || low == "infinity";
}

std::string rotor_col(const char* prefix, std::size_t k, const char* suffix) {
  return prefix + std::to_string(k) + suffix;
}

/// The header of log.csv: column names, their index, the rotor count (omega1..N_rpm, no gap).
void read_log_header(Log& log, std::string_view header) {
  const std::string& path = log.path;
  if (text::trim(header).empty())
    throw InputError(located(path, 1,
                             "empty header line; expected the log.csv column names "
                             "(t_s,x_m,y_m,z_m,...,omega1_rpm,...)"));
  for (std::string_view h : text::split(header, ',')) {
    const std::string name(text::trim(h));
    if (name.empty())
      throw InputError(located(path, 1,
                               "an empty column name in the header; expected names "
                               "separated by commas"));
    if (!log.index.emplace(name, log.names.size()).second)
      throw InputError(located(path, 1, "column '" + name + "' appears twice in the header"));
    log.names.push_back(name);
  }
  for (const char* req :
       {"t_s", "x_m", "y_m", "z_m", "phi_rad", "theta_rad", "psi_rad", "omega1_rpm"})
    if (log.index.find(req) == log.index.end())
      throw InputError(located(path, 1,
                               std::string("no column '") + req +
                                   "' in the header; expected the columns of a rotorftc "
                                   "log (t_s, x_m, y_m, z_m, phi_rad, theta_rad, psi_rad, "
                                   "omega1_rpm..omegaN_rpm, ...)"));
  while (log.index.count(rotor_col("omega", log.rotors + 1, "_rpm"))) ++log.rotors;
  for (const auto& name : log.names) {
    // A rotor speed column past a gap (omega6_rpm without omega5_rpm) is a broken header.
    if (name.rfind("omega", 0) == 0 && name.size() > 9 &&
        name.compare(name.size() - 4, 4, "_rpm") == 0 && name.find("_cmd") == std::string::npos) {
      const std::string digits = name.substr(5, name.size() - 9);
      unsigned long rotor = 0;
      if (!digits.empty() &&
          std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
          (!text::parse_integer(digits, &rotor) || rotor > log.rotors))
        throw InputError(located(path, 1,
                                 "column '" + name + "' without omega" +
                                     std::to_string(log.rotors + 1) +
                                     "_rpm; expected rotor speed columns omega1_rpm.."
                                     "omegaN_rpm with no gap"));
    }
  }
}

/// The columns the page uses, in its order, with the quantum each is stored at.
std::vector<Wanted> wanted_columns(const Log& log) {
  std::vector<Wanted> wanted = {{"t_s", 1e-4},    {"x_m", 1e-4},     {"y_m", 1e-4},
                                {"z_m", 1e-4},    {"phi_rad", 1e-5}, {"theta_rad", 1e-5},
                                {"psi_rad", 1e-5}};
  if (log.index.count("qw") && log.index.count("qx") && log.index.count("qy") &&
      log.index.count("qz"))
    for (const char* q : {"qw", "qx", "qy", "qz"}) wanted.push_back({q, 1e-5});
  for (std::size_t k = 1; k <= log.rotors; ++k)
    wanted.push_back({rotor_col("omega", k, "_rpm"), 0.1});
  for (std::size_t k = 1; k <= log.rotors; ++k) wanted.push_back({rotor_col("fault", k, ""), 1e-4});
  for (std::size_t k = 1; k <= log.rotors; ++k)
    wanted.push_back({rotor_col("eff_hat", k, ""), 1e-4});
  for (const char* c : {"thrust_N"}) wanted.push_back({c, 1e-3});
  for (const char* c : {"x_ref_m", "y_ref_m", "z_ref_m"}) wanted.push_back({c, 1e-4});
  for (const char* c : {"phi_cmd_rad", "theta_cmd_rad", "psi_cmd_rad"}) wanted.push_back({c, 1e-5});
  wanted.push_back({"ftc_mode", 1.0});
  return wanted;
}

/// One data row's kept columns into `row`; false when a value is a non-finite word (a diverged
/// flight's last rows), a throw when it is not a number.
bool read_log_row(const Log& log, const std::vector<std::size_t>& src,
                  const std::vector<std::string_view>& f, long lineno, std::vector<double>* row) {
  bool finite = true;
  for (std::size_t c = 0; c < src.size(); ++c) {
    if (text::parse_finite_double(f[src[c]], &(*row)[c])) continue;
    if (is_non_finite_word(f[src[c]])) {
      finite = false;
      continue;
    }
    throw InputError(located(log.path, lineno,
                             "column '" + log.names[src[c]] + "' = '" +
                                 std::string(text::trim(f[src[c]])) + "': expected a number"));
  }
  return finite;
}

void read_log_rows(Log& log, const std::vector<std::string_view>& lines,
                   const std::vector<std::size_t>& src) {
  const std::string& path = log.path;
  const std::size_t t_col = log.kept.at("t_s");
  double t_prev = -INFINITY;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const std::string_view line = text::trim(lines[li]);
    const long lineno = static_cast<long>(li + 1);
    if (line.empty()) continue;
    const std::vector<std::string_view> f = text::split(line, ',');
    if (f.size() != log.names.size())
      throw InputError(located(path, lineno,
                               std::to_string(f.size()) + " fields, expected " +
                                   std::to_string(log.names.size()) + " (one per header column)"));
    std::vector<double> row(src.size());
    if (!read_log_row(log, src, f, lineno, &row)) {
      // A diverged flight's last rows: the page ends at the last finite one.
      log.truncated_at_s = row[t_col];
      break;
    }
    if (row[t_col] < t_prev)
      throw InputError(located(path, lineno,
                               "t_s = " + std::string(text::trim(f[src[t_col]])) + " after t_s = " +
                                   std::to_string(t_prev) + ": expected non-decreasing times"));
    t_prev = row[t_col];
    for (std::size_t c = 0; c < src.size(); ++c) log.cols[c].push_back(row[c]);
    ++log.rows;
  }
  if (log.rows == 0)
    throw InputError(located(path, 2,
                             "no data rows (with finite values); expected at least one "
                             "row after the header"));
}

Log read_log(const std::string& path) {
  Log log;
  log.path = path;
  const std::string text = text::read_text_file(path, text::kMaxCsvBytes);
  const std::vector<std::string_view> lines = text::split(text, '\n');
  read_log_header(log, lines.empty() ? std::string_view() : lines[0]);
  std::vector<std::size_t> src;  // header position of each kept column
  for (const auto& w : wanted_columns(log)) {
    const auto it = log.index.find(w.name);
    if (it == log.index.end()) continue;
    log.kept.emplace(w.name, src.size());
    src.push_back(it->second);
  }
  log.cols.resize(src.size());
  read_log_rows(log, lines, src);
  return log;
}

YAML::Node unwrap(const YAML::Node& n) {
  if (n.IsMap() && n["value"]) return n["value"];
  return n;
}

struct Layout {
  json rotors = json::array();
  std::optional<double> rpm_min, rpm_max;
  std::string name;
  bool from_file = false;
};

Layout read_vehicle(const std::string& path, std::size_t rotors_in_log) {
  Layout l;
  const YAML::Node root = io::load_yaml_file(path);
  const YAML::Node rotors_key = root["rotors"];
  if (!rotors_key)
    throw InputError(
        located(path, 0, "no 'rotors' key; expected the rotors block of the vehicle format"));
  const YAML::Node rotors = unwrap(rotors_key);
  if (!rotors.IsSequence() || rotors.size() == 0)
    io::fail_at(rotors, path, "rotors",
                "a list of 1..8 rotors {position_m: [x, y, z], spin: ccw|cw}");
  if (rotors.size() != rotors_in_log)
    throw InputError(located(path, io::line_of(rotors),
                             "rotors: " + std::to_string(rotors.size()) + " rotors, expected " +
                                 std::to_string(rotors_in_log) +
                                 " as log.csv has omega1_rpm..omega" +
                                 std::to_string(rotors_in_log) + "_rpm"));
  for (std::size_t k = 0; k < rotors.size(); ++k) {
    const YAML::Node r = rotors[k];
    const std::string key = "rotors[" + std::to_string(k) + "]";
    if (!r.IsMap()) io::fail_at(r, path, key, "{position_m: [x, y, z], spin: ccw|cw}");
    const Vec3 p = io::read_vec3(r["position_m"], path, key + ".position_m");
    std::string spin = "ccw";
    if (r["spin"]) {
      spin = io::read_string(r["spin"], path, key + ".spin");
      if (spin != "ccw" && spin != "cw") io::fail_at(r["spin"], path, key + ".spin", "ccw or cw");
    }
    l.rotors.push_back({{"position_m", {p.x(), p.y(), p.z()}}, {"spin", spin}});
  }
  if (root["rotor_speed_min_rpm"])
    l.rpm_min = io::read_double(unwrap(root["rotor_speed_min_rpm"]), path, "rotor_speed_min_rpm");
  if (root["rotor_speed_max_rpm"])
    l.rpm_max = io::read_double(unwrap(root["rotor_speed_max_rpm"]), path, "rotor_speed_max_rpm");
  if (root["name"]) l.name = io::read_string(unwrap(root["name"]), path, "name");
  l.from_file = true;
  return l;
}

/// No vehicle.yaml: N rotors on a 0.25 m circle. Four rotors get the project's "+" numbering
/// (1 right, 2 left, 3 front, 4 rear; 1-2 ccw, 3-4 cw), the default vehicle of older run dirs;
/// any other N starts at the front and goes clockwise seen from above, spins alternating.
Layout fallback_layout(std::size_t n) {
  Layout l;
  const double r = kFallbackRadius_m;
  if (n == 4) {
    const double xy[4][2] = {{0.0, r}, {0.0, -r}, {r, 0.0}, {-r, 0.0}};
    const char* spin[4] = {"ccw", "ccw", "cw", "cw"};
    for (std::size_t k = 0; k < 4; ++k)
      l.rotors.push_back({{"position_m", {xy[k][0], xy[k][1], 0.0}}, {"spin", spin[k]}});
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      l.rotors.push_back({{"position_m", {r * std::cos(a), r * std::sin(a), 0.0}},
                          {"spin", k % 2 == 0 ? "ccw" : "cw"}});
    }
  }
  return l;
}

json read_json_file(const std::string& path) {
  const std::string text = text::read_text_file(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(located(path, 0, std::string("not valid JSON (") + e.what() + ")"));
  }
}

std::optional<double> json_number(const json& j, const char* key, const std::string& path) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return std::nullopt;
  if (!j[key].is_number() || !std::isfinite(j[key].get<double>()))
    throw InputError(
        located(path, 0, std::string(key) + " = " + j[key].dump() + ": expected a number or null"));
  return j[key].get<double>();
}

struct Event {
  double t_s;
  std::string kind;
  std::string detail;
};

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> out;
  const std::string text = text::read_text_file(path, text::kMaxCsvBytes);
  const auto lines = text::split(text, '\n');
  const auto header = text::split(lines[0], ',');
  if (header.size() < 2 || text::trim(header[0]) != "t_s" || text::trim(header[1]) != "kind")
    throw InputError(located(
        path, 1, "header '" + std::string(text::trim(lines[0])) + "': expected t_s,kind,detail"));
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const std::string_view line = text::trim(lines[li]);
    if (line.empty()) continue;
    const long lineno = static_cast<long>(li + 1);
    const auto c1 = line.find(',');
    if (c1 == std::string_view::npos)
      throw InputError(
          located(path, lineno, "'" + std::string(line) + "': expected t_s,kind,detail"));
    const auto c2 = line.find(',', c1 + 1);
    Event e{};
    if (!text::parse_finite_double(line.substr(0, c1), &e.t_s))
      throw InputError(located(
          path, lineno,
          "t_s = '" + std::string(text::trim(line.substr(0, c1))) + "': expected a time in s"));
    e.kind = std::string(text::trim(
        line.substr(c1 + 1, c2 == std::string_view::npos ? std::string_view::npos : c2 - c1 - 1)));
    if (e.kind.empty())
      throw InputError(
          located(path, lineno, "empty kind: expected e.g. fault_detected, mode_switch"));
    if (c2 != std::string_view::npos) e.detail = std::string(text::trim(line.substr(c2 + 1)));
    out.push_back(std::move(e));
  }
  return out;
}

/// Integers, delta-coded: value[i] = scale * (v[0] + ... + v[i]). Compact and exact.
json encode_column(const std::vector<double>& v, const std::vector<std::size_t>& rows,
                   double scale) {
  json arr = json::array();
  std::int64_t prev = 0;
  for (std::size_t i : rows) {
    const auto q = static_cast<std::int64_t>(std::llround(v[i] / scale));
    arr.push_back(q - prev);
    prev = q;
  }
  return {{"scale", scale}, {"v", std::move(arr)}};
}

std::string fmt(double v, int decimals) { return text::fixed_text(v, decimals); }

fs::path checked_run_dir(const std::string& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    throw InputError(located(run_dir, 0,
                             fs::exists(run_dir, ec)
                                 ? "is not a directory; expected a run directory (with log.csv)"
                                 : "no such directory; expected a run directory written by "
                                   "rotorftc run or replay (with log.csv)"));
  const fs::path dir(run_dir);
  if (!fs::exists(dir / "log.csv", ec))
    throw InputError(located((dir / "log.csv").string(), 0,
                             "no such file; expected the flight log of the run "
                             "directory (written when the log rate is > 0)"));
  return dir;
}

/// vehicle.yaml's rotors, or a drawn layout (with a note) when the run directory has none.
Layout run_layout(const fs::path& dir, std::size_t rotors, std::vector<std::string>& notes) {
  std::error_code ec;
  const std::string vehicle_path = (dir / "vehicle.yaml").string();
  if (fs::exists(vehicle_path, ec)) return read_vehicle(vehicle_path, rotors);
  notes.push_back(rotors == 4
                      ? "no vehicle.yaml in the run directory: rotors drawn in the \"+\" layout "
                        "(1 right, 2 left, 3 front, 4 rear) on a 0.25 m circle"
                      : "no vehicle.yaml in the run directory: " + std::to_string(rotors) +
                            " rotors drawn evenly on a 0.25 m circle, rotor 1 at the front");
  return fallback_layout(rotors);
}

/// metrics.json (run) or summary.json (replay), with what kind of run wrote it and its status.
struct RunMetrics {
  json j = json::object();
  std::string path;
  std::string source_kind = "log";
  std::string status;
};

RunMetrics run_metrics(const fs::path& dir, std::vector<std::string>& notes) {
  std::error_code ec;
  RunMetrics m;
  for (const char* name : {"metrics.json", "summary.json"}) {
    const std::string p = (dir / name).string();
    if (fs::exists(p, ec)) {
      m.j = read_json_file(p);
      m.path = p;
      break;
    }
  }
  if (!m.j.is_object()) throw InputError(located(m.path, 0, "expected a JSON object"));
  if (m.j.contains("command") && m.j["command"].is_string())
    m.source_kind = m.j["command"].get<std::string>();
  else if (fs::path(m.path).filename() == "metrics.json")
    m.source_kind = "run";
  if (m.path.empty())
    notes.push_back("no metrics.json or summary.json: fault onset taken from the log");
  if (m.j.contains("status") && m.j["status"].is_string())
    m.status = m.j["status"].get<std::string>();
  return m;
}

/// Which rotors fail and by how much (the largest loss in the log), and when the first loss is.
std::string fault_detail(const Log& log, std::optional<double>* first_loss_t) {
  std::string detail;
  for (std::size_t k = 1; k <= log.rotors; ++k) {
    const std::string name = rotor_col("fault", k, "");
    if (!log.has(name)) continue;
    const auto& f = log.col(name);
    const double worst = *std::max_element(f.begin(), f.end());
    if (worst <= 0.0) continue;
    if (!detail.empty()) detail += ", ";
    detail += "rotor " + std::to_string(k) + " up to " + fmt(100.0 * worst, 0) + "% loss";
    for (std::size_t i = 0; i < log.rows; ++i)
      if (f[i] > 0.0) {
        const double t = log.col("t_s")[i];
        if (!*first_loss_t || t < **first_loss_t) *first_loss_t = t;
        break;
      }
  }
  return detail;
}

/// Events: events.csv's, then what the metrics and the log say when the file does not.
std::vector<Event> run_events(const fs::path& dir, const Log& log, const RunMetrics& m) {
  std::error_code ec;
  std::vector<Event> events;
  const std::string events_path = (dir / "events.csv").string();
  if (fs::exists(events_path, ec)) events = read_events(events_path);
  const auto has_kind = [&](const char* k) {
    return std::any_of(events.begin(), events.end(), [&](const Event& e) { return e.kind == k; });
  };
  std::optional<double> onset = json_number(m.j, "fault_onset_s", m.path);
  std::optional<double> first_loss_t;
  const std::string detail = fault_detail(log, &first_loss_t);
  if (!onset && !m.j.contains("fault_onset_s")) onset = first_loss_t;
  if (onset && !has_kind("fault_onset")) events.push_back({*onset, "fault_onset", detail});
  const std::optional<double> delay = json_number(m.j, "detection_delay_s", m.path);
  if (onset && delay && !has_kind("fault_detected")) {
    std::string who;
    if (m.j.contains("detected_rotor") && m.j["detected_rotor"].is_number_integer())
      who = "rotor " + std::to_string(m.j["detected_rotor"].get<long>());
    events.push_back({*onset + *delay, "fault_detected", who});
  }
  if (log.has("ftc_mode") && !has_kind("mode_switch")) {
    const auto& mode = log.col("ftc_mode");
    for (std::size_t i = 1; i < log.rows; ++i)
      if (mode[i] != mode[i - 1])
        events.push_back({log.col("t_s")[i], "mode_switch",
                          "mode " + fmt(mode[i - 1], 0) + " -> " + fmt(mode[i], 0)});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  return events;
}

/// Rows to embed: all of them up to kMaxEmbeddedRows, else every stride-th (and the last).
std::vector<std::size_t> embedded_rows(const Log& log, std::vector<std::string>& notes) {
  std::vector<std::size_t> rows;
  const std::size_t stride = (log.rows + kMaxEmbeddedRows - 1) / kMaxEmbeddedRows;
  for (std::size_t i = 0; i < log.rows; i += stride) rows.push_back(i);
  if ((log.rows - 1) % stride != 0) rows.push_back(log.rows - 1);
  if (stride > 1)
    notes.push_back(std::to_string(log.rows) + " log rows thinned to " +
                    std::to_string(rows.size()) + " (every " + std::to_string(stride) + "th)");
  if (log.truncated_at_s)
    notes.push_back("the log ends in non-finite values at t = " + fmt(*log.truncated_at_s, 3) +
                    " s; shown up to the last finite row");
  return rows;
}

/// Colour scale of the rotors: the vehicle's speed range, else the log's.
std::pair<double, double> rpm_range(const Log& log, const Layout& layout, const RunMetrics& m) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 1; k <= log.rotors; ++k)
    for (double v : log.col(rotor_col("omega", k, "_rpm"))) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (layout.rpm_min) lo = *layout.rpm_min;
  if (layout.rpm_max)
    hi = *layout.rpm_max;
  else if (m.j.contains("limits") && m.j["limits"].is_object())
    if (const auto top = json_number(m.j["limits"], "rotor_speed_max_rpm", m.path)) hi = *top;
  if (!(hi > lo)) hi = lo + 1.0;
  return {lo, hi};
}

std::string run_name(const fs::path& dir) {
  const fs::path abs = fs::absolute(dir).lexically_normal();
  return abs.filename().empty() ? abs.parent_path().filename().string() : abs.filename().string();
}

/// The kept log columns, delta-coded at their quantum, on the embedded rows.
json embedded_columns(const Log& log, const std::vector<std::size_t>& rows) {
  json columns = json::object();
  for (const auto& [name, pos] : log.kept) {
    (void)pos;
    double scale = 1e-4;
    if (name.find("_rad") != std::string::npos || (name.size() == 2 && name[0] == 'q'))
      scale = 1e-5;
    else if (name.find("_rpm") != std::string::npos)
      scale = 0.1;
    else if (name == "thrust_N")
      scale = 1e-3;
    else if (name == "ftc_mode")
      scale = 1.0;
    columns[name] = encode_column(log.col(name), rows, scale);
  }
  return columns;
}

}  // namespace

json flight_data(const std::string& run_dir) {
  const fs::path dir = checked_run_dir(run_dir);
  const Log log = read_log((dir / "log.csv").string());
  std::vector<std::string> notes;
  const Layout layout = run_layout(dir, log.rotors, notes);
  const RunMetrics metrics = run_metrics(dir, notes);
  const std::vector<Event> events = run_events(dir, log, metrics);
  const std::vector<std::size_t> rows = embedded_rows(log, notes);
  const auto [lo, hi] = rpm_range(log, layout, metrics);

  json jevents = json::array();
  for (const auto& e : events)
    jevents.push_back({{"t_s", e.t_s}, {"kind", e.kind}, {"detail", e.detail}});
  json meta = {
      {"run_name", run_name(dir)},
      {"source_kind", metrics.source_kind},
      {"status", metrics.status},
      {"rotor_count", log.rotors},
      {"rotors", layout.rotors},
      {"layout_from_file", layout.from_file},
      {"vehicle_name", layout.name},
      {"rpm_min", lo},
      {"rpm_max", hi},
      {"log_rows", log.rows},
      {"embedded_rows", rows.size()},
      {"events", jevents},
      {"notes", notes},
  };
  return {{"format", "rotorftc-view-1"},
          {"meta", std::move(meta)},
          {"columns", embedded_columns(log, rows)}};
}

std::string render_page(const json& data) {
  const std::string& tpl = view_template();
  const auto at = tpl.find(kPlaceholder);
  if (at == std::string::npos)
    throw std::logic_error("viewer template without its data placeholder");
  // ASCII-only JSON with every '<' (only ever inside strings) written \u003c, so no text from a
  // file can close or re-open a <script> element.
  const std::string text = data.dump(-1, ' ', true, json::error_handler_t::replace);
  std::string safe;
  safe.reserve(text.size() + 16);
  for (char c : text) {
    if (c == '<')
      safe += "\\u003c";
    else
      safe += c;
  }
  std::string page;
  page.reserve(tpl.size() + safe.size());
  page.append(tpl, 0, at);
  page += safe;
  page.append(tpl, at + std::string_view(kPlaceholder).size(), std::string::npos);
  return page;
}

std::string write_view(const std::string& run_dir, const std::string& out_file) {
  const std::string page = render_page(flight_data(run_dir));
  const std::string out = out_file.empty() ? (fs::path(run_dir) / "view.html").string() : out_file;
  text::write_text_file_atomic(out, page);  // a failure to write is an text::IoError (exit 4)
  return out;
}

}  // namespace rotorftc::viewer
