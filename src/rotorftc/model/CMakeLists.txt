rotorftc_module(NAME model SOURCES vehicle_params.cpp fault.cpp quadrotor.cpp DEPS rotorftc::math)
