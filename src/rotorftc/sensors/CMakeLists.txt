rotorftc_module(NAME sensors SOURCES imu.cpp imu_sensor.cpp rotor_speed.cpp position_fix.cpp
  magnetometer.cpp
  DEPS rotorftc::math rotorftc::model)
