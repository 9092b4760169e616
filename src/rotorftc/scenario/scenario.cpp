#include "rotorftc/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

#include "rotorftc/io/error.hpp"
#include "rotorftc/io/text_file.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/scenario/keys.hpp"

namespace rotorftc::scenario {
namespace {

namespace fs = std::filesystem;

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& path) {
  std::string best;
  std::size_t best_d = 1000;
  auto consider = [&](const std::string& k) {
    const std::size_t d = edit_distance(path, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  };
  for (const auto& k : scenario_keys()) consider(k.path);
  for (const auto& l : scenario_lists()) consider(l.path);
  if (best_d <= std::max<std::size_t>(3, path.size() / 4)) return "; did you mean '" + best + "'?";
  return "; see docs/scenarios.md for every key";
}

const ListSpec* find_list(const std::string& path) {
  for (const auto& l : scenario_lists())
    if (l.path == path) return &l;
  return nullptr;
}

void resize_list(Scenario& s, const std::string& list, std::size_t n) {
  if (list == "faults") s.faults.resize(n);
  else s.trajectory.waypoints.waypoints.resize(n);
}

std::size_t list_size(const Scenario& s, const std::string& list) {
  return list == "faults" ? s.faults.size() : s.trajectory.waypoints.waypoints.size();
}

struct Applier {
  Scenario& s;
  std::string file;
  fs::path base_dir;  // for relative vehicle paths

  void set_key(const KeySpec& k, int index, const std::string& path, const YAML::Node& n) {
    k.set(s, index, n, Origin{file, io::line_of(n)});
    if (path == "vehicle" && !s.vehicle_file.empty() && fs::path(s.vehicle_file).is_relative())
      s.vehicle_file = fs::absolute(base_dir / s.vehicle_file).lexically_normal().string();
  }

  void list(const std::string& path, const YAML::Node& n) {
    if (!n.IsSequence())
      throw io::InputError(Origin{file, io::line_of(n)}.where() + ": " + path + " = " + io::describe(n) +
                           ": expected a list of items, e.g. - {rotor: 1, loss: 0.5, t_start_s: 10}");
    if (n.size() > 64)
      throw io::InputError(Origin{file, io::line_of(n)}.where() + ": " + path + ": at most 64 items");
    resize_list(s, path, 0);
    resize_list(s, path, n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      if (!item.IsMap())
        throw io::InputError(Origin{file, io::line_of(item)}.where() + ": " + path + "[" +
                             std::to_string(i) + "] = " + io::describe(item) + ": expected a mapping of keys");
      for (const auto& kv : item) {
        const std::string key = kv.first.as<std::string>();
        const std::string concrete = path + "." + std::to_string(i) + "." + key;
        int index = -1;
        const KeySpec* k = find_key(concrete, &index);
        if (k == nullptr)
          throw io::InputError(Origin{file, io::line_of(kv.first)}.where() + ": unknown key '" + path +
                               "[]." + key + "'" + suggestion(path + "[]." + key));
        set_key(*k, index, concrete, kv.second);
      }
    }
  }

  void map(const std::string& prefix, const YAML::Node& n) {
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (prefix.empty() && key == "base") continue;  // handled by the loader
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      value(path, kv.second, kv.first);
    }
  }

  void value(const std::string& path, const YAML::Node& n, const YAML::Node& key_node) {
    if (find_list(path) != nullptr) return list(path, n);
    int index = -1;
    if (const KeySpec* k = find_key(path, &index)) {
      if (index >= 0) {
        const std::string list_path = k->path.substr(0, k->path.find("[]"));
        const std::size_t size = list_size(s, list_path);
        if (static_cast<std::size_t>(index) > size)
          throw io::InputError(Origin{file, io::line_of(n)}.where() + ": " + path + ": item " +
                               std::to_string(index) + " does not exist (" + list_path + " has " +
                               std::to_string(size) + " items; the next new one is " +
                               std::to_string(size) + ")");
        if (static_cast<std::size_t>(index) == size) resize_list(s, list_path, size + 1);
      }
      return set_key(*k, index, path, n);
    }
    if (n.IsMap()) {
      // Only descend into sections that exist.
      const std::string dotted = path + ".";
      bool known = false;
      for (const auto& k : scenario_keys()) known = known || k.path.rfind(dotted, 0) == 0;
      if (known) return map(path, n);
    }
    throw io::InputError(Origin{file, io::line_of(key_node)}.where() + ": unknown key '" + path + "'" +
                         suggestion(path));
  }
};

void load_into(Scenario& s, const std::string& path, int depth, std::set<std::string>& chain) {
  if (depth > 8) throw io::InputError(path + ": base: more than 8 levels of inheritance");
  const std::string canon = fs::weakly_canonical(path).string();
  if (chain.count(canon)) throw io::InputError(path + ": base: inheritance loop");
  chain.insert(canon);
  const YAML::Node root = io::load_yaml_file(path);
  const fs::path dir = fs::path(path).parent_path();
  if (root["base"]) {
    const std::string base = io::read_string(root["base"], path, "base");
    const fs::path bp = fs::path(base).is_relative() ? dir / base : fs::path(base);
    load_into(s, bp.string(), depth + 1, chain);
  }
  Applier{s, path, dir}.map("", root);
}

void finish(Scenario& s, const std::string& origin) {
  if (!s.vehicle_file.empty()) s.vehicle = io::load_vehicle_file(s.vehicle_file);
  s.validate(origin);
}

}  // namespace

int Scenario::control_decimation() const {
  return static_cast<int>(std::lround(1.0 / (controller.rate_hz * dt_s)));
}

void Scenario::validate(const std::string& origin) const {
  auto check = [&](const std::string& prefix, const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      throw io::InputError(origin + ": " + prefix + e.what());
    }
  };
  check("vehicle: ", [&] { vehicle.validate(); });
  const double ratio = 1.0 / (controller.rate_hz * dt_s);
  if (std::fabs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1)
    throw io::InputError(origin + ": controller.rate_hz = " + std::to_string(controller.rate_hz) +
                         " with sim.dt_s = " + std::to_string(dt_s) +
                         ": expected a controller period that is a whole number of physics steps");
  sim::SimConfig cfg;
  cfg.dt_s = dt_s;
  cfg.duration_s = duration_s;
  cfg.control_decimation = control_decimation();
  cfg.crash_altitude_m = crash_altitude_m;
  check("sim: ", [&] { cfg.validate(); });
  check("controller.", [&] { controller.validate(); });
  for (std::size_t i = 0; i < faults.size(); ++i)
    check("faults." + std::to_string(i) + ".", [&] { faults[i].validate(); });
  if (faults.size() > static_cast<std::size_t>(model::FaultSchedule::kMaxEvents))
    throw io::InputError(origin + ": faults: at most " + std::to_string(model::FaultSchedule::kMaxEvents) +
                         " fault events");
  check("wind.", [&] { wind.validate(); });
  check("sensors.", [&] { imu.validate(); });
  switch (trajectory.type) {
    case TrajectoryType::kHelix: check("trajectory.helix.", [&] { trajectory.helix.validate(); }); break;
    case TrajectoryType::kHover: check("trajectory.hover.", [&] { trajectory.hover.validate(); }); break;
    case TrajectoryType::kWaypoints:
      if (trajectory.waypoints.waypoints.empty())
        throw io::InputError(origin + ": trajectory.waypoints.points: expected at least one waypoint "
                                      "for trajectory.type = waypoints");
      check("trajectory.waypoints.", [&] { trajectory.waypoints.validate(); });
      break;
  }
}

void apply_override(Scenario& s, const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw io::InputError(origin + " '" + assignment + "': expected key.path=value, e.g. duration_s=60");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::string where = origin + " " + assignment;
  YAML::Node n = io::load_yaml_string(text.empty() ? "''" : text, where);
  Applier{s, where, fs::current_path()}.value(path, n, YAML::Node());
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s;
  std::set<std::string> chain;
  load_into(s, path, 0, chain);
  for (const auto& o : overrides) apply_override(s, o, "--set");
  finish(s, path);
  return s;
}

Scenario default_scenario(const std::vector<std::string>& overrides) {
  Scenario s;
  for (const auto& o : overrides) apply_override(s, o, "--set");
  finish(s, "(defaults)");
  return s;
}

std::string to_yaml(const Scenario& s) {
  YAML::Node root(YAML::NodeType::Map);
  auto put = [](YAML::Node& r, const std::string& path, const YAML::Node& v) {
    const std::vector<std::string_view> parts = io::split(path, '.');
    std::vector<YAML::Node> chain{r};
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[std::string(parts[i])]);
    chain.back()[std::string(parts.back())] = v;
  };
  for (const auto& k : scenario_keys()) {
    if (k.is_list_item()) continue;
    put(root, k.path, k.get(s, -1));
  }
  for (const auto& l : scenario_lists()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    const std::size_t n = list_size(s, l.path);
    for (std::size_t i = 0; i < n; ++i) {
      YAML::Node item(YAML::NodeType::Map);
      const std::string prefix = l.path + "[].";
      for (const auto& k : scenario_keys())
        if (k.path.rfind(prefix, 0) == 0) item[k.path.substr(prefix.size())] = k.get(s, static_cast<int>(i));
      seq.push_back(item);
    }
    put(root, l.path, seq);
  }
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  return std::string("# Fully resolved scenario written by rotorftc: rerun with `rotorftc run scenario.yaml`.\n") +
         e.c_str() + "\n";
}

}  // namespace rotorftc::scenario
