rotorftc_module(NAME analysis SOURCES controllability.cpp DEPS rotorftc_math Eigen3::Eigen)
