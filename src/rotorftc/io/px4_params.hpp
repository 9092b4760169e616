#pragma once
// A vehicle file from a PX4 parameter file (docs/vehicles.md, "From a PX4 airframe"): the rotor
// geometry of PX4's control allocator (CA_ROTOR_COUNT; CA_ROTORi_PX/PY/PZ, _AX/_AY/_AZ, _CT,
// _KM), with what PX4 does not hold (mass, inertia, motor constants) from a small YAML of vehicle
// keys. Every value of the written file says where it came from.
//
// Conventions. PX4's geometry is body FRD, as rotorftc's, with rotor 0 first (rotorftc's rotor
// 1). PX4 models a rotor's thrust as CT u^2 along its unit axis a, with u the normalised command
// in [0, 1], and its drag torque as -KM CT u^2 a (KM > 0: a counter-clockwise rotor seen from
// above; its yaw reaction is +KM T about z for a = [0, 0, -1]). With u = Omega / Omega_max
// (thrust proportional to the square of the rotor speed, PX4's THR_MDL_FAC = 1), rotorftc's
// coefficients are b = CT / Omega_max^2 (N/rpm^2) and d = |KM| b (N m/rpm^2), spin ccw for
// KM > 0 and cw for KM < 0, so that b Omega^2 = CT u^2 and d Omega^2 = |KM| CT u^2. Omega_max
// is the vehicle key rotor_speed_max_rpm, from the YAML, or else from PX4's simulation
// parameters SIM_GZ_EC_MAXi (rad/s) when the file has them; SIM_GZ_EC_MINi likewise gives
// rotor_speed_min_rpm.
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::io {

/// One parameter of a PX4 parameter file.
struct Px4Param {
  double value = 0.0;
  long line = 0;  // 1-based line in the file
};

/// A parameter file as QGroundControl exports it: '#' comment lines, then one parameter a line,
/// "VEHICLE_ID COMPONENT_ID NAME VALUE TYPE" separated by tabs or spaces. Throws InputError
/// naming the file and line for a malformed line, a value that is not a finite number, or a
/// parameter given twice (both lines).
std::map<std::string, Px4Param> read_px4_params(const std::string& path);
/// The same from text (`path` names it in messages).
std::map<std::string, Px4Param> parse_px4_params(const std::string& text, const std::string& path);

/// The vehicle of a PX4 parameter file plus `props` (a mapping of vehicle keys, each a plain
/// value or {value, unit, provenance}, from `props_path`), validated as a vehicle file is.
struct Px4Vehicle {
  model::VehicleParams params;
  std::map<std::string, std::string> provenance;  // top-level vehicle key -> where it came from
  std::string yaml;                               // the vehicle file, with its provenance
};
Px4Vehicle vehicle_from_px4(const std::map<std::string, Px4Param>& px4,
                            const std::string& params_path, const YAML::Node& props,
                            const std::string& props_path, const std::string& name);

}  // namespace rotorftc::io
