rotorftc_module(NAME model SOURCES vehicle_params.cpp airframe.cpp fault.cpp multirotor.cpp
  DEPS rotorftc::param)
