#pragma once
// Vehicle files (vehicles/*.yaml): every parameter of model::VehicleParams, each either a plain
// value or {value, unit, provenance}. Unknown keys are rejected; a given unit must match.
#include <string>

#include <yaml-cpp/yaml.h>

#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::io {

/// Loads and validates a vehicle file. Throws InputError "file:line: key = value: expected ...".
model::VehicleParams load_vehicle_file(const std::string& path);

/// Same, from an already parsed mapping (`file` is used in messages).
model::VehicleParams parse_vehicle(const YAML::Node& root, const std::string& file);

struct VehicleKey {
  const char* key;
  const char* unit;
  const char* meaning;
};
/// The keys a vehicle file accepts, for docs and tests.
const std::vector<VehicleKey>& vehicle_keys();

}  // namespace rotorftc::io
