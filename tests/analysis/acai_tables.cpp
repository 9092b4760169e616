// Prints the ACAI tables of docs/vehicles.md (healthy and every single-rotor loss) from the
// vehicle files themselves. A reading of the few keys the analysis needs (mass_kg, gravity_mps2,
// inertia_kgm2, thrust/torque coefficients, rotor_speed_max_rpm, rotors with their per-rotor
// overrides), not the project's loader: no unit checks, defaults are the S500's.
// Build: cmake --build build --target acai_tables
// Run:   ./build/tests/analysis/acai_tables vehicles/s500.yaml vehicles/s500_x.yaml ...
//        (no arguments: the four shipped vehicles)
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <string>
#include <vector>

#include "rotorftc/analysis/controllability.hpp"

using namespace rotorftc;
using namespace rotorftc::analysis;

namespace {

double number(const YAML::Node& root, const char* key, double fallback) {
  const YAML::Node n = root[key];
  if (!n) return fallback;
  return (n.IsMap() ? n["value"] : n).as<double>();
}

struct Vehicle {
  std::string name;
  std::vector<RotorGeometry> rotors;
  HoverAirframe airframe;
};

Vehicle read(const std::string& path) {
  const YAML::Node root = YAML::LoadFile(path);
  Vehicle v;
  v.name = root["name"]
               ? (root["name"].IsMap() ? root["name"]["value"] : root["name"]).as<std::string>()
               : path;
  v.airframe.mass_kg = number(root, "mass_kg", 1.6);
  v.airframe.gravity_mps2 = number(root, "gravity_mps2", 9.81);
  v.airframe.inertia_kgm2 = Vec3(0.0176, 0.0176, 0.0362);
  if (root["inertia_kgm2"])
    for (int i = 0; i < 3; ++i)
      v.airframe.inertia_kgm2(i) = root["inertia_kgm2"]["value"][i].as<double>();
  const double b = number(root, "thrust_coeff_N_per_rpm2", 7.89 / (6250.0 * 6250.0));
  const double d = number(root, "torque_coeff_Nm_per_rpm2", 2.07e-2 * 7.89 / (6250.0 * 6250.0));
  const double w = number(root, "rotor_speed_max_rpm", 6250.0);
  if (!root["rotors"]) return v;
  for (const YAML::Node& r : root["rotors"]["value"]) {
    RotorGeometry g;
    for (int i = 0; i < 3; ++i) g.position_m(i) = r["position_m"][i].as<double>();
    g.spin = r["spin"].as<std::string>() == "ccw" ? 1 : -1;
    g.thrust_coeff_N_per_rpm2 =
        r["thrust_coeff_N_per_rpm2"] ? r["thrust_coeff_N_per_rpm2"].as<double>() : b;
    g.torque_coeff_Nm_per_rpm2 =
        r["torque_coeff_Nm_per_rpm2"] ? r["torque_coeff_Nm_per_rpm2"].as<double>() : d;
    g.speed_max_rpm = r["speed_max_rpm"] ? r["speed_max_rpm"].as<double>() : w;
    v.rotors.push_back(g);
  }
  return v;
}

// s500.yaml predates the rotors key: its "+" layout (rotor 1 right, 2 left ccw; 3 front, 4 rear
// cw).
void default_plus_layout(Vehicle& v, const YAML::Node& root) {
  if (!v.rotors.empty()) return;
  const double l = number(root, "arm_length_m", 0.243);
  const double b = number(root, "thrust_coeff_N_per_rpm2", 7.89 / (6250.0 * 6250.0));
  const double d = number(root, "torque_coeff_Nm_per_rpm2", 2.07e-2 * 7.89 / (6250.0 * 6250.0));
  const double w = number(root, "rotor_speed_max_rpm", 6250.0);
  v.rotors = {{Vec3(0, l, 0), 1, b, d, w},
              {Vec3(0, -l, 0), 1, b, d, w},
              {Vec3(l, 0, 0), -1, b, d, w},
              {Vec3(-l, 0, 0), -1, b, d, w}};
}

const char* yes(bool b) { return b ? "yes" : "no"; }

void table(const std::string& path) {
  Vehicle v = read(path);
  default_plus_layout(v, YAML::LoadFile(path));
  const int n = static_cast<int>(v.rotors.size());
  std::printf("\n%s (%s)\n\n", v.name.c_str(), path.c_str());
  std::printf(
      "| rotors | ACAI with yaw | controllable | ACAI without yaw | controllable without yaw | "
      "rank B (4 rows / 3 rows) | Kalman rank (of 8 / of 6) |\n");
  std::printf("|:---|---:|:---:|---:|:---:|:---:|:---:|\n");
  for (int lost = 0; lost <= n; ++lost) {
    RotorVector e = RotorVector::Ones(n);
    if (lost > 0) e(lost - 1) = 0.0;
    const ControllabilityReport r = analyse(v.rotors, e, v.airframe);
    const std::string what = lost == 0 ? "all healthy" : "rotor " + std::to_string(lost) + " lost";
    std::printf("| %s | %.4f | %s | %.4f | %s | %d / %d | %d / %d |\n", what.c_str(),
                r.acai_with_yaw, yes(r.controllable_with_yaw), r.acai_without_yaw,
                yes(r.controllable_without_yaw), r.rank_with_yaw, r.rank_without_yaw,
                r.kalman_rank_with_yaw, r.kalman_rank_without_yaw);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) files.emplace_back(argv[i]);
  if (files.empty())
    for (const char* f : {"s500.yaml", "s500_x.yaml", "hexa_x.yaml", "hexa_ppnnpn.yaml"})
      files.push_back(std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/" + f);
  try {
    for (const auto& f : files) table(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "acai_tables: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
