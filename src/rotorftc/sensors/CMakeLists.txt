rotorftc_module(NAME sensors SOURCES imu.cpp DEPS rotorftc::math)
