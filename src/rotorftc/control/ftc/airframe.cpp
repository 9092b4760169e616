#include "rotorftc/control/ftc/airframe.hpp"


#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/model/airframe.hpp"

namespace rotorftc::control::ftc {

void FtcAirframe::validate() const {
  detail::require(n_rotors >= 1 && n_rotors <= kMaxRotors, "airframe.n_rotors", n_rotors,
                  "a rotor count in [1, 8]");
  detail::require(B.cols() == n_rotors, "airframe.B.cols", static_cast<double>(B.cols()),
                  "as many columns as rotors");
  detail::require(speed_min_rpm.size() == n_rotors && speed_max_rpm.size() == n_rotors &&
                      spin.size() == n_rotors,
                  "airframe.rotor_vectors", static_cast<double>(speed_max_rpm.size()),
                  "one speed limit and spin per rotor");
  for (int i = 0; i < n_rotors; ++i) {
    detail::require(B(0, i) > 0, "airframe.B(0,i)", B(0, i), "a positive thrust per rpm^2");
    detail::require(speed_min_rpm[i] >= 0 && speed_max_rpm[i] > speed_min_rpm[i],
                    "airframe.speed_max_rpm", speed_max_rpm[i], "above speed_min_rpm >= 0");
    detail::require(spin[i] == 1.0 || spin[i] == -1.0, "airframe.spin", spin[i], "+1 or -1");
  }
  detail::require(mass_kg > 0, "airframe.mass_kg", mass_kg, "a positive mass");
  detail::require(gravity_mps2 > 0, "airframe.gravity_mps2", gravity_mps2, "positive gravity");
  detail::require_each(
      inertia_kgm2, [](double v) { return v > 0; }, "airframe.inertia_kgm2", "positive inertias");
  detail::require(rotor_inertia_kgm2 >= 0, "airframe.rotor_inertia_kgm2", rotor_inertia_kgm2,
                  "a rotor inertia >= 0");
  detail::require(motor_bandwidth_radps > 0, "airframe.motor_bandwidth_radps",
                  motor_bandwidth_radps, "a positive bandwidth");
  detail::require_each(
      drag_rotational_Nms2, [](double v) { return v >= 0; }, "airframe.drag_rotational_Nms2",
      "drag coefficients >= 0");
}

Vec3 FtcAirframe::rotor_position_m(int i) const {
  const double t = B(0, i);
  return Vec3(B(2, i) / t, -B(1, i) / t, 0.0);
}

FtcAirframe ftc_airframe(const model::VehicleParams& v) {
  const model::Airframe m(v);
  FtcAirframe a;
  a.n_rotors = m.n_rotors();
  a.B = m.B();
  a.speed_min_rpm = m.speed_min_rpm();
  a.speed_max_rpm = m.speed_max_rpm();
  a.spin = m.spin();
  a.mass_kg = v.mass_kg;
  a.gravity_mps2 = v.gravity_mps2;
  a.inertia_kgm2 = v.inertia_kgm2;
  a.rotor_inertia_kgm2 = v.rotor_inertia_kgm2;
  a.motor_bandwidth_radps = m.motor_bandwidth_radps().minCoeff();
  a.drag_rotational_Nms2 = v.drag_rotational_Nms2;
  a.validate();
  return a;
}

FtcAirframe airframe_from_geometry(const model::VehicleParams& v, const Vec3* pos,
                                   const double* spins, int n) {
  model::VehicleParams g = v;
  g.rotors.assign(static_cast<std::size_t>(n), model::RotorSpec{});
  for (int i = 0; i < n; ++i) {
    model::RotorSpec& r = g.rotors[static_cast<std::size_t>(i)];
    r.position_m = pos[i];
    r.spin = spins[i] > 0 ? model::Spin::kCcw : model::Spin::kCw;
  }
  return ftc_airframe(g);
}

}  // namespace rotorftc::control::ftc
