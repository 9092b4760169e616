#pragma once
// Vehicle files (vehicles/*.yaml): every field of model::VehicleParams (declared once in its
// fields()), each either a plain value or {value, unit, provenance}; the unit, when given, must
// be the declared one. Rotor geometry is the `rotors:` list. Unknown keys are rejected. A file in
// the old form (`arm_length_m`, no `rotors:`) is rejected with the rotors block to paste.
#include <functional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "rotorftc/io/schema_yaml.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::io {

/// Loads and validates a vehicle file. Throws InputError "file:line: key = value: expected ...".
model::VehicleParams load_vehicle_file(const std::string& path);

/// Same, from an already parsed mapping (`file` is used in messages).
model::VehicleParams parse_vehicle(const YAML::Node& root, const std::string& file);

/// Applies vehicle keys (plain values, e.g. from a scenario's vehicle_overrides) to `p`;
/// `origins` records where each came from. Does not validate across fields.
void apply_vehicle_value(model::VehicleParams& p, const std::string& key, const YAML::Node& value,
                         const Origin& origin);

/// Validates `p`, naming the file and line of the offending key when `origins` knows it.
void validate_vehicle(const model::VehicleParams& p, const std::string& prefix,
                      const OriginMap& origins, const std::string& fallback_origin);

/// The vehicle as a vehicle file (value/unit/provenance form, shortest round-trip numbers), so a
/// run directory holds its vehicle by value.
std::string vehicle_yaml(const model::VehicleParams& p, const std::string& provenance);
/// The same with each top-level key's provenance from `provenance_of(key)`.
std::string vehicle_yaml(
    const model::VehicleParams& p,
    const std::function<std::string(const std::string&)>& provenance_of,
    const std::string& header = "Vehicle written by rotorftc (resolved, by value).");

}  // namespace rotorftc::io
