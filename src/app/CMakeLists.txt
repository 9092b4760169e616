add_executable(rotorftc main.cpp cmd_replay.cpp cmd_run.cpp plot_stub.cpp)
target_link_libraries(rotorftc PRIVATE rotorftc_scenario CLI11::CLI11 rotorftc_options)
