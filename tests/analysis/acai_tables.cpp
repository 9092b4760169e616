// Prints the ACAI tables of docs/vehicles.md (healthy and every single-rotor loss) for the shipped
// vehicles, from the values written in vehicles/s500.yaml, s500_x.yaml, hexa_x.yaml and
// hexa_ppnnpn.yaml (copied here until the vehicle loader exists; then read the files instead).
// Build: cmake --build build --target acai_tables; run: ./build/tests/analysis/acai_tables
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rotorftc/analysis/controllability.hpp"

using namespace rotorftc;
using namespace rotorftc::analysis;

namespace {

struct Vehicle {
  std::string name;
  std::vector<RotorGeometry> rotors;
  HoverAirframe airframe;
};

Vehicle s500(bool x) {
  const double b = 2.019840e-7, d = 4.181069e-9, w = 6250.0, l = 0.243;
  Vehicle v{x ? "s500_x" : "s500", {}, {1.6, Vec3(0.0176, 0.0176, 0.0362), 9.81}};
  if (x) {
    const double a = l / std::sqrt(2.0);
    v.rotors = {{Vec3(a, a, 0), 1, b, d, w}, {Vec3(-a, -a, 0), 1, b, d, w},
                {Vec3(a, -a, 0), -1, b, d, w}, {Vec3(-a, a, 0), -1, b, d, w}};
  } else {
    v.rotors = {{Vec3(0, l, 0), 1, b, d, w}, {Vec3(0, -l, 0), 1, b, d, w},
                {Vec3(l, 0, 0), -1, b, d, w}, {Vec3(-l, 0, 0), -1, b, d, w}};
  }
  return v;
}

Vehicle hexa(const std::string& name, const std::vector<int>& spins) {
  const double b = 1.25e-7, d = 2.125e-9, w = 8000.0, R = 0.275;
  Vehicle v{name, {}, {2.0, Vec3(0.0279, 0.0279, 0.0548), 9.81}};
  for (int i = 0; i < 6; ++i) {
    const double az = (30.0 + 60.0 * i) * kPi / 180.0;
    v.rotors.push_back({Vec3(R * std::cos(az), R * std::sin(az), 0), spins[static_cast<std::size_t>(i)], b, d, w});
  }
  return v;
}

const char* yes(bool b) { return b ? "yes" : "no"; }

void table(const Vehicle& v) {
  const int n = static_cast<int>(v.rotors.size());
  std::printf("\n%s\n\n", v.name.c_str());
  std::printf("| rotors | ACAI with yaw | controllable | ACAI without yaw | controllable without yaw | rank B (4 rows / 3 rows) | Kalman rank (of 8 / of 6) |\n");
  std::printf("|:---|---:|:---:|---:|:---:|:---:|:---:|\n");
  for (int lost = 0; lost <= n; ++lost) {
    RotorVector e = RotorVector::Ones(n);
    if (lost > 0) e(lost - 1) = 0.0;
    const ControllabilityReport r = analyse(v.rotors, e, v.airframe);
    const std::string what = lost == 0 ? "all healthy" : "rotor " + std::to_string(lost) + " lost";
    std::printf("| %s | %.4f | %s | %.4f | %s | %d / %d | %d / %d |\n", what.c_str(), r.acai_with_yaw,
                yes(r.controllable_with_yaw), r.acai_without_yaw, yes(r.controllable_without_yaw), r.rank_with_yaw,
                r.rank_without_yaw, r.kalman_rank_with_yaw, r.kalman_rank_without_yaw);
  }
}

}  // namespace

int main() {
  table(s500(false));
  table(s500(true));
  table(hexa("hexa_x (PNPNPN)", {1, -1, 1, -1, 1, -1}));
  table(hexa("hexa_ppnnpn (PPNNPN)", {1, 1, -1, -1, 1, -1}));
  return 0;
}
