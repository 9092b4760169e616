// rotorftc vehicle from-px4: a vehicle file from a PX4 parameter file (QGroundControl's export)
// and the vehicle keys PX4 does not hold (docs/vehicles.md, "From a PX4 airframe").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rotorftc/io/px4_params.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/param/schema.hpp"
#include "rotorftc/text/atomic_file.hpp"
#include "rotorftc/text/error.hpp"

namespace rotorftc::app {
namespace {

struct FromPx4Options {
  std::string params;
  std::string keys;               // YAML of vehicle keys (mass, inertia, motor constants)
  std::vector<std::string> sets;  // KEY=VALUE vehicle keys, over the YAML's
  std::string name;
  std::string out;
  bool force = false;
};

/// The vehicle keys: the YAML file's, then every --set over them.
YAML::Node vehicle_keys(const FromPx4Options& o, std::string* origin) {
  YAML::Node keys(YAML::NodeType::Map);
  *origin = o.keys.empty() ? "--set" : o.keys;
  if (!o.keys.empty()) {
    keys = io::load_yaml_file(o.keys);
    if (keys.IsNull()) keys = YAML::Node(YAML::NodeType::Map);
  }
  for (const auto& s : o.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw text::InputError("--set " + s + ": expected KEY=VALUE, a vehicle key (mass_kg=2.0)");
    if (!keys.IsMap()) throw text::InputError(o.keys + ": expected a mapping of vehicle keys");
    keys[s.substr(0, eq)] = io::load_yaml_string(s.substr(eq + 1), "--set " + s);
  }
  return keys;
}

void print_summary(const model::VehicleParams& v, const std::string& out) {
  const model::Airframe af(v);
  const double weight = v.mass_kg * v.gravity_mps2;
  std::printf(
      "wrote %s: %d rotors, %.3g kg, thrust-to-weight %.2f, hover at %.0f rpm (%.0f%% of %.0f)\n",
      out.c_str(), af.n_rotors(), v.mass_kg, af.thrust_max_N() / weight,
      af.hover_speed_rpm(weight).mean(),
      100.0 * af.hover_speed_rpm(weight).mean() / af.speed_max_rpm().mean(),
      af.speed_max_rpm().mean());
  std::printf("effectiveness at full speed (thrust N; Mx, My, Mz N m), per rotor:\n");
  for (int i = 0; i < af.n_rotors(); ++i) {
    const double w2 = af.speed_max_rpm()[i] * af.speed_max_rpm()[i];
    std::printf("  rotor %d: %8.4f %8.4f %8.4f %8.4f\n", i + 1, af.B()(0, i) * w2,
                af.B()(1, i) * w2, af.B()(2, i) * w2, af.B()(3, i) * w2);
  }
}

int run_from_px4(const FromPx4Options& o) {
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(o.out, ec)) && !o.force)
    throw text::InputError(o.out + ": exists; pass --force to replace it (nothing was written)");
  const auto px4 = io::read_px4_params(o.params);
  std::string origin;
  const YAML::Node keys = vehicle_keys(o, &origin);
  const io::Px4Vehicle v = io::vehicle_from_px4(px4, o.params, keys, origin, o.name);
  text::write_text_file_atomic(o.out, v.yaml);
  print_summary(v.params, o.out);
  return 0;
}

}  // namespace

void add_vehicle_command(CLI::App& app, Runner& run) {
  CLI::App* cmd = app.add_subcommand("vehicle", "Vehicle files: make one from a PX4 airframe");
  cmd->require_subcommand(1);
  auto o = std::make_shared<FromPx4Options>();
  CLI::App* px4 = cmd->add_subcommand(
      "from-px4",
      "Write a vehicle file from a PX4 parameter file (CA_ROTOR_COUNT, CA_ROTORi_PX/PY/PZ, "
      "_AX/_AY/_AZ, _CT, _KM) and the keys PX4 does not hold (mass, inertia, motor constants)");
  px4->add_option("params", o->params, "PX4 parameter file, as QGroundControl exports it")
      ->required();
  px4->add_option("--keys", o->keys,
                  "YAML of vehicle keys: mass_kg, inertia_kgm2, rotor_speed_max_rpm (the speed at "
                  "full command), motor_bandwidth_radps, ... (docs/file-formats.md)");
  px4->add_option("--set", o->sets, "KEY=VALUE: a vehicle key, over --keys (repeatable)");
  px4->add_option("--name", o->name, "the vehicle's name (default: the keys' name, or s500)");
  px4->add_option("--out", o->out, "vehicle file to write")->required();
  px4->add_flag("--force", o->force, "replace --out if it exists");
  px4->footer(
      "\nExamples:\n"
      "  rotorftc vehicle from-px4 x500.params --keys x500_keys.yaml --out vehicles/x500.yaml\n"
      "  rotorftc vehicle from-px4 x500.params --set mass_kg=2.0 --set "
      "inertia_kgm2=[0.0217,0.0217,0.04] --set rotor_speed_max_rpm=9549 --out x500.yaml\n");
  px4->callback([o, &run] { run = [o] { return run_from_px4(*o); }; });
}

}  // namespace rotorftc::app
