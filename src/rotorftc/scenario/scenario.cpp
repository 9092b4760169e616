#include "rotorftc/scenario/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/format.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/keys.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::scenario {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOverrides = "vehicle_overrides.";
constexpr const char* kDocsHint = "see docs/scenarios.md for every key";

std::string flow_text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

/// Loads the vehicle file (or the built-in S500) and applies the recorded overrides again.
void reload_vehicle(Scenario& s) {
  s.vehicle =
      s.vehicle_file.empty() ? model::VehicleParams{} : io::load_vehicle_file(s.vehicle_file);
  const auto& table = scenario_keys();
  for (const auto& [key, text] : s.vehicle_override_log) {
    int index = -1;
    const auto* f = table.find(key, &index);
    const auto* l = table.find_list(key);
    const YAML::Node n = io::load_yaml_string(text, key);
    const io::Origin o =
        s.origins.count(key) ? s.origins.at(key) : io::Origin{"vehicle_overrides", 0};
    if (l != nullptr) {
      io::SchemaApplier<Scenario>(table, s, o.file).value(key, n, YAML::Node());
    } else if (f != nullptr) {
      if (index >= 0) {
        const auto& list = table.lists[f->list];
        if (static_cast<std::size_t>(index) >= list.size(s))
          throw text::InputError(o.where() + ": " + key + ": item " + std::to_string(index) +
                                 " does not exist for vehicle '" + s.vehicle.name + "' (" +
                                 std::to_string(list.size(s)) + " items)");
      }
      io::set_field(*f, s, index, n, key, o);
    }
  }
}

/// Applies YAML to a scenario: vehicle files are loaded as soon as `vehicle` is set (relative
/// to `base_dir`), and vehicle overrides are recorded so that a later vehicle file keeps them.
void apply_yaml(Scenario& s, const std::string& file, const fs::path& base_dir,
                const std::function<void(io::SchemaApplier<Scenario>&)>& body) {
  auto on_set = [&s, base_dir](const std::string& key, const YAML::Node& n, const io::Origin&) {
    if (key == "vehicle") {
      if (!s.vehicle_file.empty() && fs::path(s.vehicle_file).is_relative())
        s.vehicle_file = (base_dir / s.vehicle_file).lexically_normal().string();
      reload_vehicle(s);
    } else if (key.rfind(kOverrides, 0) == 0) {
      // A list (rotors) replaces earlier entries of its items; a value replaces its own.
      auto& log = s.vehicle_override_log;
      for (auto it = log.begin(); it != log.end();)
        it = it->first == key || it->first.rfind(key + ".", 0) == 0 ? log.erase(it) : it + 1;
      log.emplace_back(key, flow_text(n));
    }
  };
  io::SchemaApplier<Scenario> a(scenario_keys(), s, file, &s.origins, kDocsHint, on_set);
  body(a);
}

/// `uncertainty.<key> = value` (true / model) is no longer a key: the message gives the
/// model_error key (the controller's model / the truth) and value with the same ratio.
[[noreturn]] void refuse_uncertainty(const std::string& where, const std::string& key,
                                     const YAML::Node& n) {
  const std::string name = key.substr(std::string("uncertainty.").size());
  std::string text = n.IsScalar() ? n.Scalar() : flow_text(n);
  std::string instead = "model_error." + name + " = 1 / " + text;
  double v = 0.0;
  if (n.IsScalar() && text::parse_finite_double(text, &v) && v > 0)
    instead = "model_error." + name + " = " + param::format_number(1.0 / v);
  throw text::InputError(where + ": " + key + " = " + text +
                         ": no longer a key (it scaled the plant: true / the controller's model); "
                         "model error is stated as the controller's model / the truth: " +
                         instead + " (the plant then stays the vehicle's)");
}

/// Refuses an `uncertainty` block (or its keys) in a YAML mapping.
void check_no_uncertainty(const YAML::Node& root, const std::string& file) {
  const YAML::Node u = root.IsMap() ? root["uncertainty"] : YAML::Node();
  if (!u.IsDefined()) return;
  const auto where = [&](const YAML::Node& n) {
    return io::Origin{file, n.Mark().line + 1}.where();
  };
  if (u.IsMap())
    for (const auto& kv : u)
      refuse_uncertainty(where(kv.first), "uncertainty." + kv.first.Scalar(), kv.second);
  throw text::InputError(where(u) +
                         ": uncertainty: no longer a key; model error is stated as the "
                         "controller's model / the truth with model_error.* (docs/scenarios.md)");
}

/// `sensors.measured_rotor_speed` is no longer a key: the message names the telemetry keys.
[[noreturn]] void refuse_measured_rotor_speed(const std::string& where, const YAML::Node& n) {
  const std::string text = n.IsScalar() ? n.Scalar() : flow_text(n);
  throw text::InputError(
      where + ": sensors.measured_rotor_speed = " + text +
      ": no longer a key; rotor-speed telemetry is a sensor with its rate, delay and noise: "
      "sensors.rotor_speed.rate_hz (Hz; 0: none, the default; at or above the control rate, "
      "e.g. 500: every control step, as measured_rotor_speed: true did), "
      "sensors.rotor_speed.delay_s (s) and sensors.rotor_speed.noise_rpm (rpm); docs/sensing.md");
}

/// Refuses sensors.measured_rotor_speed in a YAML mapping (nested or dotted).
void check_no_measured_rotor_speed(const YAML::Node& root, const std::string& file) {
  if (!root.IsMap()) return;
  const auto where = [&](const YAML::Node& n) {
    return io::Origin{file, n.Mark().line + 1}.where();
  };
  const YAML::Node dotted = root["sensors.measured_rotor_speed"];
  if (dotted.IsDefined()) refuse_measured_rotor_speed(where(dotted), dotted);
  const YAML::Node sensors = root["sensors"];
  if (sensors.IsDefined() && sensors.IsMap() && sensors["measured_rotor_speed"].IsDefined())
    refuse_measured_rotor_speed(where(sensors["measured_rotor_speed"]),
                                sensors["measured_rotor_speed"]);
}

void load_into(Scenario& s, const std::string& path, int depth, std::set<std::string>& chain) {
  if (depth > 8) throw text::InputError(path + ": base: more than 8 levels of inheritance");
  std::error_code ec;
  const std::string canon = fs::weakly_canonical(path, ec).string();
  if (chain.count(canon)) throw text::InputError(path + ": base: inheritance loop");
  chain.insert(canon);
  const YAML::Node root = io::load_yaml_file(path);
  const fs::path dir = fs::path(path).parent_path();
  if (root["base"]) {
    const std::string base = io::read_string(root["base"], path, "base");
    const fs::path bp = fs::path(base).is_relative() ? dir / base : fs::path(base);
    load_into(s, bp.string(), depth + 1, chain);
  }
  check_no_uncertainty(root, path);
  check_no_measured_rotor_speed(root, path);
  apply_yaml(s, path, dir, [&](io::SchemaApplier<Scenario>& a) { a.map("", root, {"base"}); });
}

/// The origin of `key` (or of its nearest parent that has one), else `fallback`.
std::string where(const Scenario& s, std::string key, const std::string& fallback) {
  while (!key.empty()) {
    if (auto it = s.origins.find(key); it != s.origins.end()) return it->second.where();
    const auto dot = key.find_last_of('.');
    if (dot == std::string::npos) break;
    key.resize(dot);
  }
  return fallback;
}

/// Runs a validate() whose messages start with a key below `prefix`; rethrows as InputError
/// "where the key was set: prefix + message".
void checked(const Scenario& s, const std::string& prefix, const std::string& origin,
             const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    const std::string msg = prefix + e.what();
    throw text::InputError(where(s, msg.substr(0, msg.find_first_of(" [")), origin) + ": " + msg);
  }
}

/// The sensor chain against the control rate: an IMU no faster than the control steps it is
/// read at, delays the delay lines hold.
void validate_sensors(const Scenario& s, const std::string& origin) {
  const double control_hz = s.controller.rate_hz;
  const auto fail = [&](const std::string& key, double v, const std::string& expected) {
    throw text::InputError(where(s, key, origin) + ": " + key + " = " + param::format_number(v) +
                           ": expected " + expected);
  };
  if (s.imu.rate_hz > control_hz * (1.0 + 1e-9))
    fail("sensors.imu.rate_hz", s.imu.rate_hz,
         "at most the control rate, controller.rate_hz = " + param::format_number(control_hz) +
             " Hz (the IMU is read at control steps), or 0 (every control step)");
  const double imu_hz = s.imu.rate_hz > 0.0 ? s.imu.rate_hz : control_hz;
  if (s.imu.delay_s * imu_hz > 500.0)
    fail("sensors.imu.delay_s", s.imu.delay_s, "at most 500 IMU samples of delay");
  if (s.rotor_speed.delay_s * std::min(s.rotor_speed.rate_hz, control_hz) > 500.0)
    fail("sensors.rotor_speed.delay_s", s.rotor_speed.delay_s,
         "at most 500 telemetry samples of delay");
  const sensors::PositionFixParams fix = s.position_fix.resolved();
  if (s.position_fix.fitted() && fix.delay_s * std::min(fix.rate_hz, control_hz) > 500.0)
    fail("sensors.position.delay_s", fix.delay_s, "at most 500 fixes of delay");
  if (s.actuator_delay_s * control_hz > 250.0 + 1e-6)
    fail("actuator.delay_s", s.actuator_delay_s, "at most 250 control periods");
}

}  // namespace

int Scenario::control_decimation() const {
  return static_cast<int>(std::lround(1.0 / (controller.rate_hz * dt_s)));
}

void Scenario::validate(const std::string& origin) const {
  checked(*this, "", origin, [&] { param::check_fields(*this); });
  checked(*this, kOverrides, origin, [&] { vehicle.validate(); });
  const double ratio = 1.0 / (controller.rate_hz * dt_s);
  if (std::fabs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1)
    throw text::InputError(
        where(*this, "controller.rate_hz", origin) +
        ": controller.rate_hz = " + param::format_number(controller.rate_hz) +
        " with sim.dt_s = " + param::format_number(dt_s) +
        ": expected a controller period that is a whole number of physics steps");
  sim::SimConfig cfg;
  cfg.dt_s = dt_s;
  cfg.duration_s = duration_s;
  cfg.control_decimation = control_decimation();
  cfg.crash_altitude_m = crash_altitude_m;
  checked(*this, "sim.", origin, [&] { cfg.validate(); });
  if (cfg.num_steps() < cfg.control_decimation)  // no controller step: nothing flown to report
    throw text::InputError(where(*this, "duration_s", origin) +
                           ": duration_s = " + text::shortest_text(duration_s) +
                           " s: too short for one controller step; expected at least one "
                           "controller period, " +
                           text::shortest_text(controller.dt_s()) +
                           " s (controller.rate_hz = " + text::shortest_text(controller.rate_hz) +
                           " Hz, sim.dt_s = " + text::shortest_text(dt_s) + " s)");
  checked(*this, "controller.", origin, [&] { controller.validate(); });
  if (controller_type == "ftc_indi")
    checked(*this, "controller.ftc.", origin, [&] {
      control::ftc::FtcIndiParams p = ftc;
      p.rate_hz = controller.rate_hz;
      p.validate();
    });
  if (controller_type == "ndi")
    checked(*this, "controller.ndi.", origin, [&] { ndi.validate(controller.dt_s()); });
  if (controller_type == "pid")
    checked(*this, "controller.pid.", origin, [&] { pid.validate(controller.dt_s()); });
  // Per-rotor items checked against the vehicle: faults and model_error.rotors.
  const std::string n_rotors = std::to_string(vehicle.n_rotors());
  const std::string has_rotors = " (vehicle '" + vehicle.name + "' has " + n_rotors + " rotors)";
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const std::string prefix = "faults." + std::to_string(i) + ".";
    checked(*this, prefix, origin, [&] { faults[i].validate(); });
    if (faults[i].on_rotor() && faults[i].rotor >= vehicle.n_rotors())
      throw text::InputError(where(*this, prefix + "rotor", origin) + ": " + prefix +
                             "rotor = " + std::to_string(faults[i].rotor + 1) +
                             ": expected a rotor number from 1 to " + n_rotors + has_rotors);
  }
  if (model_error.rotors.size() > static_cast<std::size_t>(vehicle.n_rotors()))
    throw text::InputError(
        where(*this, "model_error.rotors." + std::to_string(model_error.rotors.size() - 1),
              origin) +
        ": model_error.rotors = " + std::to_string(model_error.rotors.size()) +
        " items: expected at most one per rotor, " + n_rotors + has_rotors);
  validate_sensors(*this, origin);
  checked(*this, "wind.", origin, [&] { wind.validate(); });
  checked(*this, "trajectory.waypoints.", origin, [&] {
    if (trajectory.type == TrajectoryType::kWaypoints) trajectory.waypoints.validate();
  });
}

void apply_override(Scenario& s, const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw text::InputError(origin + " '" + assignment +
                           "': expected key.path=value, e.g. duration_s=60");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::string from = origin + " " + assignment;
  const YAML::Node n = io::load_yaml_string(text.empty() ? "''" : text, from);
  if (path.rfind("uncertainty.", 0) == 0) refuse_uncertainty(from, path, n);
  if (path == "sensors.measured_rotor_speed") refuse_measured_rotor_speed(from, n);
  if (path == "sensors") {
    YAML::Node root;
    root["sensors"] = n;
    check_no_measured_rotor_speed(root, from);
  }
  if (path == "uncertainty") {
    YAML::Node root;
    root["uncertainty"] = n;
    check_no_uncertainty(root, from);
  }
  apply_yaml(s, from, fs::current_path(),
             [&](io::SchemaApplier<Scenario>& a) { a.value(path, n, YAML::Node()); });
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s;
  std::set<std::string> chain;
  load_into(s, path, 0, chain);
  for (const auto& o : overrides) apply_override(s, o, "--set");
  s.validate(path);
  return s;
}

Scenario default_scenario(const std::vector<std::string>& overrides) {
  Scenario s;
  for (const auto& o : overrides) apply_override(s, o, "--set");
  s.validate("(defaults)");
  return s;
}

std::string to_yaml(const Scenario& s) {
  Scenario out = s;
  out.vehicle_file.clear();  // held by value under vehicle_overrides
  const YAML::Node root = io::to_yaml_tree(scenario_keys(), out);
  YAML::Emitter e;
  e << root;
  std::string head =
      "# Fully resolved scenario written by rotorftc: rerun with `rotorftc run scenario.yaml`.\n"
      "# The vehicle ('" +
      s.vehicle.name + "') is held by value under vehicle_overrides.\n";
  return head + e.c_str() + "\n";
}

}  // namespace rotorftc::scenario
