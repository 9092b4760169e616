rotorftc_module(NAME io SOURCES yaml_util.cpp vehicle_file.cpp output_dir.cpp schema_yaml.cpp px4_params.cpp
  DEPS rotorftc::text rotorftc::model yaml-cpp nlohmann_json::nlohmann_json)
