#pragma once
// Physical parameters of a multirotor: rigid body, rotor geometry as data (hub position and spin
// of each rotor), rotor and motor coefficients. Defaults: the reconstructed S500 of the paper,
// "+" layout (rotor 1 right, 2 left, 3 front, 4 rear; 1 and 2 counter-clockwise), no spin-up
// reaction torque (the paper omits it). docs/model.md gives the equations and provenance.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::model {

/// Spin seen along the thrust axis from above the rotor: counter-clockwise rotors have a drag
/// reaction -d Omega^2 a (a the thrust axis; +d Omega^2 about z_B for a = -z_B).
enum class Spin { kCcw = 1, kCw = -1 };

inline constexpr double kInherit = std::numeric_limits<double>::quiet_NaN();

/// One rotor: where its hub is, which way it thrusts and which way it spins (PX4's
/// CA_ROTORi_PX/PY/PZ, AX/AY/AZ and the sign of KM); coefficients left NaN take the vehicle-wide
/// value.
struct RotorSpec {
  Vec3 position_m = Vec3::Zero();    // hub position, body FRD (m)
  Vec3 axis = Vec3(0.0, 0.0, -1.0);  // thrust direction, body FRD (normalised by the model)
  Spin spin = Spin::kCcw;
  double thrust_coeff_N_per_rpm2 = kInherit;
  double torque_coeff_Nm_per_rpm2 = kInherit;
  double speed_min_rpm = kInherit;
  double speed_max_rpm = kInherit;
  double motor_bandwidth_radps = kInherit;

  template <class V>
  static void fields(V& v) {
    v.vec3("position_m", &RotorSpec::position_m, "m", param::Range::closed(-100, 100),
           "hub position in body FRD (x forward, y right, z down)");
    v.vec3("axis", &RotorSpec::axis, "1", param::Range::closed(-1, 1),
           "thrust direction in body FRD, as PX4's CA_ROTORi_AX/AY/AZ (normalised; default "
           "[0, 0, -1], straight up; drag torque and angular momentum lie along it)");
    v.enumeration("spin", &RotorSpec::spin, {{"ccw", Spin::kCcw}, {"cw", Spin::kCw}},
                  "spin seen from above (ccw: +d Omega^2 yaw reaction)");
    v.optional_number("thrust_coeff_N_per_rpm2", &RotorSpec::thrust_coeff_N_per_rpm2, "N/rpm^2",
                      param::Range::open(0, 1), "this rotor's b (default: the vehicle's)");
    v.optional_number("torque_coeff_Nm_per_rpm2", &RotorSpec::torque_coeff_Nm_per_rpm2, "N m/rpm^2",
                      param::Range::open(0, 1), "this rotor's d (default: the vehicle's)");
    v.optional_number("speed_min_rpm", &RotorSpec::speed_min_rpm, "rpm",
                      param::Range::closed_open(0, 1e6),
                      "this rotor's lower speed limit (default: the vehicle's)");
    v.optional_number("speed_max_rpm", &RotorSpec::speed_max_rpm, "rpm", param::Range::open(0, 1e6),
                      "this rotor's upper speed limit (default: the vehicle's)");
    v.optional_number("motor_bandwidth_radps", &RotorSpec::motor_bandwidth_radps, "rad/s",
                      param::Range::open(0, 1e5), "this rotor's omega_0 (default: the vehicle's)");
  }
};

/// The paper's "+" layout with arm length l (rotor 1 right, 2 left, 3 front, 4 rear).
std::vector<RotorSpec> plus_layout(double arm_length_m);

struct VehicleParams {
  std::string name = "s500";
  double mass_kg = 1.6;
  double gravity_mps2 = 9.81;
  Vec3 inertia_kgm2{0.0176, 0.0176, 0.0362};  // Ixx, Iyy, Izz (body FRD principal axes)
  double thrust_coeff_N_per_rpm2 = 7.89 / (6250.0 * 6250.0);             // b (Eq. 6)
  double torque_coeff_Nm_per_rpm2 = 2.07e-2 * 7.89 / (6250.0 * 6250.0);  // d = k b (Eq. 6)
  double rotor_inertia_kgm2 = 6.5e-5;   // J_T, one propeller plus motor bell
  double motor_bandwidth_radps = 30.0;  // omega_0 (Eq. 5)
  double motor_gain = 1.0;              // K (Eq. 5), rpm per rpm of command
  double rotor_speed_min_rpm = 0.0;     // command saturation (Sec. 2e)
  double rotor_speed_max_rpm = 6250.0;
  Vec3 drag_translational_Nspm{0.25, 0.25, 0.25};     // kx, ky, kz on air-relative velocity (NED)
  Vec3 drag_rotational_Nms2{1.0e-3, 1.0e-3, 1.0e-3};  // k_phi, k_theta, k_psi (p|p| form)
  bool rotor_reaction_torque = false;  // + s_i J_T dOmega_i/dt about z_B (not in the paper)
  std::vector<RotorSpec> rotors = plus_layout(0.243);

  template <class V>
  static void fields(V& v) {
    using param::Range;
    v.text("name", &VehicleParams::name, "vehicle name (printable text, no control characters)");
    v.number("mass_kg", &VehicleParams::mass_kg, "kg", Range::open(0, 1e4), "mass m");
    v.number("gravity_mps2", &VehicleParams::gravity_mps2, "m/s^2", Range::closed_open(0, 100),
             "gravitational acceleration g");
    v.vec3("inertia_kgm2", &VehicleParams::inertia_kgm2, "kg m^2", Range::open(0, 1e4),
           "principal moments of inertia [Ixx, Iyy, Izz]");
    v.number("thrust_coeff_N_per_rpm2", &VehicleParams::thrust_coeff_N_per_rpm2, "N/rpm^2",
             Range::open(0, 1), "thrust coefficient b (Eq. 6): T_i = b Omega_i^2");
    v.number("torque_coeff_Nm_per_rpm2", &VehicleParams::torque_coeff_Nm_per_rpm2, "N m/rpm^2",
             Range::open(0, 1), "torque coefficient d = k b (Eq. 6): Q_i = d Omega_i^2");
    v.number("rotor_inertia_kgm2", &VehicleParams::rotor_inertia_kgm2, "kg m^2",
             Range::closed_open(0, 1), "rotor inertia J_T (propeller and motor bell)");
    v.number("motor_bandwidth_radps", &VehicleParams::motor_bandwidth_radps, "rad/s",
             Range::open(0, 1e5), "motor bandwidth omega_0 (Eq. 5)");
    v.number("motor_gain", &VehicleParams::motor_gain, "1", Range::open(0, 100),
             "motor gain K (Eq. 5)");
    v.number("rotor_speed_min_rpm", &VehicleParams::rotor_speed_min_rpm, "rpm",
             Range::closed_open(0, 1e6), "lower rotor speed limit");
    v.number("rotor_speed_max_rpm", &VehicleParams::rotor_speed_max_rpm, "rpm", Range::open(0, 1e6),
             "upper rotor speed limit Omega_max");
    v.vec3("drag_translational_Nspm", &VehicleParams::drag_translational_Nspm, "N s/m",
           Range::closed_open(0, 1e3),
           "translational drag [kx, ky, kz] on the air-relative velocity");
    v.vec3("drag_rotational_Nms2", &VehicleParams::drag_rotational_Nms2, "N m s^2",
           Range::closed_open(0, 1e3), "rotational drag [k_phi, k_theta, k_psi] (p|p| form)");
    v.boolean("rotor_reaction_torque", &VehicleParams::rotor_reaction_torque,
              "add each rotor's spin-up reaction s_i J_T dOmega_i/dt about z_B");
    v.list("rotors", &VehicleParams::rotors, static_cast<std::size_t>(kMaxRotors), "m",
           "rotor geometry: one item per rotor (1 to 8)");
  }

  int n_rotors() const { return static_cast<int>(rotors.size()); }
  /// Per-rotor values with the vehicle-wide ones where the rotor sets none.
  double thrust_coeff(int i) const {
    return pick(rotors[i].thrust_coeff_N_per_rpm2, thrust_coeff_N_per_rpm2);
  }
  double torque_coeff(int i) const {
    return pick(rotors[i].torque_coeff_Nm_per_rpm2, torque_coeff_Nm_per_rpm2);
  }
  double speed_min_rpm(int i) const { return pick(rotors[i].speed_min_rpm, rotor_speed_min_rpm); }
  double speed_max_rpm(int i) const { return pick(rotors[i].speed_max_rpm, rotor_speed_max_rpm); }
  double motor_bandwidth(int i) const {
    return pick(rotors[i].motor_bandwidth_radps, motor_bandwidth_radps);
  }
  /// Rotor i's unit thrust direction (body FRD): its axis normalised ([0, 0, -1] unchanged).
  Vec3 thrust_axis(int i) const {
    const Vec3& a = rotors[i].axis;
    const double n = a.norm();
    return n == 1.0 ? a : Vec3(a / n);
  }

  /// Field ranges (check_fields) plus the checks across fields: 1..8 rotors, each rotor's
  /// speed range non-empty, each axis non-zero with an upward (z < 0) component. Throws
  /// std::invalid_argument "key = value: expected ...".
  void validate() const;

 private:
  static double pick(double own, double fallback) { return std::isnan(own) ? fallback : own; }
};

}  // namespace rotorftc::model
