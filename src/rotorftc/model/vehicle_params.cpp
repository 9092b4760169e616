#include "rotorftc/model/vehicle_params.hpp"

#include <string>

namespace rotorftc::model {

std::vector<RotorSpec> plus_layout(double l) {
  std::vector<RotorSpec> r(4);
  r[0].position_m = Vec3(0.0, l, 0.0);
  r[1].position_m = Vec3(0.0, -l, 0.0);
  r[2].position_m = Vec3(l, 0.0, 0.0);
  r[3].position_m = Vec3(-l, 0.0, 0.0);
  r[0].spin = r[1].spin = Spin::kCcw;
  r[2].spin = r[3].spin = Spin::kCw;
  return r;
}

void VehicleParams::validate() const {
  param::check_fields(*this);
  // A rigid body's principal moments obey Izz <= Ixx + Iyy; the S500's reconstructed values
  // break it by 3% (measurement error), so it is not enforced (docs/model.md).
  if (rotors.empty() || n_rotors() > kMaxRotors)
    param::fail("rotors", std::to_string(rotors.size()) + " items",
                "1 to " + std::to_string(kMaxRotors) + " rotors");
  for (int i = 0; i < n_rotors(); ++i) {
    const Vec3& a = rotors[static_cast<std::size_t>(i)].axis;
    const double n = a.norm();
    if (!(n >= 1e-6) || !(a.z() < -1e-6 * n)) {
      std::string v = "[";  // (appended: GCC 12 warns falsely on "[" + ... chains)
      for (int k = 0; k < 3; ++k) {
        v += param::format_number(a[k]);
        v += k < 2 ? ", " : "]";
      }
      param::fail("rotors." + std::to_string(i) + ".axis", v,
                  n >= 1e-6 ? "a thrust direction with an upward component (z < 0 in body FRD)"
                            : "a non-zero thrust direction (body FRD, e.g. [0, 0, -1])");
    }
    if (!(speed_max_rpm(i) > speed_min_rpm(i)))
      param::fail("rotors." + std::to_string(i) + ".speed_max_rpm",
                  param::format_number(speed_max_rpm(i)),
                  "a speed above the rotor's lower limit " +
                      param::format_number(speed_min_rpm(i)) + " rpm");
  }
}

}  // namespace rotorftc::model
