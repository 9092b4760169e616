#include "rotorftc/io/vehicle_file.hpp"

#include <functional>
#include <map>
#include <stdexcept>

#include "rotorftc/io/error.hpp"
#include "rotorftc/io/yaml_util.hpp"

namespace rotorftc::io {

const std::vector<VehicleKey>& vehicle_keys() {
  static const std::vector<VehicleKey> keys = {
      {"name", "", "vehicle name"},
      {"mass_kg", "kg", "mass m"},
      {"gravity_mps2", "m/s^2", "gravitational acceleration g"},
      {"inertia_kgm2", "kg m^2", "principal moments of inertia [Ixx, Iyy, Izz]"},
      {"arm_length_m", "m", "distance l from the centre of mass to each rotor"},
      {"thrust_coeff_N_per_rpm2", "N/rpm^2", "thrust coefficient b (Eq. 6)"},
      {"torque_coeff_Nm_per_rpm2", "N m/rpm^2", "torque coefficient d = k b (Eq. 6)"},
      {"rotor_inertia_kgm2", "kg m^2", "rotor inertia J_T (propeller and motor bell)"},
      {"motor_bandwidth_radps", "rad/s", "motor bandwidth omega_0 (Eq. 5)"},
      {"motor_gain", "1", "motor gain K (Eq. 5)"},
      {"rotor_speed_min_rpm", "rpm", "lower rotor speed limit"},
      {"rotor_speed_max_rpm", "rpm", "upper rotor speed limit Omega_max"},
      {"drag_translational_Nspm", "N s/m", "translational drag [kx, ky, kz]"},
      {"drag_rotational_Nms2", "N m s^2", "rotational drag [k_phi, k_theta, k_psi]"},
  };
  return keys;
}

namespace {

std::string normalise_unit(std::string u) {
  std::string out;
  for (char c : u)
    if (c != ' ' && c != '*' && c != '.') out += c;
  return out;
}

}  // namespace

model::VehicleParams parse_vehicle(const YAML::Node& root, const std::string& file) {
  model::VehicleParams p;
  std::map<std::string, YAML::Node> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const VehicleKey* spec = nullptr;
    for (const auto& k : vehicle_keys())
      if (key == k.key) spec = &k;
    if (spec == nullptr) {
      std::string known;
      for (const auto& k : vehicle_keys()) known += std::string(known.empty() ? "" : ", ") + k.key;
      throw InputError(located(file, line_of(kv.first),
                               "unknown key '" + key + "', expected one of: " + known));
    }
    YAML::Node value = kv.second;
    if (value.IsMap()) {
      for (const auto& f : value) {
        const std::string fk = f.first.as<std::string>();
        if (fk != "value" && fk != "unit" && fk != "provenance")
          throw InputError(located(file, line_of(f.first),
                                   key + ": unknown field '" + fk +
                                       "', expected value, unit or provenance"));
      }
      if (value["unit"] && normalise_unit(value["unit"].as<std::string>()) !=
                               normalise_unit(spec->unit))
        throw InputError(located(file, line_of(value["unit"]),
                                 key + ".unit = '" + value["unit"].as<std::string>() +
                                     "': expected '" + spec->unit + "'"));
      if (!value["value"])
        throw InputError(located(file, line_of(value), key + ": missing field 'value'"));
      value = value["value"];
    }
    seen[key] = value;
  }

  auto num = [&](const char* key, double& out) {
    auto it = seen.find(key);
    if (it != seen.end()) out = read_double(it->second, file, key);
  };
  auto vec = [&](const char* key, Vec3& out) {
    auto it = seen.find(key);
    if (it != seen.end()) out = read_vec3(it->second, file, key);
  };
  if (auto it = seen.find("name"); it != seen.end()) p.name = read_string(it->second, file, "name");
  num("mass_kg", p.mass_kg);
  num("gravity_mps2", p.gravity_mps2);
  vec("inertia_kgm2", p.inertia_kgm2);
  num("arm_length_m", p.arm_length_m);
  num("thrust_coeff_N_per_rpm2", p.thrust_coeff_N_per_rpm2);
  num("torque_coeff_Nm_per_rpm2", p.torque_coeff_Nm_per_rpm2);
  num("rotor_inertia_kgm2", p.rotor_inertia_kgm2);
  num("motor_bandwidth_radps", p.motor_bandwidth_radps);
  num("motor_gain", p.motor_gain);
  num("rotor_speed_min_rpm", p.rotor_speed_min_rpm);
  num("rotor_speed_max_rpm", p.rotor_speed_max_rpm);
  vec("drag_translational_Nspm", p.drag_translational_Nspm);
  vec("drag_rotational_Nms2", p.drag_rotational_Nms2);

  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    // The message starts with the key; point at its line.
    std::string msg = e.what();
    std::string key = msg.substr(0, msg.find_first_of(" ["));
    auto it = seen.find(key);
    throw InputError(located(file, it != seen.end() ? line_of(it->second) : 0, msg));
  }
  return p;
}

model::VehicleParams load_vehicle_file(const std::string& path) {
  return parse_vehicle(load_yaml_file(path), path);
}

}  // namespace rotorftc::io
