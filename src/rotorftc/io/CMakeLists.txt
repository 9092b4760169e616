rotorftc_module(NAME io SOURCES csv_log.cpp yaml_util.cpp vehicle_file.cpp command_table.cpp output_dir.cpp schema_yaml.cpp px4_params.cpp
  DEPS rotorftc::text rotorftc::sim yaml-cpp nlohmann_json::nlohmann_json)
