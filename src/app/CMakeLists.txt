add_executable(rotorftc main.cpp cmd_replay.cpp)
target_link_libraries(rotorftc PRIVATE rotorftc_io CLI11::CLI11 rotorftc_options)
