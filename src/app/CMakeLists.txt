add_executable(rotorftc main.cpp cmd_replay.cpp cmd_run.cpp cmd_paper.cpp cmd_campaign.cpp run_dir.cpp cmd_view.cpp cmd_controllability.cpp cmd_vehicle.cpp)
target_link_libraries(rotorftc PRIVATE rotorftc_scenario rotorftc_report rotorftc_campaign rotorftc_viewer rotorftc_analysis nlohmann_json::nlohmann_json Threads::Threads CLI11::CLI11 rotorftc_options)
target_compile_definitions(rotorftc PRIVATE ROTORFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
